"""A vectorised drop-in for rsl-rl's ``split_and_pad_trajectories``.

rsl-rl's recurrent mini-batch generator cuts the rollout at every done into trajectories and pads
them to the rollout length, once per PPO update. Its own version does that with ``torch.split``
into one tensor per trajectory and ``pad_sequence``: a Python loop over ~10 k trajectories at
8192 envs, the likely bulk of the ~0.19 s of each 0.6 s update that an H100 spends outside the
gradient steps (inferred from timings, docs/benchmarks.md; not profiled). This one computes
each step's trajectory and time index with a cumulative sum and scatters all steps at once; the
outputs are identical (tests/test_train.py compares them).
"""

from __future__ import annotations

import torch
from rsl_rl.storage import rollout_storage
from tensordict import TensorDict

_RSL_RL_SPLIT = rollout_storage.split_and_pad_trajectories


def _trajectory_index(dones: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, int]:
    """Per step of the env-major flattened rollout, its trajectory and its time within it, plus
    each trajectory's length and their number. ``dones`` is (time, num_envs[, 1]); a rollout's
    last step ends a trajectory whatever its done flag."""
    steps, num_envs = dones.shape[:2]
    ends = dones.reshape(steps, num_envs).bool().clone()
    ends[-1] = True
    ends = ends.transpose(0, 1).reshape(-1).long()                      # (num_envs * time,) env-major
    trajectory = torch.cumsum(ends, 0) - ends                           # trajectories ended before
    index = torch.arange(ends.numel(), device=dones.device)
    starts = torch.cat([ends.new_ones(1), ends[:-1]]).bool()            # step after an end
    time = index - torch.cummax(torch.where(starts, index, 0), 0).values
    num_trajectories = int(ends.sum())  # a host read, as rsl-rl's own (nonzero, tolist): sizes the output
    lengths = torch.bincount(trajectory, minlength=num_trajectories)
    return trajectory, time, lengths, num_trajectories


def _pad(values: torch.Tensor, trajectory: torch.Tensor, time: torch.Tensor, num_trajectories: int) -> torch.Tensor:
    """(time, num_envs, ...) rollout values -> (time, num_trajectories, ...), zero-padded."""
    steps = values.shape[0]
    flat = values.transpose(0, 1).flatten(0, 1)
    out = values.new_zeros(steps * num_trajectories, *values.shape[2:])
    out.index_copy_(0, time * num_trajectories + trajectory, flat)
    return out.view(steps, num_trajectories, *values.shape[2:])


def split_and_pad_trajectories(tensor: torch.Tensor | TensorDict, dones: torch.Tensor):
    """Same contract as ``rsl_rl.utils.split_and_pad_trajectories``: the rollout (time, num_envs,
    ...) cut into trajectories at the dones, each zero-padded to the rollout length, as
    (time, num_trajectories, ...), with (time, num_trajectories) masks of the valid steps."""
    trajectory, time, lengths, n = _trajectory_index(dones)
    if isinstance(tensor, TensorDict):
        padded = TensorDict({k: _pad(v, trajectory, time, n) for k, v in tensor.items()},
                            batch_size=[tensor.batch_size[0], n], device=tensor.device)
    else:
        padded = _pad(tensor, trajectory, time, n)
    masks = lengths > torch.arange(tensor.shape[0], device=dones.device).unsqueeze(1)
    return padded, masks


def use_trajectory_split(vectorised: bool = True) -> None:
    """Make rsl-rl's rollout storage cut recurrent mini-batches with :func:`split_and_pad_trajectories`
    (``vectorised``) or with rsl-rl's own function. Its generator looks the function up in its
    module when an update starts, so the choice holds for every runner of the process from then on."""
    rollout_storage.split_and_pad_trajectories = split_and_pad_trajectories if vectorised else _RSL_RL_SPLIT
