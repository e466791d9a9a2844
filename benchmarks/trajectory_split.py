"""Time rsl-rl's ``split_and_pad_trajectories`` against the vectorised one (contact_explicit/rl/storage.py)
on a rollout of the training's shape, in one run on one device: the part of each PPO update that
cuts the recurrent mini-batches, isolated from the gradient steps.

    python benchmarks/trajectory_split.py --num_envs 8192 --device cuda
    python benchmarks/trajectory_split.py --num_envs 8192 --device cpu --obs_dims 48,57

Each call splits every observation group of the rollout (``--obs_dims``: the policy's and the
critic's sizes) as rsl-rl's generator does once per update. Dones are drawn so that episodes end
at ``--episode_steps`` on average; rsl-rl's loop grows with the number of trajectories.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import torch
from tensordict import TensorDict

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from contact_explicit.rl.storage import _RSL_RL_SPLIT, split_and_pad_trajectories  # noqa: E402


def _sync(device: torch.device) -> None:
    if device.type == "cuda":
        torch.cuda.synchronize(device)


def _time(fn, reps: int, device: torch.device) -> float:
    fn()                                                      # warm-up (allocator, kernels)
    _sync(device)
    start = time.perf_counter()
    for _ in range(reps):
        fn()
    _sync(device)
    return (time.perf_counter() - start) / reps


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--num_envs", type=int, default=8192)
    p.add_argument("--steps", type=int, default=24, help="rollout length (num_steps_per_env)")
    p.add_argument("--obs_dims", default="48,57", help="observation group sizes, comma-separated")
    p.add_argument("--episode_steps", type=float, default=100.0, help="mean episode length of the drawn dones")
    p.add_argument("--reps", type=int, default=5)
    p.add_argument("--device", default="cuda" if torch.cuda.is_available() else "cpu")
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args(argv)
    if args.num_envs < 1 or args.steps < 1:
        p.error(f"--num_envs and --steps must be >= 1, got {args.num_envs} and {args.steps}")
    try:
        dims = [int(d) for d in args.obs_dims.split(",")]
    except ValueError:
        p.error(f"--obs_dims must be comma-separated integers, got '{args.obs_dims}'")
    device = torch.device(args.device)
    gen = torch.Generator(device="cpu").manual_seed(args.seed)
    dones = (torch.rand(args.steps, args.num_envs, 1, generator=gen) < 1.0 / args.episode_steps).to(device)
    obs = TensorDict({f"group{i}": torch.randn(args.steps, args.num_envs, d, generator=gen).to(device)
                      for i, d in enumerate(dims)}, batch_size=[args.steps, args.num_envs], device=device)
    (ours, ours_masks), (theirs, theirs_masks) = split_and_pad_trajectories(obs, dones), _RSL_RL_SPLIT(obs, dones)
    same = torch.equal(ours_masks, theirs_masks) and all(torch.equal(ours[k], theirs[k]) for k in obs.keys())
    n_traj = ours_masks.shape[1]
    t_rsl = _time(lambda: _RSL_RL_SPLIT(obs, dones), args.reps, device)
    t_vec = _time(lambda: split_and_pad_trajectories(obs, dones), args.reps, device)
    name = torch.cuda.get_device_name(device) if device.type == "cuda" else "cpu"
    print(f"trajectory split on {name}: {args.num_envs} envs x {args.steps} steps, groups {dims}, "
          f"{n_traj} trajectories; outputs identical: {same}")
    print(f"  rsl-rl split_and_pad_trajectories   {1000 * t_rsl:9.2f} ms per call")
    print(f"  vectorised (contact_explicit)       {1000 * t_vec:9.2f} ms per call   ({t_rsl / t_vec:.1f}x)")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
