"""Curriculum terms: ``func(env, env_mask, **params)`` (or a ManagerTerm class), returning a value to log."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import torch

from contact_explicit.managers.manager_base import ManagerTerm
from contact_explicit.utils.config import ConfigError

if TYPE_CHECKING:
    from contact_explicit.envs import ManagerBasedRlEnv


def modify_reward_weight(env: "ManagerBasedRlEnv", env_mask: torch.Tensor, term_name: str, weight: float,
                         num_steps: int) -> float:
    """Set reward ``term_name``'s weight to ``weight`` once ``num_steps`` env steps have passed."""
    cfg = env.reward_manager.cfgs[term_name]
    if env.common_step_counter >= num_steps:
        cfg.weight = weight
    return cfg.weight


class PoseRangeCurriculum(ManagerTerm):
    """Grows the repose target ranges of an object-pose command as the policy reaches its goals.

    Training starts with the ranges shrunk to ``start`` about their points nearest the rest pose
    (at 0: every target is a short lift of the box as it stands) and moves the scale by ``step``
    every ``interval`` env steps: up when at least ``promote_share`` of the repose episodes that
    ended meanwhile reached ``success_goals`` pose goals, down when fewer than ``demote_share``
    did. A share of episodes, not a mean of goals: with nearly equal targets (a small scale) an
    env that holds the box near them reaches a goal every step, and a few such envs would lift
    the mean of all. The decision is made on the device (no host sync in the step). The scale is
    saved in checkpoints and restored on resume. Play and evaluation drop curricula
    (``play.py``), so they see the task's full ranges.
    """

    @dataclass
    class Params:
        command_name: str = "object_pose"
        """Object-pose command whose repose ranges are scaled (needs ``set_range_scale``)."""
        start: float = 0.0
        """Range scale at the start of training (also the lowest it goes)."""
        step: float = 0.1
        """Change of the scale per decision."""
        success_goals: float = 3.0
        """Pose goals an ended repose episode must reach to count as a success."""
        promote_share: float = 0.5
        """Share of successful episodes at or above which the ranges grow ..."""
        demote_share: float = 0.1
        """... and below which they shrink."""
        interval: int = 240
        """Env steps between decisions."""

    def __init__(self, env, cfg, name=""):
        super().__init__(env, cfg, name)
        p = self.params
        cmd = env.command_manager.get(p.command_name)
        if not hasattr(cmd, "set_range_scale"):
            raise ConfigError(f"{name}.params.command_name: command '{p.command_name}' has no repose ranges to scale")
        if not (0.0 <= p.start <= 1.0 and p.step > 0 and 0.0 <= p.demote_share <= p.promote_share <= 1.0
                and p.interval > 0):
            raise ConfigError(f"{name}.params: need 0 <= start <= 1, step > 0, 0 <= demote_share <= promote_share <= 1 "
                              f"and interval > 0; got {p}")
        self.command = cmd
        cmd.set_range_scale(p.start)
        self._successes = torch.zeros((), device=self.device)
        self._episodes = torch.zeros((), device=self.device)
        self._last_decision = env.common_step_counter

    def state_dict(self) -> dict:
        return {"range_scale": float(self.command.range_scale)}

    def load_state_dict(self, state: dict) -> None:
        """Continue at the saved scale (checkpoints keep it, so a resumed run does not start over)."""
        self.command.set_range_scale(float(state["range_scale"]))
        self._last_decision = self.env.common_step_counter

    def __call__(self, env: "ManagerBasedRlEnv", env_mask: torch.Tensor) -> torch.Tensor:
        p, cmd = self.params, self.command
        ended = env_mask & (cmd.task == 0)
        self._successes += (ended & (cmd.metrics["pose_goals_reached"] >= p.success_goals)).sum()
        self._episodes += ended.sum()
        if env.common_step_counter - self._last_decision >= p.interval:
            self._last_decision = env.common_step_counter
            seen = self._episodes > 0                      # no episode ended: keep the scale
            share = self._successes / self._episodes.clamp(min=1.0)
            scale = cmd.range_scale
            wider = (scale + p.step).clamp(max=1.0)
            narrower = (scale - p.step).clamp(min=p.start)
            scale = torch.where(seen & (share >= p.promote_share), wider,
                                torch.where(seen & (share < p.demote_share), narrower, scale))
            cmd.set_range_scale(scale)
            self._successes.zero_()
            self._episodes.zero_()
        return cmd.range_scale
