"""Curricula: rules run at each reset that adapt the task (ranges, weights) as training goes."""

from __future__ import annotations

from typing import TYPE_CHECKING

import torch

from contact_explicit.managers.manager_base import ManagerBase
from contact_explicit.managers.term_cfg import CurriculumTermCfg

if TYPE_CHECKING:
    from contact_explicit.envs.manager_based_rl_env import ManagerBasedRlEnv


class CurriculumManager(ManagerBase):
    """Calls ``func(env, env_mask, **params)``; a returned number is logged as ``Curriculum/<term>``."""

    title = "Curriculum"
    num_call_args = 1

    def __init__(self, terms: dict[str, CurriculumTermCfg], env: "ManagerBasedRlEnv"):
        super().__init__(terms, env, section="env.curriculum")
        self.state: dict[str, float | torch.Tensor] = {}

    def compute(self, env_mask: torch.Tensor) -> None:
        for name in self.terms:
            value = self.call(name, env_mask)
            if value is not None:
                self.state[name] = value

    def log(self) -> dict[str, float | torch.Tensor]:
        return {f"Curriculum/{name}": v for name, v in self.state.items()}
