"""Curriculum terms: ``func(env, env_mask, **params)``, returning a value to log."""

from __future__ import annotations

from typing import TYPE_CHECKING

import torch

if TYPE_CHECKING:
    from contact_explicit.envs import ManagerBasedRlEnv


def modify_reward_weight(env: "ManagerBasedRlEnv", env_mask: torch.Tensor, term_name: str, weight: float,
                         num_steps: int) -> float:
    """Set reward ``term_name``'s weight to ``weight`` once ``num_steps`` env steps have passed."""
    cfg = env.reward_manager.cfgs[term_name]
    if env.common_step_counter >= num_steps:
        cfg.weight = weight
    return cfg.weight
