"""What the repose targets of a bimanual task demand, on its own target bank (full ranges, no
curriculum):

1. which targets the arms can reach: for sampled target poses of the object, IK from the default
   pose (plain MuJoCo) for each hand to its contact location on the object at that pose; the
   share of targets whose worse hand ends within 1 cm and 3 cm, and the median of that error (a
   target outside the arms' workspace costs pose error whatever the policy does);
2. the floor to beat: the mean position and rotation error of a box left at rest, over the
   whole bank.

    python benchmarks/bimanual_reach.py                       # training ranges
    python benchmarks/bimanual_reach.py --eval_ranges         # the paper's evaluation ranges
    python benchmarks/bimanual_reach.py --samples 100 env.commands.object_pose.params.pos_range.z=[0.05,0.4]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

#: The paper's evaluation ranges (benchmarks/bimanual_evals.sh uses the same).
EVAL_RANGES = ["env.commands.object_pose.params.pos_range.x=[0.0,0.2]",
               "env.commands.object_pose.params.pos_range.y=[-0.3,0.3]",
               "env.commands.object_pose.params.pos_range.z=[0.05,0.4]",
               *(f"env.commands.object_pose.params.rot_range.{a}=[-1.2,1.2]" for a in ("roll", "pitch", "yaw"))]


def worse_hand_ik_error(env, cmd, action: str, start_qpos: np.ndarray, pos, quat) -> np.ndarray:
    """For each object pose (positions (n, 3), orientations (n, 4), world frame): IK (plain MuJoCo,
    200 iterations) from ``start_qpos`` for each hand's joints of action term ``action`` to the
    hand's repose contact point on the object at that pose; the worse hand's distance left (m), (n,)."""
    import mujoco
    from scripted_lift import arm_chains

    from contact_explicit.sim.kinematics import site_ik
    from contact_explicit.utils.math import quat_apply

    mjm, chains = env.sim.mj_model, arm_chains(env, action)
    pos, quat = pos.cpu(), quat.cpu()
    local = cmd.local_contacts[0].cpu()                       # (num_ee, 3): the repose contacts
    worst = np.zeros(pos.shape[0])
    for k in range(pos.shape[0]):
        points = pos[k] + quat_apply(quat[k].expand(local.shape[0], 4), local)
        errors = []
        for e, (site, joints) in enumerate(zip(env.robot.ee_site_ids, chains)):
            data = mujoco.MjData(mjm)
            data.qpos[:] = start_qpos
            errors.append(site_ik(mjm, data, site, joints, points[e].numpy(), iters=200))
        worst[k] = max(errors)
    return worst


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--task", default="Humanoid-Bimanual")
    p.add_argument("--command", default="object_pose", help="the task's BimanualObjectCommand term")
    p.add_argument("--action", default="arms", help="the action term whose joints move the hands")
    p.add_argument("--samples", type=int, default=200, help="target poses (from the command's target bank)")
    p.add_argument("--seed", type=int, default=0, help="seed of the target bank")
    p.add_argument("--eval_ranges", action="store_true", help="the paper's evaluation ranges")
    p.add_argument("overrides", nargs="*", help="config overrides: key.path=value, or a YAML file of settings (cfg/recipes/)")
    args = p.parse_args(argv)

    import torch

    from contact_explicit.rl.runner import make_env
    from contact_explicit.tasks import load_task
    from contact_explicit.utils.config import ConfigError
    from contact_explicit.utils.math import quat_angle_error

    torch.manual_seed(args.seed)
    try:
        task = load_task(args.task, [*(EVAL_RANGES if args.eval_ranges else []), *args.overrides, "env.num_envs=1"])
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
    cmd = env.command_manager.terms[args.command]
    bank_pos, bank_quat = cmd.target_bank()
    n = min(args.samples, bank_pos.shape[0])
    worst = worse_hand_ik_error(env, cmd, args.action, env.sim.qpos[0].numpy(), bank_pos[:n], bank_quat[:n])
    ranges = "evaluation" if args.eval_ranges else "training"
    print(f"{args.task}, {n} repose targets ({ranges} ranges): both contact points within 1 cm "
          f"{np.mean(worst < 0.01):.0%}, within 3 cm {np.mean(worst < 0.03):.0%}; "
          f"median error of the worse hand {np.median(worst):.3f} m")
    bank = bank_pos.shape[0]
    rest_pos = (bank_pos - cmd.object.default_pos).norm(dim=1).mean()
    rest_rot = quat_angle_error(bank_quat, cmd.object.default_quat.expand(bank, 4)).mean()
    print(f"box left at rest, all {bank} targets of the bank: position error {rest_pos:.3f} m, "
          f"rotation error {rest_rot:.3f} rad")
    return 0


if __name__ == "__main__":
    sys.exit(main())
