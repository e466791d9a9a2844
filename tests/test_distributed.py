"""torchrun settings without GPUs: device, seed and which rank writes."""

from __future__ import annotations

import pytest

from contact_explicit.rl.distributed import distributed_context
from contact_explicit.utils.config import ConfigError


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
    with pytest.raises(ConfigError, match="rank 1 must use cuda:1"):
        distributed_context("cuda:0", 7, environ={"WORLD_SIZE": "2", "RANK": "1", "LOCAL_RANK": "1"})
