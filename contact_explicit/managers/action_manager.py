"""Actions: the policy's vector split across action terms, each writing actuator targets."""

from __future__ import annotations

from typing import TYPE_CHECKING

import torch

from contact_explicit.managers.manager_base import ManagerBase, ManagerTerm
from contact_explicit.managers.term_cfg import ActionTermCfg

if TYPE_CHECKING:
    from contact_explicit.envs.manager_based_rl_env import ManagerBasedRlEnv


class ActionTerm(ManagerTerm):
    """Owns ``action_dim`` entries of the action vector and turns them into simulator inputs."""

    action_dim: int
    action_slice: slice
    """Its entries of the action vector (set by the action manager)."""

    def process(self, actions: torch.Tensor) -> None:
        """Store the raw slice (num_envs, action_dim) and compute targets."""
        raise NotImplementedError

    def apply(self) -> None:
        """Write targets into the simulation's control buffer (once per environment step)."""
        raise NotImplementedError


class ActionManager(ManagerBase):
    """Splits actions across terms in order; keeps the current and previous raw actions."""

    title = "Actions"

    def __init__(self, terms: dict[str, ActionTermCfg], env: "ManagerBasedRlEnv"):
        super().__init__(terms, env, section="env.actions")
        for name, term in self.terms.items():
            if not isinstance(term, ActionTerm):
                raise TypeError(f"env.actions.{name}.func must be an ActionTerm class, got {term!r}")
        start = 0
        for term in self.terms.values():
            term.action_slice = slice(start, start + term.action_dim)
            start += term.action_dim
        self.total_dim = start
        self.action = torch.zeros(env.num_envs, self.total_dim, device=env.device)
        """Raw actions of this step, (num_envs, action_dim)."""
        self.prev_action = torch.zeros_like(self.action)
        """Raw actions of the previous step, (num_envs, action_dim)."""

    def process(self, actions: torch.Tensor) -> None:
        if actions.shape != self.action.shape:
            raise ValueError(f"actions must have shape {tuple(self.action.shape)}, got {tuple(actions.shape)}")
        self.prev_action.copy_(self.action)
        self.action.copy_(actions)
        for term in self.terms.values():
            term.process(self.action[:, term.action_slice])

    def apply(self) -> None:
        for term in self.terms.values():
            term.apply()

    def reset(self, env_mask: torch.Tensor) -> None:
        m = env_mask[:, None]
        self.action.masked_fill_(m, 0.0)
        self.prev_action.masked_fill_(m, 0.0)
        self.reset_terms(env_mask)

    def table_header(self):
        return ("term", "class", "dim")

    def table_rows(self):
        return [(n, type(t).__qualname__, t.action_dim) for n, t in self.terms.items()]
