"""Terminations: failures (``terminated``) and truncations (``time_outs``) kept apart."""

from __future__ import annotations

from typing import TYPE_CHECKING

import torch

from contact_explicit.managers.manager_base import ManagerBase
from contact_explicit.managers.term_cfg import TerminationTermCfg

if TYPE_CHECKING:
    from contact_explicit.envs.manager_based_rl_env import ManagerBasedRlEnv


class TerminationManager(ManagerBase):
    """ORs term conditions into ``terminated`` and ``time_outs`` (num_envs,) bool tensors."""

    title = "Terminations"

    def __init__(self, terms: dict[str, TerminationTermCfg], env: "ManagerBasedRlEnv"):
        super().__init__(terms, env, section="env.terminations")
        self.check_outputs((env.num_envs,))
        n = env.num_envs
        self.terminated = torch.zeros(n, dtype=torch.bool, device=env.device)
        self.time_outs = torch.zeros_like(self.terminated)
        self.term_dones = {name: torch.zeros_like(self.terminated) for name in self.terms}
        """Per-term condition of the last step, (num_envs,) bool each."""

    def compute(self) -> tuple[torch.Tensor, torch.Tensor]:
        self.terminated.zero_()
        self.time_outs.zero_()
        for name, cfg in self.cfgs.items():
            value = self.call(name).bool()
            self.term_dones[name].copy_(value)
            (self.time_outs if cfg.time_out else self.terminated).logical_or_(value)
        # A failure in the same step as a time-out is a failure: do not bootstrap it.
        self.time_outs.logical_and_(~self.terminated)
        return self.terminated, self.time_outs

    @property
    def dones(self) -> torch.Tensor:
        return self.terminated | self.time_outs

    def table_header(self):
        return ("term", "function", "time out")

    def table_rows(self):
        return [(n, c.func.__qualname__, c.time_out) for n, c in self.cfgs.items()]
