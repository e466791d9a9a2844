"""Reward terms: ``(num_envs,)`` tensors, weighted and scaled by the step in the reward manager.

Penalties return positive magnitudes; their weights in the config are negative.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import torch

from contact_explicit.managers.manager_base import ManagerTerm

if TYPE_CHECKING:
    from contact_explicit.envs import ManagerBasedRlEnv


# Task rewards ---------------------------------------------------------------------------


def track_lin_vel_xy_exp(env: "ManagerBasedRlEnv", command_name: str, std: float) -> torch.Tensor:
    """exp(-|v_cmd,xy - v_xy|^2 / std^2) with the base velocity in the base frame."""
    cmd = env.command_manager.get(command_name).command
    err = (cmd[:, :2] - env.robot.root_lin_vel_b[:, :2]).square().sum(dim=1)
    return torch.exp(-err / std**2)


def track_ang_vel_z_exp(env: "ManagerBasedRlEnv", command_name: str, std: float) -> torch.Tensor:
    """exp(-(w_cmd,z - w_z)^2 / std^2)."""
    cmd = env.command_manager.get(command_name).command
    err = (cmd[:, 2] - env.robot.root_ang_vel_b[:, 2]).square()
    return torch.exp(-err / std**2)


class FeetAirTime(ManagerTerm):
    """Reward steps that last longer than ``threshold`` (legged_gym's feet air time).

    At touch-down, each end-effector contributes ``air_time - threshold``; zero while the
    velocity command is below ``min_command`` so that standing still is not punished.
    """

    @dataclass
    class Params:
        command_name: str = "base_velocity"
        """Velocity command gating the reward."""
        threshold: float = 0.5
        """Air time (s) that breaks even."""
        min_command: float = 0.1
        """Command norm (m/s) under which the reward is zero."""

    def __init__(self, env, cfg, name=""):
        super().__init__(env, cfg, name)
        self.air_time = torch.zeros(self.num_envs, env.robot.num_ee, device=self.device)
        self.in_contact = torch.zeros(self.num_envs, env.robot.num_ee, dtype=torch.bool, device=self.device)

    def reset(self, env_mask):
        self.air_time.masked_fill_(env_mask[:, None], 0.0)
        self.in_contact.masked_fill_(env_mask[:, None], False)

    def __call__(self, env):
        contact = env.robot.ee_contact
        first_contact = contact & ~self.in_contact
        self.air_time += env.step_dt
        reward = ((self.air_time - self.params.threshold) * first_contact).sum(dim=1)
        self.air_time.masked_fill_(contact, 0.0)
        self.in_contact.copy_(contact)
        cmd = env.command_manager.get(self.params.command_name).command
        return reward * (cmd[:, :2].norm(dim=1) > self.params.min_command)


# Regularisers ---------------------------------------------------------------------------


def lin_vel_z_l2(env: "ManagerBasedRlEnv") -> torch.Tensor:
    """Squared vertical base velocity (base frame)."""
    return env.robot.root_lin_vel_b[:, 2].square()


def ang_vel_xy_l2(env: "ManagerBasedRlEnv") -> torch.Tensor:
    """Squared roll and pitch rates."""
    return env.robot.root_ang_vel_b[:, :2].square().sum(dim=1)


def flat_orientation_l2(env: "ManagerBasedRlEnv") -> torch.Tensor:
    """Squared horizontal components of gravity in the base frame (tilt)."""
    return env.robot.projected_gravity_b[:, :2].square().sum(dim=1)


def base_height_l2(env: "ManagerBasedRlEnv", target_height: float) -> torch.Tensor:
    """Squared deviation of the base height from ``target_height`` (m)."""
    return (env.robot.root_pos_w[:, 2] - target_height).square()


def joint_torques_l2(env: "ManagerBasedRlEnv") -> torch.Tensor:
    """Sum of squared actuator torques."""
    return env.robot.joint_torque.square().sum(dim=1)


def joint_vel_l2(env: "ManagerBasedRlEnv") -> torch.Tensor:
    """Sum of squared joint velocities."""
    return env.robot.joint_vel.square().sum(dim=1)


def joint_acc_l2(env: "ManagerBasedRlEnv") -> torch.Tensor:
    """Sum of squared joint accelerations."""
    return env.robot.joint_acc.square().sum(dim=1)


def joint_deviation_l1(env: "ManagerBasedRlEnv") -> torch.Tensor:
    """Sum of absolute deviations from the default joint pose."""
    return (env.robot.joint_pos - env.robot.default_joint_pos).abs().sum(dim=1)


def joint_pos_limits(env: "ManagerBasedRlEnv") -> torch.Tensor:
    """How far joints are beyond their limits (rad), summed."""
    q, lim = env.robot.joint_pos, env.robot.joint_limits
    return ((lim[:, 0] - q).clamp(min=0.0) + (q - lim[:, 1]).clamp(min=0.0)).sum(dim=1)


def action_rate_l2(env: "ManagerBasedRlEnv") -> torch.Tensor:
    """Sum of squared changes of the action between steps."""
    am = env.action_manager
    return (am.action - am.prev_action).square().sum(dim=1)


def undesired_contacts(env: "ManagerBasedRlEnv", sensor: str) -> torch.Tensor:
    """Number of bodies of contact-sensor group ``sensor`` touching the world."""
    return env.contact_found(sensor).float().sum(dim=1)


def is_terminated(env: "ManagerBasedRlEnv") -> torch.Tensor:
    """1 where the episode ended in failure this step (not a time-out)."""
    return env.termination_manager.terminated.float()


def is_alive(env: "ManagerBasedRlEnv") -> torch.Tensor:
    """1 while the episode did not fail."""
    return (~env.termination_manager.terminated).float()
