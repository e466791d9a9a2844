"""Shared fixtures. Environments are small (a few worlds on warp's CPU device) and built once per module."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
import torch

from contact_explicit.rl.runner import make_env
from contact_explicit.tasks import load_task

# The benchmark scripts (benchmarks/*.py) are tested as modules: importable from every test.
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))


def small_task(name: str = "Quadruped-Velocity", num_envs: int = 4, overrides: tuple[str, ...] = ()):
    """A task config shrunk for CPU tests."""
    return load_task(name, [f"env.num_envs={num_envs}", "agent.num_steps_per_env=4",
                            "agent.algorithm.num_mini_batches=2", *overrides])


class FlailPolicy:
    """Large random actions (feet lift and land at random), no recurrent state."""

    def __init__(self, num_actions: int):
        self.num_actions = num_actions

    def __call__(self, obs):
        return 2.0 * torch.rand(obs.batch_size[0], self.num_actions) - 1.0

    def reset(self, dones=None):
        pass


@pytest.fixture(scope="module")
def velocity_env():
    env = make_env(small_task(), device="cpu", verbose=False)
    yield env


def train_and_play(tmp_path, task: str, num_envs: int, play_steps: int, warmup_steps: int = 2) -> dict:
    """Train ``task`` one tiny iteration on the CPU, evaluate the checkpoint with play.py and
    return its metrics."""
    import hashlib
    import json

    import play
    import train

    assert train.main(["--task", task, "--num_envs", str(num_envs), "--max_iterations", "1", "--device", "cpu",
                       "--log_root", str(tmp_path), "agent.num_steps_per_env=4",
                       "agent.algorithm.num_mini_batches=2"]) == 0
    (run,) = (tmp_path / task).iterdir()
    out = tmp_path / "metrics.json"
    assert play.main(["--task", task, "--checkpoint", str(run / "model_0.pt"), "--num_envs", "2",
                      "--steps", str(play_steps), "--warmup_steps", str(warmup_steps), "--device", "cpu",
                      "--json", str(out)]) == 0
    data = json.loads(out.read_text())
    # The checkpoint is named by content and iteration too: evaluations often read a copy in /tmp.
    assert data["checkpoint_sha256"] == hashlib.sha256((run / "model_0.pt").read_bytes()).hexdigest()
    assert data["checkpoint_iteration"] == 0
    return data["metrics"]
