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
        n, k = env.num_envs, len(self.terms)
        self.reward = torch.zeros(n, device=env.device)
        # One (num_terms, num_envs) tensor each, so the weighting and sums are single kernels;
        # the per-term dicts below are row views of them.
        self._values = torch.zeros(k, n, device=env.device)
        self._sums = torch.zeros(k, n, device=env.device)
        self._zeros = torch.zeros(n, device=env.device)
        self._weights_key: tuple[float, ...] | None = None
        self._weights = torch.zeros(k, 1, device=env.device)
        self.episode_sums = dict(zip(self.terms, self._sums.unbind(0)))
        """Per-term sum of weighted reward over the running episode, (num_envs,) each."""
        self.step_values = dict(zip(self.terms, self._values.unbind(0)))
        """Per-term weighted reward rate of the last step (before dt scaling), (num_envs,) each."""

    def _weight_column(self) -> torch.Tensor:
        # Weights may change (curricula); rebuild the device copy only when they do.
        key = tuple(cfg.weight for cfg in self.cfgs.values())
        if key != self._weights_key:
            self._weights = torch.tensor(key, dtype=torch.float32, device=self.env.device)[:, None]
            self._weights_key = key
        return self._weights

    def compute(self, dt: float) -> torch.Tensor:
        weights = self._weight_column()
        raw = torch.stack([self.call(name) if cfg.weight != 0.0 else self._zeros
                           for name, cfg in self.cfgs.items()]) if self.cfgs else self._values
        torch.mul(raw, weights, out=self._values)
        self._sums.add_(self._values, alpha=dt)
        torch.sum(self._values, dim=0, out=self.reward)
        self.reward.mul_(dt)
        return self.reward

    def episode_log_values(self, episode_length_s: float) -> dict[str, torch.Tensor]:
        """Per-env episode sum of each term divided by the nominal episode length, (num_envs,) each."""
        scaled = self._sums / episode_length_s
        return {f"Episode_Reward/{name}": row for name, row in zip(self.terms, scaled.unbind(0))}

    def reset(self, env_mask: torch.Tensor) -> None:
        self._sums.masked_fill_(env_mask[None, :], 0.0)
        self.reset_terms(env_mask)

    def table_header(self):
        return ("term", "function", "weight")

    def table_rows(self):
        return [(n, c.func.__qualname__, c.weight) for n, c in self.cfgs.items()]
