"""Does a bimanual policy hold a box up? Hand it the box in the air and watch it, step by step.

Every env starts a repose episode with the box ``--lift`` above its rest pose, squeezed between
both hands (``mdp.ResetHandsOnObject`` with ``fraction`` 1), at the curriculum's first stage
(a target 5 cm straight up, ``range_scale`` 0). Per step of the rollout it prints the share of
envs with the box off the table, with both hands on it, the box's mean height above rest, the
hands' grip (horizontal force of a hand on the box, N, mean over hands) and their carry (vertical
force of both hands on the box, N: the box's weight when they hold it up, negative when they press
it onto the table) and its distance from its target pose (m, rad);
then how long the box stayed up (the first step it touched the table again) and the pose goals
reached, and the reward it collected per step, term by term. ``--lift 0`` starts the box at rest
between the hands instead: the share in the air is then the policy's own lifts. ``--hold`` replaces
the policy by a script that keeps sending the action that holds the grasp (the box stays up): its
reward against a policy's says whether the task's reward prefers holding the box up to what the
policy does. ``--noise STD`` adds Gaussian noise to every action, as training's exploration does
(the policy's std): how well each way of holding survives it.

    python benchmarks/held_lift.py --checkpoint CKPT --device cpu
    python benchmarks/held_lift.py --checkpoint CKPT --lift 0 --steps 300
    python benchmarks/held_lift.py --hold --device cpu

Policy observations are noise-free and the policy deterministic, as in play.py.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

#: Steps at which the per-step line is printed (and any later multiple of 50).
REPORT_STEPS = (0, 1, 2, 5, 10, 20, 30, 50)


def held_lift_overrides(lift: float) -> list[str]:
    """Config overrides that start every Humanoid-Bimanual env holding the box ``lift`` m up."""
    return ["env.observations.policy.enable_corruption=false",
            "env.commands.object_pose.params.tasks=[repose]",
            "env.commands.object_pose.params.range_scale=0.0",
            # Only fraction and lift: the grip (squeeze) stays the task's.
            "env.events.hands_on_object.params.fraction=1.0",
            f"env.events.hands_on_object.params.lift={lift}"]


def time_up(in_air: torch.Tensor, dt: float) -> torch.Tensor:
    """Per env, the time (s) until the box first touched the table again, from per-step flags
    ``in_air`` (steps, num_envs) bool; the whole rollout where it never did."""
    steps = in_air.shape[0]
    down = ~in_air
    first = torch.where(down.any(dim=0), down.float().argmax(dim=0), torch.full_like(down[0], steps, dtype=torch.long))
    return first.float() * dt


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--checkpoint", help="a Humanoid-Bimanual checkpoint")
    src.add_argument("--hold", action="store_true", help="no policy: keep the action that holds the grasp")
    p.add_argument("--task", default="Humanoid-Bimanual")
    p.add_argument("--num_envs", type=int, default=64)
    p.add_argument("--steps", type=int, default=150, help="env steps to roll out (default 150, 3 s)")
    p.add_argument("--lift", type=float, default=0.05, help="start height above rest (m, default 0.05)")
    p.add_argument("--noise", type=float, default=0.0, metavar="STD",
                   help="add N(0, STD) to every action, as training's exploration does (default 0)")
    p.add_argument("--device", default="cpu")
    p.add_argument("--json", default=None, metavar="FILE", help="also write the figures to FILE")
    p.add_argument("overrides", nargs="*", help="config overrides key=value")
    args = p.parse_args(argv)

    from contact_explicit.rl.runner import load_policy, make_env
    from contact_explicit.tasks import load_task
    from contact_explicit.utils.io import write_json

    task = load_task(args.task, [f"env.num_envs={args.num_envs}", *held_lift_overrides(args.lift), *args.overrides])
    task.env.curriculum = {}   # the stage is set by range_scale above
    torch.manual_seed(task.seed)
    env = make_env(task, device=args.device, verbose=False)
    runner, policy = (None, None) if args.hold else load_policy(env, task, args.checkpoint)
    obj, cmd = env.objects["object"], env.command_manager.terms["object_pose"]
    obs = env.reset()
    if policy is not None:
        policy.reset()   # no hidden state from the load's dummy step
    terms = env.reward_manager.step_values
    rates = {name: torch.zeros((), device=env.device) for name in terms}
    in_air, lines = [], []
    held_action = env.action_manager.action.clone()
    with torch.inference_mode():
        for t in range(args.steps):
            # The scripted hold repeats the last action, which the reset event set to hold the grasp.
            action = env.action_manager.action.clone() if policy is None else policy(obs)
            if args.noise > 0.0:
                # The script's held action is the clean one: noise on top, not accumulated.
                action = (held_action if policy is None else action) + args.noise * torch.randn_like(action)
            obs, _, dones, _ = env.step(action)
            if policy is not None:
                policy.reset(dones)
            for name, value in terms.items():
                rates[name] += value.mean()
            up = ~obj.supported
            force = env.robot.ee_contact_force                  # (num_envs, num_ee, 3), world frame
            in_air.append(up.clone())
            if t in REPORT_STEPS or t % 50 == 0 or t == args.steps - 1:
                row = {"step": t, "in_air": float(up.float().mean()),
                       "both_hands": float(env.robot.ee_contact.all(dim=1).float().mean()),
                       "height": float((obj.pos_w[:, 2] - obj.default_pos[2]).mean()),
                       "grip_n": float(force[..., :2].norm(dim=-1).mean()),
                       "carry_n": float(force[..., 2].sum(dim=1).mean()),
                       "pos_error": float(cmd.pos_error.mean()), "rot_error": float(cmd.rot_error.mean())}
                lines.append(row)
                print(f"step {t:4d}  box in the air {row['in_air']:.2f}  both hands on it {row['both_hands']:.2f}  "
                      f"height above rest {row['height']:+.3f} m  grip {row['grip_n']:5.1f} N  carry {row['carry_n']:+6.1f} N  "
                      f"target {row['pos_error']:.3f} m {row['rot_error']:.3f} rad away")
    in_air = torch.stack(in_air)                             # (steps, num_envs)
    held = time_up(in_air, env.step_dt)
    rates = {name: float(total) / args.steps for name, total in rates.items()}   # weighted, per second
    # The training iteration identifies a checkpoint whose path was a scratch file (GPU runs).
    result = {"checkpoint": "hold" if args.hold else str(args.checkpoint),
              "iteration": None if runner is None else runner.current_learning_iteration,
              "lift": args.lift, "noise": args.noise,
              "num_envs": args.num_envs, "steps": args.steps, "overrides": args.overrides, "per_step": lines,
              "time_up_s_mean": float(held.mean()), "time_up_s_median": float(held.median()),
              "in_air_share": float(in_air.float().mean()),
              "pose_goals_per_env": float(cmd.metrics["pose_goals_reached"].mean()),
              "reward_rate": sum(rates.values()), "reward_rate_by_term": rates}
    print(f"box up for {result['time_up_s_mean']:.2f} s on average (median {result['time_up_s_median']:.2f} s) of "
          f"{args.steps * env.step_dt:.1f} s; in the air {result['in_air_share']:.2f} of the steps; "
          f"pose goals per env {result['pose_goals_per_env']:.2f}")
    print(f"reward per second (weighted, mean over envs and steps) {result['reward_rate']:.3f}: "
          + ", ".join(f"{name} {value:.3f}" for name, value in rates.items()))
    if args.json:
        write_json(args.json, result)
        print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
