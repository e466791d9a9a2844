"""About which of the box's own axes a repose policy's rotation error lies.

Rolls a Humanoid-Bimanual policy out on repose only (noise-free) and splits the rotation from the
target to the box, as a rotation vector in the box's frame, into its components about the box's
x (forward), y (the line through the repose grips: the hands hold the +-y faces) and z (up) axes.
Two point grips cannot turn the box about y except through torsional friction, so a large y
component says the grip, not the policy's reach, limits the rotation error. Mean |component|
over all env steps after the first 50, and split into the steps with the box in the air and those
with it on the table. Beside it, per axis, how far the box follows its targets: the target's and
the box's rotations from the rest orientation, as rotation vectors in the rest frame, and the
least-squares gain of the box's on the target's component (1: tracked, 0: ignored, so the error
about that axis is about the target's mean |component|); and the same for the position, per world
axis, on the offsets from the rest position.

    python benchmarks/repose_error_axes.py --checkpoint CKPT --num_envs 32 --steps 500 \
        env.actions.arms.params.gravity_compensation=true env.scene.robot=g1_arms_damped
"""

from __future__ import annotations

import torch

from bimanual_rollout import load_rollout, parse_rollout_args, rollout_parser

def rotation_vector(q: torch.Tensor) -> torch.Tensor:
    """Axis times angle (rad) of unit quaternions ``q`` (..., 4), w first, angle in [0, pi]."""
    q = torch.where(q[..., :1] < 0, -q, q)             # the shorter of the two rotations
    xyz = q[..., 1:]
    sin_half = xyz.norm(dim=-1, keepdim=True)
    angle = 2.0 * torch.atan2(sin_half, q[..., :1])
    return torch.where(sin_half > 1e-9, xyz / sin_half.clamp_min(1e-9) * angle, 2.0 * xyz)


def tracking_gain(box: torch.Tensor, target: torch.Tensor, weight: torch.Tensor) -> torch.Tensor:
    """Per-axis least-squares gain through the origin of ``box`` on ``target`` rotation vectors
    (steps, num_envs, 3), each step weighted by ``weight`` (steps, num_envs): sum w b t / sum w t^2, (3,)."""
    w = weight[..., None]
    return (w * box * target).sum(dim=(0, 1)) / (w * target * target).sum(dim=(0, 1)).clamp_min(1e-12)


def main(argv: list[str] | None = None) -> int:
    p = rollout_parser(__doc__, num_envs=32, steps=500)
    args = parse_rollout_args(p, argv)

    from contact_explicit.utils.io import write_json
    from contact_explicit.utils.math import quat_conjugate, quat_mul

    loaded = load_rollout(args, "repose")
    if loaded is None:
        return 2
    env, policy = loaded
    obj, cmd = env.objects["object"], env.command_manager.terms["object_pose"]
    obs = env.reset()
    policy.reset()
    # Sums of |component| over the measured env steps, all of them and those with the box in the air.
    total = torch.zeros(3, device=env.device)
    total_air = torch.zeros(3, device=env.device)
    steps_air = torch.zeros((), device=env.device)
    # Rotations from the rest orientation (rest frame) of targets and box, kept for the gains.
    rest_inv = quat_conjugate(obj.default_quat).expand(args.num_envs, 4)
    target_rv, box_rv, target_dp, box_dp, air = [], [], [], [], []
    with torch.inference_mode():
        for t in range(args.steps):
            obs, _, dones, _ = env.step(policy(obs))
            policy.reset(dones)
            if t < args.warmup_steps:
                continue
            # Target to box, in the box's frame: q_box = q_target * q_err.
            err = rotation_vector(quat_mul(quat_conjugate(cmd.target_quat), obj.quat_w)).abs()   # (num_envs, 3)
            up = (~obj.supported).float()
            total += err.sum(dim=0)
            total_air += (err * up[:, None]).sum(dim=0)
            steps_air += up.sum()
            target_rv.append(rotation_vector(quat_mul(rest_inv, cmd.target_quat)))
            box_rv.append(rotation_vector(quat_mul(rest_inv, obj.quat_w)))
            target_dp.append(cmd.target_pos - obj.default_pos)
            box_dp.append(obj.pos_w - obj.default_pos)
            air.append(up)
    n = (args.steps - args.warmup_steps) * args.num_envs    # env steps measured
    mean_all = (total / n).tolist()
    mean_air = (total_air / steps_air.clamp_min(1.0)).tolist()
    mean_table = ((total - total_air) / (n - steps_air).clamp_min(1.0)).tolist()
    air_share = float(steps_air) / n
    air = torch.stack(air)

    def follow(box: list[torch.Tensor], target: list[torch.Tensor]) -> tuple[list[float], list[float]]:
        """In-air gains of the box's on the targets' offsets from rest, and the targets' mean |offset|."""
        box, target = torch.stack(box), torch.stack(target)
        mean_target = (target.abs() * air[..., None]).sum(dim=(0, 1)) / steps_air.clamp_min(1.0)
        return tracking_gain(box, target, air).tolist(), mean_target.tolist()

    gain_air, target_air = follow(box_rv, target_rv)
    pos_gain_air, pos_target_air = follow(box_dp, target_dp)
    result = {"checkpoint": str(args.checkpoint), "num_envs": args.num_envs, "steps": args.steps,
              "overrides": args.overrides, "in_air_share": air_share, "mean_abs_rotvec_xyz": mean_all,
              "mean_abs_rotvec_xyz_in_air": mean_air, "mean_abs_rotvec_xyz_on_table": mean_table,
              "tracking_gain_xyz_in_air": gain_air, "mean_abs_target_rotvec_xyz_in_air": target_air,
              "position_tracking_gain_xyz_in_air": pos_gain_air, "mean_abs_target_offset_xyz_in_air": pos_target_air}
    fmt = "{:.3f} / {:.3f} / {:.3f}".format
    print(f"rotation error about the box's x / y (grasp) / z axes, mean |component| (rad): all steps {fmt(*mean_all)}; "
          f"box in the air ({air_share:.2f} of the steps) {fmt(*mean_air)}; on the table {fmt(*mean_table)}")
    print(f"in the air, targets' mean |component| from rest {fmt(*target_air)} rad; the box follows them with "
          f"gains {fmt(*gain_air)}; their mean |offset| from the rest position along world x / y / z "
          f"{fmt(*pos_target_air)} m, followed with gains {fmt(*pos_gain_air)}")
    if args.json:
        write_json(args.json, result)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
