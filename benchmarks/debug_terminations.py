"""Which termination ends episodes: steps a task with zero or random actions and prints, per step,
how many environments each termination term fired in, plus base height and foot contacts.

    python benchmarks/debug_terminations.py --task Quadruped-Velocity --num_envs 64 --steps 40
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def main() -> int:
    p = argparse.ArgumentParser()
    p.add_argument("--task", required=True)
    p.add_argument("--num_envs", type=int, default=64)
    p.add_argument("--steps", type=int, default=40)
    p.add_argument("--device", default="auto")
    p.add_argument("--action_std", type=float, default=0.0)
    args = p.parse_args()
    from contact_explicit.rl.runner import make_env
    from contact_explicit.tasks import load_task

    env = make_env(load_task(args.task, [f"env.num_envs={args.num_envs}"]), device=args.device, verbose=False)
    for step in range(args.steps):
        a = torch.randn(env.num_envs, env.num_actions, device=env.device) * args.action_std
        env.step(a)
        fired = {k: int(v.sum()) for k, v in env.termination_manager.term_dones.items()}
        print(f"step {step:3d} fired {fired} base z {env.robot.root_pos_w[:, 2].mean():.3f} "
              f"feet in contact {env.robot.ee_contact.float().mean():.2f} "
              f"ep len {env.episode_length_buf.float().mean():.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
