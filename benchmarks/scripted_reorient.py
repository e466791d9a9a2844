"""A scripted reorientation that follows the command's own contact plan (Humanoid-Bimanual-Reorient,
one env): hand targets by IK (plain MuJoCo, through the policy's action interface, as in
scripted_lift.py). In each detach command the hands back off from their next contact points; in
the reach window they close in; in each hold they squeeze and carry the contact points to where
the target pose puts them, turning the box about its centre. It shows whether the plan, regrasp
included, allows turn after turn, and what a hold's turn costs in drift and tilt.

    python benchmarks/scripted_reorient.py                  # 6 holds, goal threshold as configured
    python benchmarks/scripted_reorient.py --holds 4 env.commands.object_pose.params.rot_threshold=0.15
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from scripted_lift import ScriptedHands  # noqa: E402

from contact_explicit.utils.math import quat_apply, quat_conjugate, quat_mul  # noqa: E402


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--task", default="Humanoid-Bimanual-Reorient")
    p.add_argument("--holds", type=int, default=6, help="stop after this many hold commands have ended")
    p.add_argument("--squeeze", type=float, default=0.02, help="hold: hand targets this far inside the contact points (m)")
    p.add_argument("--back_off", type=float, default=0.06, help="detach: hands this far outside the next points (m)")
    p.add_argument("--lead", type=float, default=0.25, help="hold: carry the points at most this far ahead of the box (rad)")
    p.add_argument("--chunk", type=int, default=4, help="env steps per IK update")
    p.add_argument("--max_steps", type=int, default=1000)
    p.add_argument("overrides", nargs="*", help="config overrides key.path=value")
    args = p.parse_args(argv)

    from contact_explicit.mdp.manipulation import object_tilt

    hands = ScriptedHands(args.task, tuple(args.overrides))
    env, obj = hands.env, hands.obj
    cmd = env.command_manager.get("object_pose")
    rest = torch.tensor(hands.rest, dtype=torch.float32)
    print(f"{args.task}: scripted hands follow the contact plan; goal when within "
          f"{cmd.params.pos_threshold} m and {cmd.params.rot_threshold} rad of the target")
    print(f"{'hold':>4s} {'ended at (s)':>12s} {'goal':>5s} {'heading (deg)':>13s} {'rot err (rad)':>13s} "
          f"{'drift (m)':>9s} {'tilt (rad)':>10s}")
    holds, goals, in_a_row, best_row, steps = 0, 0, 0, 0, 0
    was_holding = False
    while holds < args.holds and steps < args.max_steps:
        holding = bool(cmd.indicator[0].all())
        loc = cmd.location[0]                                           # (hands, 3) world
        centre = obj.pos_w[0]
        out = loc - centre
        out[:, 2] = 0.0
        out = out / out.norm(dim=1, keepdim=True)                       # horizontal outward normals
        if holding:
            # Carry each contact point to where the target pose puts it, at most `lead` ahead.
            err = quat_mul(cmd.target_quat[0:1], quat_conjugate(obj.quat_w[0:1]))   # object -> target
            angle = 2.0 * math.atan2(float(err[0, 3]), float(err[0, 0]))            # about the vertical
            angle = max(-args.lead, min(args.lead, (angle + math.pi) % (2 * math.pi) - math.pi))
            turn = torch.tensor([[math.cos(angle / 2), 0.0, 0.0, math.sin(angle / 2)]]).expand(2, 4)
            goal = centre + quat_apply(turn, loc - centre) - args.squeeze * out
        elif float(cmd.time_left_contact[0]) > cmd.delta:
            goal = loc + args.back_off * out
        else:
            goal = loc + 0.005 * out
        hands.move((goal - rest).tolist(), args.chunk)
        steps += args.chunk
        if was_holding and not holding:                                 # a hold command ended
            holds += 1
            reached = float(cmd.metrics["pose_goals_reached"][0]) > goals
            goals += int(reached)
            in_a_row = in_a_row + 1 if reached else 0
            best_row = max(best_row, in_a_row)
            heading = math.degrees(float(cmd.heading[0]))
            drift = float((obj.pos_w[0, :2] - rest[:2]).norm())
            print(f"{holds:4d} {steps * env.step_dt:12.2f} {str(reached):>5s} {heading:13.1f} {float(cmd.rot_error[0]):13.3f} "
                  f"{drift:9.3f} {float(object_tilt(obj.quat_w)[0]):10.3f}")
        was_holding = holding
    print(f"turns reached: {goals} of {holds} holds, at most {best_row} in a row, in {steps * env.step_dt:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
