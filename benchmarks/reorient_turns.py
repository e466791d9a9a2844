"""Which reorient turns a policy makes and which it misses, by where the hands hold the object.

With the regrasp (``BimanualObjectCommand.Params.reorient_regrasp``) each hold command starts with
the object's faces turned ``offset = heading - grasp_yaw`` from the hands' nominal sides and asks
for one ``reorient_angle`` more: a 45 degree turn of a box (yaw symmetry 90 degrees) sweeps the
faces over [offset, offset + 45 deg] with offset in [-67.5, 22.5] deg. This rolls the policy out
and, for every hold command that ends in the rollout (not cut by a reset), records its start
offset, whether the turn was made (the command's pose goal), the object's turn during it, and each
hand's distance to its contact goal when the hold began; then tables them by start offset, and
gives each hand's contact-plan deviation over the rollout (extra and missing contact).
``--reach`` instead tables, without a policy, how far each hand's site stays from its reorient
contact point (IK from the default pose, plain MuJoCo, collisions ignored) with the box's faces
turned by each offset from -90 to 90 degrees on the table.

    python benchmarks/reorient_turns.py --checkpoint checkpoints/Humanoid-Bimanual-Reorient.pt --device cpu
    python benchmarks/reorient_turns.py --reach [env.commands.object_pose.params.reorient_contacts=...]
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def wrap(angle: torch.Tensor) -> torch.Tensor:
    """Angles (any shape) wrapped into [-pi, pi)."""
    return torch.remainder(angle + math.pi, 2 * math.pi) - math.pi


class HoldLog:
    """Reorient hold commands of a batch of envs: opened when a hold begins, closed when it ends."""

    def __init__(self, num_envs: int, num_ee: int, device):
        self.open = torch.zeros(num_envs, dtype=torch.bool, device=device)
        """Whether each env is inside a hold that began in the rollout, (num_envs,)."""
        self.offset = torch.zeros(num_envs, device=device)
        """Face offset at the hold's start (rad), (num_envs,)."""
        self.heading = torch.zeros(num_envs, device=device)
        """Object heading at the hold's start (rad), (num_envs,)."""
        self.hand_dist = torch.zeros(num_envs, num_ee, device=device)
        """Each hand's distance to its contact goal at the hold's start (m), (num_envs, num_ee)."""
        self.rows: list[torch.Tensor] = []
        """Closed holds, each (k, 4 + num_ee): offset, made (0/1), turn (rad), duration (s), hand distances."""
        self.steps = torch.zeros(num_envs, device=device)
        """Env steps since each env's hold began, (num_envs,)."""

    def begin(self, mask: torch.Tensor, offset, heading, hand_dist) -> None:
        """Holds begin where ``mask`` (num_envs,) is set, at face ``offset`` and object ``heading``
        (num_envs,), with the hands ``hand_dist`` (num_envs, num_ee) from their goals."""
        self.open |= mask
        self.offset = torch.where(mask, offset, self.offset)
        self.heading = torch.where(mask, heading, self.heading)
        self.hand_dist = torch.where(mask[:, None], hand_dist, self.hand_dist)
        self.steps = torch.where(mask, torch.zeros_like(self.steps), self.steps)

    def end(self, mask: torch.Tensor, made: torch.Tensor, heading: torch.Tensor, dt: float) -> None:
        """Hold commands end where ``mask`` is set, ``made`` or not, the object at ``heading``
        (num_envs,); those seen from their start become rows."""
        closed = mask & self.open
        turn = wrap(heading - self.heading)
        row = torch.cat([torch.stack([self.offset, made.float(), turn, self.steps * dt], dim=1), self.hand_dist], dim=1)
        self.rows.append(row[closed])
        self.open &= ~mask

    def drop(self, mask: torch.Tensor) -> None:
        """Forget the holds of envs reset in this step (their ends are not seen)."""
        self.open &= ~mask

    def table(self) -> torch.Tensor:
        return torch.cat(self.rows) if self.rows else torch.zeros(0, 4 + self.hand_dist.shape[1])


def reorient_points(env) -> "np.ndarray":
    """The hands' reorient contact points in the object frame, (num_ee, 3), float64."""
    return env.command_manager.get("object_pose").local_contacts[1].double().numpy()


def reach_errors(hands, degrees) -> "np.ndarray":
    """Distance (m) left by IK between each hand's site and its reorient contact point with the box
    turned by each face offset in ``degrees`` about its rest position (the points turn with the
    box), from the settled default pose of ``hands`` (a ``scripted_lift.ScriptedHands``):
    (len(degrees), num_ee)."""
    import mujoco
    import numpy as np

    from contact_explicit.sim.kinematics import site_ik
    from scripted_lift import arm_chains

    robot = hands.env.robot
    local = reorient_points(hands.env)
    out = np.zeros((len(degrees), robot.num_ee))
    for i, deg in enumerate(degrees):
        c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
        for e, (site, chain) in enumerate(zip(robot.ee_site_ids, arm_chains(hands.env))):
            x, y, z = local[e]
            data = mujoco.MjData(hands.mjm)
            data.qpos[:] = hands.data.qpos
            out[i, e] = site_ik(hands.mjm, data, site, chain, hands.rest + np.array([c * x - s * y, s * x + c * y, z]))
    return out


def reach_table(task: str, overrides: list[str], degrees=range(-90, 91, 15)) -> int:
    """Print :func:`reach_errors` (cm) for the task's reorient points."""
    import numpy as np

    from scripted_lift import ScriptedHands

    hands = ScriptedHands(task, overrides=tuple(overrides))
    robot = hands.env.robot
    local = reorient_points(hands.env)
    print(f"{task}: distance left by IK between each hand's site and its reorient contact point, box turned "
          f"on the table (collisions ignored); points in the object frame: {np.round(local, 3).tolist()}")
    print(f"{'face offset (deg)':>18s} " + " ".join(f"{n + ' (cm)':>10s}" for n in robot.ee_names))
    for deg, errs in zip(degrees, reach_errors(hands, list(degrees))):
        print(f"{deg:18d} " + " ".join(f"{100 * err:10.1f}" for err in errs))
    return 0


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--task", default="Humanoid-Bimanual-Reorient")
    p.add_argument("--checkpoint", help="the policy to roll out (not needed with --reach)")
    p.add_argument("--reach", action="store_true", help="IK reach of the reorient points by face offset, no policy")
    p.add_argument("--num_envs", type=int, default=64)
    p.add_argument("--steps", type=int, default=1000)
    p.add_argument("--bins", type=float, nargs="+", default=[-67.5, -45.0, -22.5, 0.0, 22.5],
                   help="edges of the start-offset bins (degrees); config overrides go before this option")
    p.add_argument("--device", default="auto")
    p.add_argument("--json", default=None, metavar="FILE", help="also write the table's figures to FILE")
    p.add_argument("overrides", nargs="*", help="config overrides: key.path=value, or a YAML file of settings (cfg/recipes/)")
    args = p.parse_args(argv)
    if args.reach:
        return reach_table(args.task, args.overrides)
    if args.checkpoint is None:
        p.error("--checkpoint is required (or --reach)")

    from contact_explicit.mdp.commands import BimanualObjectCommand
    from contact_explicit.rl.runner import load_for_rollout
    from contact_explicit.utils.config import ConfigError

    try:
        task, env, policy = load_for_rollout(args.task, [*args.overrides, "env.commands.object_pose.params.tasks=[reorient]"],
                                             args.checkpoint, args.num_envs, args.device, curricula=False)
        cmd = env.command_manager.find(BimanualObjectCommand)
    except (ConfigError, LookupError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    robot = env.robot
    log = HoldLog(env.num_envs, robot.num_ee, env.device)
    # Contact-plan deviation per hand, split as in plan_tracking.py: touching where the plan wants
    # the hand off ("extra", e.g. a hand kept on the object through a detach) or the reverse.
    extra = torch.zeros(robot.num_ee, device=env.device)
    missing = torch.zeros(robot.num_ee, device=env.device)
    counted = torch.zeros((), device=env.device)
    obs = env.reset()
    policy.reset()
    with torch.inference_mode():
        for _ in range(args.steps):
            holding, row, wanted = cmd.indicator.all(dim=1), cmd.row.clone(), cmd.indicator.clone()
            obs, _, dones, _ = env.step(policy(obs))
            policy.reset(dones)
            log.steps += 1
            reset = dones.bool()
            live = (~reset)[:, None]
            contact = robot.ee_contact
            extra += (contact & ~wanted & live).sum(dim=0)
            missing += (~contact & wanted & live).sum(dim=0)
            counted += live.sum()
            advanced = (cmd.row != row) & ~reset
            heading = cmd.heading
            # A hold that ended in this step: made when the command's goal was reached in it.
            log.end(advanced & holding, cmd.goal_reached > 0, heading, env.step_dt)
            log.drop(reset)
            starts = advanced & ~holding & cmd.indicator.all(dim=1)
            dist = (robot.ee_pos_w - cmd.location).norm(dim=-1)
            log.begin(starts, wrap(heading - cmd.grasp_yaw), heading, dist)
    rows = log.table().cpu()
    if rows.shape[0] == 0:
        print("no hold command ended in the rollout: run more --steps")
        return 1
    deg = torch.rad2deg(rows[:, 0])
    print(f"{task.name}, {args.checkpoint}: {rows.shape[0]} hold commands ended in {args.num_envs} envs x "
          f"{args.steps} steps; reorient_angle {math.degrees(cmd.params.reorient_angle):.1f} deg, "
          f"rot_threshold {cmd.params.rot_threshold:.2f} rad")

    def summary(r: torch.Tensor) -> dict:
        """Figures of hold rows ``r``: count, share made, mean turn, hold time, hands' start distance."""
        return {"holds": int(r.shape[0]), "made_share": float(r[:, 1].mean()),
                "turn_deg": math.degrees(float(r[:, 2].mean())), "hold_s": float(r[:, 3].mean()),
                "to_goal_at_start_m": {n: float(r[:, 4 + e].mean()) for e, n in enumerate(robot.ee_names)}}

    edges = args.bins
    bins = [{"start_offset_deg": [lo, hi], **summary(rows[(deg >= lo) & (deg < hi)])}
            for lo, hi in zip(edges[:-1], edges[1:]) if ((deg >= lo) & (deg < hi)).any()]
    overall = summary(rows)
    deviation = {n: {"extra": float(extra[e] / counted), "missing": float(missing[e] / counted)}
                 for e, n in enumerate(robot.ee_names)}
    names = [f"{n} to its goal at start (m)" for n in robot.ee_names]
    w = max(len(n) for n in names)
    print(f"{'start offset (deg)':>20s} {'holds':>6s} {'made':>6s} {'turn (deg)':>11s} {'hold (s)':>9s} " +
          " ".join(f"{n:>{w}s}" for n in names))
    for label, b in [*((f"[{b['start_offset_deg'][0]:g}, {b['start_offset_deg'][1]:g})", b) for b in bins), ("all", overall)]:
        print(f"{label:>20s} {b['holds']:6d} {b['made_share']:6.0%} {b['turn_deg']:11.1f} {b['hold_s']:9.2f} " +
              " ".join(f"{d:{w}.3f}" for d in b["to_goal_at_start_m"].values()))
    shares = ", ".join(f"{n} extra {d['extra']:.3f} missing {d['missing']:.3f}" for n, d in deviation.items())
    print(f"contact-plan deviation per hand (share of env steps): {shares}")
    if args.json:
        from contact_explicit.utils.io import write_json

        write_json(args.json, {"task": task.name, "checkpoint": str(args.checkpoint), "num_envs": args.num_envs,
                               "steps": args.steps, "overrides": args.overrides,
                               "reorient_angle_deg": math.degrees(cmd.params.reorient_angle),
                               "rot_threshold": cmd.params.rot_threshold, "all": overall, "by_start_offset": bins,
                               "plan_deviation": deviation})
    return 0


if __name__ == "__main__":
    sys.exit(main())
