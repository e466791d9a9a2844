"""Pose errors of a box that never moves: the floor any repose policy must beat. Draws the task's
repose target bank (full ranges, no curriculum) and prints the mean position and rotation error
of the object at its rest pose against those targets.

    python benchmarks/bimanual_rest_baseline.py                 # training ranges
    python benchmarks/bimanual_rest_baseline.py --eval_ranges   # the paper's evaluation ranges
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

#: The paper's evaluation ranges (benchmarks/bimanual_evals.sh uses the same).
EVAL_RANGES = ["env.commands.object_pose.params.pos_range.x=[0.0,0.2]",
               "env.commands.object_pose.params.pos_range.y=[-0.3,0.3]",
               "env.commands.object_pose.params.pos_range.z=[0.05,0.4]",
               *(f"env.commands.object_pose.params.rot_range.{a}=[-1.2,1.2]" for a in ("roll", "pitch", "yaw"))]


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--task", default="Humanoid-Bimanual")
    p.add_argument("--command", default="object_pose", help="the task's BimanualObjectCommand term")
    p.add_argument("--eval_ranges", action="store_true", help="the paper's evaluation ranges")
    p.add_argument("--seed", type=int, default=0, help="seed of the target bank")
    p.add_argument("overrides", nargs="*", help="config overrides key.path=value")
    args = p.parse_args(argv)

    import torch

    from contact_explicit.rl.runner import make_env
    from contact_explicit.tasks import load_task
    from contact_explicit.utils.config import ConfigError
    from contact_explicit.utils.math import quat_angle_error

    torch.manual_seed(args.seed)
    try:
        task = load_task(args.task, [*(EVAL_RANGES if args.eval_ranges else []), *args.overrides, "env.num_envs=1"])
        task.env.curriculum = {}
        env = make_env(task, device="cpu", verbose=False)
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    if args.command not in env.command_manager.terms:
        p.error(f"task '{args.task}' has no command term '{args.command}'; it has: {', '.join(env.command_manager.terms)}")
    cmd = env.command_manager.terms[args.command]
    obj = cmd.object
    n = cmd._bank_pos.shape[0]
    pos = (cmd._bank_pos - obj.default_pos).norm(dim=1)
    rot = quat_angle_error(cmd._bank_quat, obj.default_quat.expand(n, 4))
    ranges = "evaluation" if args.eval_ranges else "training"
    print(f"{args.task}, {n} repose targets ({ranges} ranges), box left at rest: "
          f"position error {pos.mean():.3f} m, rotation error {rot.mean():.3f} rad")
    return 0


if __name__ == "__main__":
    sys.exit(main())
