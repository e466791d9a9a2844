"""A vectorised drop-in for rsl-rl's ``split_and_pad_trajectories``.

rsl-rl's recurrent mini-batch generator cuts the rollout at every done into trajectories and pads
them to the rollout length, once per PPO update. Its own version does that with ``torch.split``
into one tensor per trajectory and ``pad_sequence``: a Python loop over ~10 k trajectories at
8192 envs, the likely bulk of the ~0.19 s of each 0.6 s update that an H100 spends outside the
gradient steps (inferred from timings, docs/benchmarks.md; not profiled). This one computes
each step's trajectory and time index with a cumulative sum and scatters all steps at once; the
outputs are identical (tests/test_train.py compares them).

The generator itself then cuts each mini-batch's trajectories out with bounds that are device
tensors (``first_traj:last_traj``) and boolean masks, about six host syncs per mini-batch: each
stalls the queue of launches that keeps the GPU busy. :func:`recurrent_mini_batch_generator`
reads all bounds once per update and yields the same batches.
"""

from __future__ import annotations

import torch
from rsl_rl.storage import rollout_storage
from tensordict import TensorDict

_RSL_RL_SPLIT = rollout_storage.split_and_pad_trajectories
_RSL_RL_GENERATOR = rollout_storage.RolloutStorage.recurrent_mini_batch_generator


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


def _split_and_pad(tensor: torch.Tensor | TensorDict, dones: torch.Tensor):
    """:func:`split_and_pad_trajectories`'s outputs, plus the per-step trajectory and time
    indices and the number of trajectories it cut them with (see :func:`_trajectory_index`)."""
    trajectory, time, lengths, n = _trajectory_index(dones)
    if isinstance(tensor, TensorDict):
        padded = TensorDict({k: _pad(v, trajectory, time, n) for k, v in tensor.items()},
                            batch_size=[tensor.batch_size[0], n], device=tensor.device)
    else:
        padded = _pad(tensor, trajectory, time, n)
    masks = lengths > torch.arange(tensor.shape[0], device=dones.device).unsqueeze(1)
    return padded, masks, trajectory, time, n


def split_and_pad_trajectories(tensor: torch.Tensor | TensorDict, dones: torch.Tensor):
    """Same contract as ``rsl_rl.utils.split_and_pad_trajectories``: the rollout (time, num_envs,
    ...) cut into trajectories at the dones, each zero-padded to the rollout length, as
    (time, num_trajectories, ...), with (time, num_trajectories) masks of the valid steps."""
    padded, masks, *_ = _split_and_pad(tensor, dones)
    return padded, masks


def recurrent_mini_batch_generator(self: rollout_storage.RolloutStorage, num_mini_batches: int,
                                   num_epochs: int = 8):
    """rsl-rl's ``RolloutStorage.recurrent_mini_batch_generator`` (5.5.1) with its per-mini-batch
    host syncs gone: the same batches, in the same order (tests/test_train.py compares them).

    Mini-batch ``i`` holds envs ``[i * b, (i + 1) * b)`` (``b = num_envs // num_mini_batches``) and
    the trajectories that start in them; trajectories are numbered env-major, so its trajectories
    run from the first one of env ``i * b`` to the first one of env ``(i + 1) * b``. Those bounds
    and the starts' positions come from the split's own trajectory index and are read once per
    update (with the split's count, three host reads); the rollout's saved hidden states at the
    starts are gathered once and sliced with plain integers after that.
    """
    if self.training_type != "rl":
        raise ValueError("This function is only available for reinforcement learning training.")
    padded_obs, trajectory_masks, trajectory, time, n = _split_and_pad(self.observations, self.dones)
    size = self.num_envs // num_mini_batches
    steps = self.dones.shape[0]
    first_of_env = torch.cat([trajectory.view(self.num_envs, steps)[:, 0], trajectory.new_tensor([n])])
    bounds = first_of_env[:size * num_mini_batches + 1:size].tolist()      # (num_mini_batches + 1,)
    start_index = (time == 0).nonzero().squeeze(1)                         # env-major step of each start

    def at_starts(saved: list[torch.Tensor] | None):
        """Saved (time, layers, num_envs, hidden) states at the trajectory starts, (trajectories, layers, hidden)."""
        if saved is None:
            return None
        return [h.permute(2, 0, 1, 3).flatten(0, 1).index_select(0, start_index) for h in saved]

    def batch_of(states: list[torch.Tensor] | None, first: int, last: int):
        """The mini-batch's initial states, (layers, trajectories, hidden); a GRU's one tensor unwrapped."""
        if states is None:
            return None
        cut = [h[first:last].transpose(1, 0).contiguous() for h in states]
        return cut[0] if len(cut) == 1 else tuple(cut)

    states_a, states_c = at_starts(self.saved_hidden_state_a), at_starts(self.saved_hidden_state_c)
    for _ in range(num_epochs):
        for i in range(num_mini_batches):
            start, stop, first, last = i * size, (i + 1) * size, bounds[i], bounds[i + 1]
            yield rollout_storage.RolloutStorage.Batch(
                observations=padded_obs[:, first:last],
                actions=self.actions[:, start:stop],
                values=self.values[:, start:stop],
                advantages=self.advantages[:, start:stop],
                returns=self.returns[:, start:stop],
                old_actions_log_prob=self.actions_log_prob[:, start:stop],
                old_distribution_params=tuple(p[:, start:stop] for p in self.distribution_params),
                hidden_states=(batch_of(states_a, first, last), batch_of(states_c, first, last)),
                masks=trajectory_masks[:, first:last],
            )


def use_trajectory_split(vectorised: bool = True) -> None:
    """Make rsl-rl's rollout storage cut recurrent mini-batches with :func:`split_and_pad_trajectories`
    and :func:`recurrent_mini_batch_generator` (``vectorised``) or with rsl-rl's own functions. Both
    are looked up on rsl-rl's module and class when an update starts, so the choice holds for every
    runner of the process from then on."""
    rollout_storage.split_and_pad_trajectories = split_and_pad_trajectories if vectorised else _RSL_RL_SPLIT
    rollout_storage.RolloutStorage.recurrent_mini_batch_generator = (
        recurrent_mini_batch_generator if vectorised else _RSL_RL_GENERATOR)
