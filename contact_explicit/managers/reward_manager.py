"""Rewards: weighted sum of terms, scaled by the environment step, with per-term episode sums."""

from __future__ import annotations

from typing import TYPE_CHECKING

import torch

from contact_explicit.managers.manager_base import ManagerBase
from contact_explicit.managers.term_cfg import RewardTermCfg

if TYPE_CHECKING:
    from contact_explicit.envs.manager_based_rl_env import ManagerBasedRlEnv


class RewardManager(ManagerBase):
    """``reward = sum_k weight_k * term_k(env) * step_dt``; terms with weight 0 are not computed."""

    title = "Rewards"

    def __init__(self, terms: dict[str, RewardTermCfg], env: "ManagerBasedRlEnv"):
        super().__init__(terms, env, section="env.rewards")
        self.check_outputs((env.num_envs,))
        n = env.num_envs
        self.reward = torch.zeros(n, device=env.device)
        self.episode_sums = {name: torch.zeros(n, device=env.device) for name in self.terms}
        """Per-term sum of weighted reward over the running episode, (num_envs,) each."""
        self.step_values = {name: torch.zeros(n, device=env.device) for name in self.terms}
        """Per-term weighted reward rate of the last step (before dt scaling), (num_envs,) each."""

    def compute(self, dt: float) -> torch.Tensor:
        self.reward.zero_()
        for name, cfg in self.cfgs.items():
            if cfg.weight == 0.0:
                continue
            value = self.call(name) * cfg.weight
            self.step_values[name].copy_(value)
            self.reward.add_(value, alpha=dt)
            self.episode_sums[name].add_(value, alpha=dt)
        return self.reward

    def episode_log_values(self, episode_length_s: float) -> dict[str, torch.Tensor]:
        """Per-env episode sum of each term divided by the nominal episode length, (num_envs,) each."""
        return {f"Episode_Reward/{name}": s / episode_length_s for name, s in self.episode_sums.items()}

    def reset(self, env_mask: torch.Tensor) -> None:
        for s in self.episode_sums.values():
            s.masked_fill_(env_mask, 0.0)
        self.reset_terms(env_mask)

    def table_header(self):
        return ("term", "function", "weight")

    def table_rows(self):
        return [(n, c.func.__qualname__, c.weight) for n, c in self.cfgs.items()]
