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

    def state_dict(self) -> dict:
        """What a resumed run needs to continue the curricula: the env-step counter (step-based
        schedules read it) and each class term's ``state_dict()``."""
        terms = {name: term.state_dict() for name, term in self.terms.items() if hasattr(term, "state_dict")}
        return {"common_step_counter": int(self.env.common_step_counter), "terms": terms}

    def load_state_dict(self, state: dict) -> list[str]:
        """Restore :meth:`state_dict`; returns the saved terms this env does not have (they are skipped)."""
        self.env.common_step_counter = int(state.get("common_step_counter", 0))
        skipped = []
        for name, term_state in state.get("terms", {}).items():
            term = self.terms.get(name)
            if term is None or not hasattr(term, "load_state_dict"):
                skipped.append(name)
                continue
            term.load_state_dict(term_state)
        return skipped
