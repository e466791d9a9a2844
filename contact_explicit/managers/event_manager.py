"""Events: state and model randomisation at start-up, at reset and at per-env random intervals."""

from __future__ import annotations

from typing import TYPE_CHECKING

import torch

from contact_explicit.managers.manager_base import ManagerBase
from contact_explicit.managers.term_cfg import EventTermCfg
from contact_explicit.utils.batched import masked_assign_, sample_uniform
from contact_explicit.utils.config import ConfigError

if TYPE_CHECKING:
    from contact_explicit.envs.manager_based_rl_env import ManagerBasedRlEnv


class EventManager(ManagerBase):
    """Runs event terms ``func(env, env_mask, **params)`` by mode, in config order."""

    title = "Events"
    num_call_args = 1

    def __init__(self, terms: dict[str, EventTermCfg], env: "ManagerBasedRlEnv"):
        super().__init__(terms, env, section="env.events")
        self.interval_time_left: dict[str, torch.Tensor] = {}
        for name, cfg in self.cfgs.items():
            if cfg.mode == "interval":
                if cfg.interval_range_s is None:
                    raise ConfigError(f"env.events.{name}: interval events need interval_range_s")
                left = self.interval_time_left[name] = torch.zeros(env.num_envs, device=env.device)
                self._draw(cfg, torch.ones(env.num_envs, dtype=torch.bool, device=env.device), left)

    def _draw(self, cfg: EventTermCfg, mask: torch.Tensor, time_left: torch.Tensor) -> None:
        """Draw a new interval (s) into ``time_left`` (num_envs,) where ``mask`` is set."""
        lo, hi = cfg.interval_range_s
        masked_assign_(time_left, mask, sample_uniform(lo, hi, time_left.shape, time_left.device))

    def apply(self, mode: str, env_mask: torch.Tensor, dt: float = 0.0) -> None:
        """Fire the events of ``mode`` for the environments in ``env_mask`` (interval: due ones)."""
        for name, cfg in self.cfgs.items():
            if cfg.mode != mode:
                continue
            if mode == "interval":
                left = self.interval_time_left[name]
                left -= dt
                due = left <= 0.0
                self._draw(cfg, due, left)
                self.call(name, due)
            else:
                self.call(name, env_mask)

    def reset(self, env_mask: torch.Tensor) -> None:
        for name, left in self.interval_time_left.items():
            self._draw(self.cfgs[name], env_mask, left)
        self.reset_terms(env_mask)

    def table_header(self):
        return ("term", "function", "mode", "interval (s)")

    def table_rows(self):
        return [(n, c.func.__qualname__, c.mode, c.interval_range_s or "-") for n, c in self.cfgs.items()]
