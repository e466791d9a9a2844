"""Which repose targets the arms can reach: for sampled target poses of the object, IK from the
default pose (plain MuJoCo) for each hand to its contact point on the object at that pose; prints
the share of targets whose worse hand ends within 1 cm and 3 cm, and the median of that error.
A target outside the arms' workspace costs pose error whatever the policy does.

    python benchmarks/bimanual_reach.py                       # training ranges
    python benchmarks/bimanual_reach.py --samples 100 env.commands.object_pose.params.pos_range.z=[0.05,0.4]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--task", default="Humanoid-Bimanual")
    p.add_argument("--command", default="object_pose", help="the task's BimanualObjectCommand term")
    p.add_argument("--action", default="arms", help="the action term whose joints move the hands")
    p.add_argument("--samples", type=int, default=200, help="target poses (from the command's target bank)")
    p.add_argument("--seed", type=int, default=0, help="seed of the target bank")
    p.add_argument("overrides", nargs="*", help="config overrides key.path=value")
    args = p.parse_args(argv)

    import mujoco
    import torch
    from scripted_lift import arm_chains

    from contact_explicit.rl.runner import make_env
    from contact_explicit.sim.kinematics import site_ik
    from contact_explicit.tasks import load_task
    from contact_explicit.utils.config import ConfigError
    from contact_explicit.utils.math import quat_apply

    torch.manual_seed(args.seed)
    try:
        task = load_task(args.task, [*args.overrides, "env.num_envs=1"])
        task.env.curriculum = {}   # the task's full ranges, not a training curriculum's start
        env = make_env(task, device="cpu", verbose=False)
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    for kind, name, terms in (("command", args.command, env.command_manager.terms),
                              ("action", args.action, env.action_manager.terms)):
        if name not in terms:
            p.error(f"task '{args.task}' has no {kind} term '{name}'; it has: {', '.join(terms)}")
    env.reset()
    cmd, mjm = env.command_manager.terms[args.command], env.sim.mj_model
    chains = arm_chains(env, args.action)
    start = mujoco.MjData(mjm)
    start.qpos[:] = env.sim.qpos[0].numpy()
    n = min(args.samples, cmd._bank_pos.shape[0])
    worst = np.zeros(n)
    for k in range(n):
        points = cmd._bank_pos[k] + quat_apply(cmd._bank_quat[k].expand(env.robot.num_ee, 4), cmd.local_contacts[0])
        errors = []
        for e, (site, joints) in enumerate(zip(env.robot.ee_site_ids, chains)):
            data = mujoco.MjData(mjm)
            data.qpos[:] = start.qpos
            errors.append(site_ik(mjm, data, site, joints, points[e].numpy(), iters=200))
        worst[k] = max(errors)
    print(f"{args.task}, {n} repose targets: both contact points within 1 cm {np.mean(worst < 0.01):.0%}, "
          f"within 3 cm {np.mean(worst < 0.03):.0%}; median error of the worse hand {np.median(worst):.3f} m")
    return 0


if __name__ == "__main__":
    sys.exit(main())
