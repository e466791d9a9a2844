"""Shared fixtures. Environments are small (a few worlds on warp's CPU device) and built once per module."""

from __future__ import annotations

import pytest

from contact_explicit.rl.runner import make_env
from contact_explicit.tasks import load_task


def small_task(name: str = "Quadruped-Velocity", num_envs: int = 4, overrides: tuple[str, ...] = ()):
    """A task config shrunk for CPU tests."""
    return load_task(name, [f"env.num_envs={num_envs}", "agent.num_steps_per_env=4",
                            "agent.algorithm.num_mini_batches=2", *overrides])


@pytest.fixture(scope="module")
def velocity_env():
    env = make_env(small_task(), device="cpu", verbose=False)
    yield env
