"""Per-process settings under ``torchrun``: device, seed and which rank writes.

rsl-rl's runner enables its distributed PPO by itself when ``WORLD_SIZE > 1`` (NCCL gradient
averaging); each rank builds its own environments on ``cuda:LOCAL_RANK`` with its own seed and
only rank 0 logs and saves. ``--device cpu`` runs every rank on the CPU instead, averaging
over gloo (``Runner``): slow, but the same code path, for tests and debugging without GPUs.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

from contact_explicit.utils.config import ConfigError

#: NVLink multicast stays off in NCCL, PyTorch's symmetric memory and NVSHMEM: on shared
#: multi-GPU hosts a program using it can take the host's GPUs out of service. Set before NCCL
#: initialises.
NCCL_DEFAULTS = {"NCCL_NVLS_ENABLE": "0", "TORCH_SYMM_MEM_DISABLE_MULTICAST": "1", "NVSHMEM_DISABLE_NVLS": "1"}


def set_nccl_defaults(environ: dict | None = None) -> None:
    """Put :data:`NCCL_DEFAULTS` into ``environ`` (default ``os.environ``) where not set already."""
    env = os.environ if environ is None else environ
    for key, value in NCCL_DEFAULTS.items():
        env.setdefault(key, value)


@dataclass
class DistributedContext:
    """What one process of a (possibly single-process) run uses."""

    world_size: int
    """Number of processes (GPUs)."""
    rank: int
    """Global rank of this process."""
    local_rank: int
    """Rank on this host (selects the GPU)."""
    device: str
    """Torch/warp device of this process."""
    seed: int
    """Seed of this process (base seed + rank, so ranks sample different experience)."""

    @property
    def is_main(self) -> bool:
        """Only rank 0 writes logs and checkpoints."""
        return self.rank == 0


def distributed_context(device: str, seed: int, environ: dict | None = None) -> DistributedContext:
    """Read torchrun's ``WORLD_SIZE``, ``RANK`` and ``LOCAL_RANK``; pick device and seed."""
    env = os.environ if environ is None else environ
    world_size = int(env.get("WORLD_SIZE", "1"))
    rank = int(env.get("RANK", "0"))
    local_rank = int(env.get("LOCAL_RANK", "0"))
    if world_size > 1:
        # "cpu" keeps every rank on the CPU (gloo averages the gradients): the path without GPUs.
        if device != "cpu":
            if device not in ("auto", "cuda") and device != f"cuda:{local_rank}":
                raise ConfigError(f"--device {device} conflicts with torchrun: rank {rank} must use cuda:{local_rank} "
                                  "(pass --device auto or cuda, or cpu for CPU processes)")
            device = f"cuda:{local_rank}"
        set_nccl_defaults(env)
    else:
        # Imported here: play.py and train.py import this module before they may choose MuJoCo's
        # OpenGL backend (which binds when mujoco is first imported).
        from contact_explicit.sim.simulation import resolve_device

        device = resolve_device(device)
    return DistributedContext(world_size, rank, local_rank, device, seed + rank)
