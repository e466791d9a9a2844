"""Velocity-tracking error over a grid of planar velocities (the paper's generalisation test).

One environment per (v_x, v_y) cell (times ``--envs_per_cell``). A velocity-command policy gets
the cell's velocity as its command; a contact-goal policy gets a straight trot plan whose
stride and heading produce that velocity (stride = |v| x rows per cycle x row time). Either way
the error is |v_cmd - v_base,xy| in the robot's initial heading frame, averaged after a warm-up.

    python benchmarks/velocity_grid.py --task Quadruped-Velocity-Forward --checkpoint ckpt.pt
    python benchmarks/velocity_grid.py --task Quadruped-Trot --checkpoint ckpt.pt --vx -1 0 1 --vy -1 0 1
"""

from __future__ import annotations

import argparse
import itertools
import math
import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--task", required=True)
    p.add_argument("--checkpoint", required=True)
    p.add_argument("--vx", type=float, nargs="+", default=[-1.0, -0.5, 0.0, 0.5, 1.0])
    p.add_argument("--vy", type=float, nargs="+", default=[-1.0, -0.5, 0.0, 0.5, 1.0])
    p.add_argument("--envs_per_cell", type=int, default=8)
    p.add_argument("--steps", type=int, default=500)
    p.add_argument("--warmup_steps", type=int, default=100)
    p.add_argument("--device", default="auto")
    p.add_argument("--json", default=None)
    args = p.parse_args(argv)

    from contact_explicit.mdp.commands import ContactGoalCommand, UniformVelocityCommand
    from contact_explicit.rl.runner import load_for_rollout
    from contact_explicit.utils.config import ConfigError
    from contact_explicit.utils.io import write_json
    from contact_explicit.utils.math import quat_apply_inverse, yaw_quat

    cells = list(itertools.product(args.vx, args.vy))
    n = len(cells) * args.envs_per_cell
    try:
        # No resets by time inside the run, no pushes, clean observations: a controlled test.
        task, env, policy = load_for_rollout(args.task, [f"env.episode_length_s={(args.steps + 10) * 0.02 * 2}",
                                                         "env.events.push=null"], args.checkpoint, n, args.device)
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    target = torch.tensor(cells, dtype=torch.float32, device=env.device).repeat_interleave(args.envs_per_cell, 0)

    commands = list(env.command_manager.terms.values())
    vel_cmds = [c for c in commands if isinstance(c, UniformVelocityCommand)]
    goal_cmds = [c for c in commands if isinstance(c, ContactGoalCommand)]
    if not vel_cmds and not goal_cmds:
        print(f"error: task '{task.name}' has neither a velocity nor a contact-goal command", file=sys.stderr)
        return 2

    def pin_commands():
        for c in vel_cmds:
            c.vel_command[:, :2] = target
            c.vel_command[:, 2] = 0.0
            c.time_left.fill_(1e9)
        for c in goal_cmds:
            if "trot" not in c.gait_table.names:
                raise SystemExit(f"error: task '{task.name}' has no trot gait to build velocity plans from")
            rows = int(c.gait_table.num_rows[c.gait_table.names.index("trot")])
            c.gait.fill_(c.gait_table.names.index("trot"))
            speed = target.norm(dim=1)
            c.stride.copy_(speed * rows * c.row_time)
            c.heading.copy_(torch.atan2(target[:, 1], target[:, 0]))
            c.yaw_rate.zero_()
            c.offsets.zero_()
            c.width.fill_(0.5 * (c.params.stance_width[0] + c.params.stance_width[1]))

    obs = env.reset()
    pin_commands()
    for c in goal_cmds:  # rebuild the plans from the pinned geometry
        c.reset(torch.ones(n, dtype=torch.bool, device=env.device))
        c.refresh()
    obs = env.get_observations()
    heading0 = yaw_quat(env.robot.root_quat_w.clone())
    err_sum = torch.zeros(n, device=env.device)
    count = 0
    policy.reset()
    with torch.inference_mode():
        for step in range(args.steps):
            obs, _, dones, _ = env.step(policy(obs))
            policy.reset(dones)
            for c in vel_cmds:
                c.vel_command[:, :2] = target
                c.vel_command[:, 2] = 0.0
            if step >= args.warmup_steps:
                if vel_cmds:  # the command lives in the base frame
                    v = env.robot.root_lin_vel_b[:, :2]
                else:         # plans are laid out in the initial heading frame
                    v = quat_apply_inverse(heading0, env.robot.root_lin_vel_w)[:, :2]
                err_sum += (v - target).norm(dim=1)
                count += 1
    cell_err = (err_sum / max(count, 1)).view(len(cells), args.envs_per_cell).mean(dim=1).tolist()
    grid = {f"{vx:+.2f},{vy:+.2f}": e for (vx, vy), e in zip(cells, cell_err)}

    print(f"\n{task.name}: mean |v - v_cmd| (m/s) over steps {args.warmup_steps}-{args.steps}, "
          f"{args.envs_per_cell} envs per cell (rows v_x, columns v_y)")
    print("  v_x \\ v_y " + "".join(f"{vy:>8.2f}" for vy in args.vy))
    for vx in args.vx:
        print(f"  {vx:9.2f} " + "".join(f"{grid[f'{vx:+.2f},{vy:+.2f}']:8.3f}" for vy in args.vy))
    if args.json:
        write_json(args.json, {"task": task.name, "checkpoint": args.checkpoint, "grid": grid,
                               "mean": sum(cell_err) / len(cell_err)})
    return 0 if all(math.isfinite(e) for e in cell_err) else 1


if __name__ == "__main__":
    sys.exit(main())
