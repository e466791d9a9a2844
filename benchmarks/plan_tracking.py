"""How a contact-goal policy follows its plan over time: every ``--every`` steps, the mean distance
of feet to their footholds while wanted and touching, and of the base to the footholds' centre
(the quantity the progress rule limits), of the base yaw to the plan's reference yaw, and the mean
plan row reached.

    python benchmarks/plan_tracking.py --task Quadruped-MultiGait --checkpoint checkpoints/Quadruped-MultiGait.pt
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--task", default="Quadruped-MultiGait")
    p.add_argument("--checkpoint", required=True)
    p.add_argument("--num_envs", type=int, default=64)
    p.add_argument("--steps", type=int, default=400)
    p.add_argument("--every", type=int, default=50, help="steps per printed line")
    p.add_argument("--device", default="auto")
    p.add_argument("overrides", nargs="*", help="config overrides key.path=value")
    args = p.parse_args(argv)

    from contact_explicit.mdp.commands import ContactGoalCommand
    from contact_explicit.rl.runner import load_policy, make_env
    from contact_explicit.tasks import load_task
    from contact_explicit.utils.config import ConfigError
    from contact_explicit.utils.math import yaw_from_quat

    try:
        task = load_task(args.task, [*args.overrides, f"env.num_envs={args.num_envs}",
                                     "env.observations.policy.enable_corruption=false"])
        env = make_env(task, device=args.device, verbose=False)
        _, policy = load_policy(env, task, args.checkpoint)
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    goals = [t for t in env.command_manager.terms.values() if isinstance(t, ContactGoalCommand)]
    if not goals:
        p.error(f"task '{task.name}' has no ContactGoalCommand")
    g, robot = goals[0], env.robot
    obs = env.reset()
    policy.reset()
    err_sum = err_n = centre_sum = yaw_sum = 0.0
    with torch.inference_mode():
        for t in range(1, args.steps + 1):
            wanted, location = g.indicator.clone(), g.location.clone()
            centre = location[..., :2].mean(dim=1)
            obs, _, dones, _ = env.step(policy(obs))
            policy.reset(dones)
            both = wanted & robot.ee_contact
            err_sum += float(((location - robot.ee_pos_w).norm(dim=-1) * both).sum())
            err_n += float(both.sum())
            centre_sum += float((robot.root_pos_w[:, :2] - centre).norm(dim=1).mean())
            plan_yaw = g.theta0 + g.yaw_rate * g.row_time * g.row.float()
            yaw_err = torch.remainder(yaw_from_quat(robot.root_quat_w) - plan_yaw + torch.pi, 2 * torch.pi) - torch.pi
            yaw_sum += float(yaw_err.abs().mean())
            if t % args.every == 0:
                print(f"steps {t - args.every + 1:4d}-{t:4d}  foot-to-foothold {err_sum / max(err_n, 1):.3f} m  "
                      f"base-to-footholds-centre {centre_sum / args.every:.3f} m  "
                      f"yaw vs plan {yaw_sum / args.every:.3f} rad  plan row {g.row.float().mean():.1f}")
                err_sum = err_n = centre_sum = yaw_sum = 0.0
    return 0


if __name__ == "__main__":
    sys.exit(main())
