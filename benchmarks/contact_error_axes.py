"""Where a bimanual policy's hands touch the object, against where their contact goals put them.

Rolls a Humanoid-Bimanual policy out (noise-free, the ranges as configured) and, over the steps in
which a hand is wanted on the object and touches it, takes the vector from its contact point (the
command's location) to the hand's site, in the object's frame: x forward, y the line through the
repose grips (the hands hold the +-y faces), z up. Per hand, the mean of each component (a bias:
hands held low, or behind the points) and its root mean square, and the mean distance, which is
play.py's contact-location error. A bias says the hands sit somewhere else than their points on
purpose or by reach; a spread without a bias says they wander about them.

    python benchmarks/contact_error_axes.py --checkpoint CKPT --num_envs 64 --steps 500 \
        cfg/recipes/g1_damped_arms.yaml env.commands.object_pose.params.repose_grip=hanging
"""

from __future__ import annotations

import torch

from bimanual_rollout import load_rollout, parse_rollout_args, rollout_parser

def main(argv: list[str] | None = None) -> int:
    p = rollout_parser(__doc__, num_envs=64, steps=500)
    p.add_argument("--tasks", default="repose", choices=("repose", "reorient"), help="which bimanual task (default repose)")
    args = parse_rollout_args(p, argv)

    from contact_explicit.utils.io import write_json
    from contact_explicit.utils.math import quat_apply_inverse

    loaded = load_rollout(args, args.tasks)
    if loaded is None:
        return 2
    env, policy = loaded
    obj, cmd, robot = env.objects["object"], env.command_manager.terms["object_pose"], env.robot
    num_ee = robot.num_ee
    # Per hand: measured steps, sums of the offset's components and of their squares, sum of distances.
    count = torch.zeros(num_ee, device=env.device)
    s1 = torch.zeros(num_ee, 3, device=env.device)
    s2 = torch.zeros(num_ee, 3, device=env.device)
    dist = torch.zeros(num_ee, device=env.device)
    obs = env.reset()
    policy.reset()
    with torch.inference_mode():
        for t in range(args.steps):
            # The goal the step acts under, as play.py measures it (the step may move the plan on).
            wanted, location = cmd.indicator.clone(), cmd.location.clone()
            obs, _, dones, _ = env.step(policy(obs))
            policy.reset(dones)
            if t < args.warmup_steps:
                continue
            q = obj.quat_w[:, None, :].expand(-1, num_ee, -1)
            offset = quat_apply_inverse(q, robot.ee_pos_w - location)    # (num_envs, num_ee, 3), object frame
            held = (wanted & robot.ee_contact).float()                     # (num_envs, num_ee)
            count += held.sum(dim=0)
            s1 += (offset * held[..., None]).sum(dim=0)
            s2 += (offset.square() * held[..., None]).sum(dim=0)
            dist += (offset.norm(dim=-1) * held).sum(dim=0)
    n = count.clamp_min(1.0)
    mean, rms, mean_dist = s1 / n[:, None], (s2 / n[:, None]).sqrt(), dist / n
    result = {"checkpoint": str(args.checkpoint), "task": args.tasks, "num_envs": args.num_envs, "steps": args.steps,
              "overrides": args.overrides, "hands": {}}
    fmt = "{:+.3f} / {:+.3f} / {:+.3f}".format
    steps = (args.steps - args.warmup_steps) * args.num_envs
    for i, name in enumerate(robot.ee_names):
        result["hands"][name] = {"held_share": float(count[i]) / steps, "mean_xyz": mean[i].tolist(),
                                 "rms_xyz": rms[i].tolist(), "mean_distance": float(mean_dist[i])}
        print(f"{name}: wanted and touching {float(count[i]) / steps:.2f} of the steps; site minus point in the "
              f"object's frame x / y / z (m): mean {fmt(*mean[i].tolist())}, rms {fmt(*rms[i].tolist()).replace('+', '')}; "
              f"mean distance {float(mean_dist[i]):.3f}")
    if args.json:
        write_json(args.json, result)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
