"""Termination terms: pure functions returning ``(num_envs,)`` bool tensors."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import torch

if TYPE_CHECKING:
    from contact_explicit.envs import ManagerBasedRlEnv


def time_out(env: "ManagerBasedRlEnv") -> torch.Tensor:
    """The episode reached ``max_episode_length`` (use with ``time_out: true``)."""
    return env.episode_length_buf >= env.max_episode_length


def illegal_contact(env: "ManagerBasedRlEnv", sensor: str) -> torch.Tensor:
    """Any body of contact-sensor group ``sensor`` (scene.contact_sensors) touches the world."""
    return env.contact_found(sensor).any(dim=1)


def bad_orientation(env: "ManagerBasedRlEnv", limit_angle: float = math.pi / 2) -> torch.Tensor:
    """The base tilted more than ``limit_angle`` (rad) from upright."""
    cos_tilt = -env.robot.projected_gravity_b[:, 2]
    return cos_tilt < math.cos(limit_angle)


def root_height_below(env: "ManagerBasedRlEnv", minimum_height: float) -> torch.Tensor:
    """The base fell below ``minimum_height`` (m)."""
    return env.robot.root_pos_w[:, 2] < minimum_height
