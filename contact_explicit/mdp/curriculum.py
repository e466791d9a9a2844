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
    """Grows each environment's repose target ranges as it reaches its goals (a per-environment
    level, as terrain curricula for legged robots keep one).

    Training starts with the ranges shrunk to ``start`` about their points nearest the rest pose
    (at 0: every target is a short lift of the box as it stands). When a repose episode ends, its
    environment's scale moves up by ``step`` if the episode reached ``success_goals`` pose goals
    and down by ``step`` if it reached fewer than ``failure_goals``; the next episode's targets are
    drawn at the new scale. Judging each episode at the scale it ran at matters: a single scale for
    all environments, decided every few hundred steps on the episodes that ended meanwhile, judges
    episodes that began up to an episode length (1000 steps) earlier, at the smaller scales of
    earlier decisions, and so keeps widening past what the policy can do, then narrows as far
    back (such a rule swung between 0 and 0.4-0.5 in training; docs/results.md). The update
    is made on the device (no host sync in the step). With ``full_range_share`` > 0 that share of
    the episodes, drawn per episode, takes its targets from the full ranges instead and does not
    move its environment's scale: training then keeps seeing the targets past the curriculum, where
    a policy trained on the curriculum's ranges alone fails (docs/results.md, forty-first
    session). An environment's first episode is not judged: training starts, and resumes, with
    random episode lengths (``AgentCfg.init_at_random_ep_len``), which cut it short. The logged
    value is the mean scale; the
    scales are saved in checkpoints and restored on resume. Play and evaluation drop curricula
    (``play.py``), so they see the task's full ranges.
    """

    @dataclass
    class Params:
        command_name: str = "object_pose"
        """Object-pose command whose repose ranges are scaled (needs ``set_range_scale``)."""
        start: float = 0.0
        """Range scale at the start of training (also the lowest it goes)."""
        step: float = 0.1
        """Change of an environment's scale per repose episode."""
        success_goals: float = 3.0
        """Pose goals at or above which an ended repose episode widens its environment's ranges ..."""
        failure_goals: float = 1.0
        """... and below which it narrows them (in between: unchanged)."""
        full_range_share: float = 0.0
        """Share of episodes whose repose targets come from the full ranges (they leave the scale as it is)."""

    def __init__(self, env, cfg, name=""):
        super().__init__(env, cfg, name)
        p = self.params
        cmd = env.command_manager.get(p.command_name)
        if not hasattr(cmd, "set_range_scale"):
            raise ConfigError(f"{name}.params.command_name: command '{p.command_name}' has no repose ranges to scale")
        if not (0.0 <= p.start <= 1.0 and p.step > 0 and 0.0 <= p.failure_goals <= p.success_goals
                and 0.0 <= p.full_range_share <= 1.0):
            raise ConfigError(f"{name}.params: need 0 <= start <= 1, step > 0, 0 <= failure_goals <= success_goals "
                              f"and 0 <= full_range_share <= 1; got {p}")
        self.command = cmd
        cmd.set_range_scale(p.start)
        # (num_envs,) bool: the env has ended an episode since it was built, so its current one is whole.
        self._ended_one = torch.zeros(cmd.num_envs, dtype=torch.bool, device=self.device)

    def state_dict(self) -> dict:
        scale = self.command.range_scale
        return {"range_scale": float(scale.mean()), "range_scales": scale.cpu().tolist()}

    def load_state_dict(self, state: dict) -> None:
        """Continue at the saved scales (checkpoints keep them, so a resumed run does not start
        over). A run with another number of environments draws its scales from the saved ones;
        a checkpoint with one scale for all (before per-environment scales) gives it to all."""
        cmd = self.command
        if "range_scales" not in state:
            cmd.set_range_scale(float(state["range_scale"]))
            return
        saved = torch.tensor(state["range_scales"], dtype=torch.float32, device=self.device)
        if saved.numel() != cmd.num_envs:
            saved = saved[torch.randint(saved.numel(), (cmd.num_envs,), device=self.device)]
        cmd.set_range_scale(saved)

    def __call__(self, env: "ManagerBasedRlEnv", env_mask: torch.Tensor) -> torch.Tensor:
        p, cmd = self.params, self.command
        # Judged at the scale it ran at: an episode on the full ranges says nothing of its scale.
        ended = env_mask & self._ended_one & (cmd.task == 0) & ~cmd.full_range
        self._ended_one |= env_mask
        goals = cmd.metrics["pose_goals_reached"]
        change = torch.where(ended & (goals >= p.success_goals), p.step,
                             torch.where(ended & (goals < p.failure_goals), -p.step, 0.0))
        cmd.set_range_scale((cmd.range_scale + change).clamp(min=p.start, max=1.0))
        if p.full_range_share > 0.0:
            draw = torch.rand(cmd.num_envs, device=self.device) < p.full_range_share
            cmd.full_range.copy_(torch.where(env_mask, draw, cmd.full_range))
        return cmd.range_scale.mean()
