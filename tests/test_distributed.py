"""torchrun without GPUs: device, seed and which rank writes; two CPU ranks training together."""

from __future__ import annotations

import os
import socket
import subprocess
import sys
from pathlib import Path

import pytest
import torch

from contact_explicit.rl.distributed import distributed_context
from contact_explicit.rl.ppo import EntropyDecayPPO
from contact_explicit.utils.config import ConfigError

REPO = Path(__file__).resolve().parents[1]


def test_single_process_keeps_device_and_seed():
    ctx = distributed_context("cpu", 7, environ={})
    assert (ctx.world_size, ctx.rank, ctx.device, ctx.seed, ctx.is_main) == (1, 0, "cpu", 7, True)


def test_each_rank_gets_its_gpu_and_seed_and_only_rank_0_writes():
    environ = {"WORLD_SIZE": "2", "RANK": "1", "LOCAL_RANK": "1"}
    ctx = distributed_context("auto", 7, environ=environ)
    assert (ctx.device, ctx.seed, ctx.is_main) == ("cuda:1", 8, False)
    assert environ["NCCL_NVLS_ENABLE"] == "0"
    assert environ["TORCH_SYMM_MEM_DISABLE_MULTICAST"] == "1" and environ["NVSHMEM_DISABLE_NVLS"] == "1"
    ctx0 = distributed_context("cuda", 7, environ={"WORLD_SIZE": "2", "RANK": "0", "LOCAL_RANK": "0"})
    assert (ctx0.device, ctx0.seed, ctx0.is_main) == ("cuda:0", 7, True)


def test_conflicting_device_is_rejected():
    with pytest.raises(ConfigError, match="rank 1 must use cuda:1 .*or cpu for CPU processes"):
        distributed_context("cuda:0", 7, environ={"WORLD_SIZE": "2", "RANK": "1", "LOCAL_RANK": "1"})


class ParameterDumpingPPO(EntropyDecayPPO):
    """EntropyDecayPPO that writes its actor's state (parameters and normaliser) after every
    update, one file per rank (into $CE_TEST_DUMP): what the two-rank test compares."""

    def update(self) -> dict:
        out = super().update()
        torch.save(self.actor.state_dict(), Path(os.environ["CE_TEST_DUMP"]) / f"rank{os.environ['RANK']}_{self.num_updates}.pt")
        return out


def _flat(state: dict) -> torch.Tensor:
    return torch.cat([t.flatten().float() for t in state.values()])


def test_two_cpu_ranks_under_torchrun_average_gradients_and_only_rank_0_writes(tmp_path):
    # The whole torchrun path of train.py on CPU processes (gloo in place of NCCL): each rank
    # collects its own rollouts (seed + rank), rsl-rl averages the gradients, so the ranks' networks
    # stay equal while they learn; only rank 0 logs and saves.
    dump, logs = tmp_path / "dump", tmp_path / "logs"
    dump.mkdir()
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    cmd = [sys.executable, "-m", "torch.distributed.run", "--nproc_per_node=2", f"--master_port={port}",
           str(REPO / "train.py"), "--task", "Quadruped-Velocity", "--device", "cpu", "--num_envs", "4",
           "--max_iterations", "2", "--log_root", str(logs), "agent.num_steps_per_env=4",
           "agent.algorithm.num_mini_batches=2", "agent.save_interval=1",
           "agent.algorithm.class_name=tests.test_distributed:ParameterDumpingPPO"]
    done = subprocess.run(cmd, cwd=REPO, env={**os.environ, "CE_TEST_DUMP": str(dump)}, capture_output=True,
                          text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    (run,) = (logs / "Quadruped-Velocity").iterdir()                # one run folder: rank 0's
    assert {"model_0.pt", "model_1.pt"} <= {p.name for p in run.iterdir()}
    state = {(r, u): _flat(torch.load(dump / f"rank{r}_{u}.pt")) for r in (0, 1) for u in (1, 2)}
    for update in (1, 2):
        assert torch.equal(state[0, update], state[1, update])      # averaged gradients, equal steps
    assert not torch.equal(state[0, 1], state[0, 2])                  # and they learn
    saved = torch.load(run / "model_1.pt", weights_only=False)["actor_state_dict"]
    assert torch.equal(_flat(saved), state[0, 2])                     # rank 0 saved what both hold
