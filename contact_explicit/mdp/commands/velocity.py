"""Base-velocity command for velocity-tracking locomotion."""

from __future__ import annotations

from dataclasses import dataclass

import torch

from contact_explicit.managers.command_manager import CommandTerm
from contact_explicit.utils.batched import masked_assign_, sample_uniform


class UniformVelocityCommand(CommandTerm):
    """(v_x, v_y, w_z) in the base frame, uniform in the configured ranges; some envs stand still.

    Metrics: ``error_vel_xy`` (m/s, planar speed error) and ``error_vel_yaw`` (rad/s).
    """

    @dataclass
    class Params:
        lin_vel_x: tuple[float, float] = (-1.0, 1.0)
        """Forward velocity range (m/s)."""
        lin_vel_y: tuple[float, float] = (-1.0, 1.0)
        """Lateral velocity range (m/s)."""
        ang_vel_z: tuple[float, float] = (-1.0, 1.0)
        """Yaw rate range (rad/s)."""
        rel_standing_envs: float = 0.02
        """Probability that a resampled command is zero."""

    def __init__(self, env, cfg, name=""):
        super().__init__(env, cfg, name)
        self.vel_command = torch.zeros(self.num_envs, 3, device=self.device)
        p = self.params
        self._lo = torch.tensor([p.lin_vel_x[0], p.lin_vel_y[0], p.ang_vel_z[0]], device=self.device)
        self._hi = torch.tensor([p.lin_vel_x[1], p.lin_vel_y[1], p.ang_vel_z[1]], device=self.device)
        self.metrics = {"error_vel_xy": torch.zeros(self.num_envs, device=self.device),
                        "error_vel_yaw": torch.zeros(self.num_envs, device=self.device)}

    @property
    def command(self) -> torch.Tensor:
        """(num_envs, 3): v_x, v_y (m/s) and w_z (rad/s) in the base frame."""
        return self.vel_command

    def _resample(self, env_mask: torch.Tensor) -> None:
        new = sample_uniform(self._lo, self._hi, (self.num_envs, 3), self.device)
        standing = torch.rand(self.num_envs, device=self.device) < self.params.rel_standing_envs
        masked_assign_(self.vel_command, env_mask[:, None], new * (~standing)[:, None])

    def _update_metrics(self) -> None:
        robot, acted = self.env.robot, self._acted
        self.metrics["error_vel_xy"] += (self.vel_command[:, :2] - robot.root_lin_vel_b[:, :2]).norm(dim=1) * acted
        self.metrics["error_vel_yaw"] += (self.vel_command[:, 2] - robot.root_ang_vel_b[:, 2]).abs() * acted
