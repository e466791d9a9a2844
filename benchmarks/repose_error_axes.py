"""About which of the box's own axes a repose policy's rotation error lies.

Rolls a Humanoid-Bimanual policy out on repose only (noise-free) and splits the rotation from the
target to the box, as a rotation vector in the box's frame, into its components about the box's
x (forward), y (the line through the repose grips: the hands hold the +-y faces) and z (up) axes.
Two point grips cannot turn the box about y except through torsional friction, so a large y
component says the grip, not the policy's reach, limits the rotation error. Mean |component|
over all env steps after the warm-up (``--warmup_steps``, 50), and split into the steps with the box
in the air and those with it on the table. Beside it, per axis, how far the box follows its
targets: the target's and the box's rotations from the rest orientation, as rotation vectors in
the rest frame, and the least-squares gain of the box's on the target's component, a line with an
intercept (1: tracked, 0: ignored, so the error about that axis is about the target's mean
|component|); the same for the position, per world axis, on the offsets from the rest position;
and both fitted on the current and the next target at once (a policy leaning towards the target
after the one it is on shows a gain on the next).

    python benchmarks/repose_error_axes.py --checkpoint CKPT --num_envs 32 --steps 500 \
        env.actions.arms.params.gravity_compensation=true env.scene.robot=g1_arms_damped
"""

from __future__ import annotations

import torch

from bimanual_rollout import load_rollout, parse_rollout_args, rollout_parser

from contact_explicit.utils.math import quat_to_rotvec


def axis_fit(box: torch.Tensor, regressors: list[torch.Tensor], weight: torch.Tensor) -> torch.Tensor:
    """Per axis, the weighted least-squares line ``box ~ c + sum_k g_k * regressor_k`` over
    ``box`` and each regressor (steps, num_envs, 3), weights (steps, num_envs): (1 + K, 3), the
    intercepts ``c`` first, then each regressor's gain (1: followed, 0: ignored or undetermined).
    The intercept keeps a constant offset (the box held 3 cm low whatever the target) out of the
    gains, which a fit through the origin would mix into them where the targets' offsets are
    one-sided."""
    x = torch.stack([torch.ones_like(box), *regressors], dim=-1).double()     # (steps, num_envs, 3, 1 + K)
    w = weight.double()[..., None, None]
    normal = (w[..., None] * x[..., :, None] * x[..., None, :]).sum(dim=(0, 1))  # (3, 1 + K, 1 + K)
    rhs = (w * x * box.double()[..., None]).sum(dim=(0, 1))                     # (3, 1 + K)
    # The pseudo-inverse leaves a gain 0 where nothing determines it (no steps, or targets that
    # never change along that axis).
    return (torch.linalg.pinv(normal) @ rhs[..., None])[..., 0].T.float()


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
    next_rv, next_dp = [], []                                        # the targets after the current ones
    with torch.inference_mode():
        for t in range(args.steps):
            obs, _, dones, _ = env.step(policy(obs))
            policy.reset(dones)
            if t < args.warmup_steps:
                continue
            # Target to box, in the box's frame: q_box = q_target * q_err.
            err = quat_to_rotvec(quat_mul(quat_conjugate(cmd.target_quat), obj.quat_w)).abs()   # (num_envs, 3)
            up = (~obj.supported).float()
            total += err.sum(dim=0)
            total_air += (err * up[:, None]).sum(dim=0)
            steps_air += up.sum()
            target_rv.append(quat_to_rotvec(quat_mul(rest_inv, cmd.target_quat)))
            box_rv.append(quat_to_rotvec(quat_mul(rest_inv, obj.quat_w)))
            target_dp.append(cmd.target_pos - obj.default_pos)
            box_dp.append(obj.pos_w - obj.default_pos)
            next_rv.append(quat_to_rotvec(quat_mul(rest_inv, cmd.next_target_quat)))
            next_dp.append(cmd.next_target_pos - obj.default_pos)
            air.append(up)
    n = (args.steps - args.warmup_steps) * args.num_envs    # env steps measured
    mean_all = (total / n).tolist()
    mean_air = (total_air / steps_air.clamp_min(1.0)).tolist()
    mean_table = ((total - total_air) / (n - steps_air).clamp_min(1.0)).tolist()
    air_share = float(steps_air) / n
    air = torch.stack(air)

    def follow(box: list[torch.Tensor], target: list[torch.Tensor], following: list[torch.Tensor]):
        """In the air: the box's gains on the targets' offsets from rest, the targets' mean |offset|,
        and the gains on the current and the next target fitted together, as lists per axis."""
        box, target, following = torch.stack(box), torch.stack(target), torch.stack(following)
        mean_target = (target.abs() * air[..., None]).sum(dim=(0, 1)) / steps_air.clamp_min(1.0)
        both = axis_fit(box, [target, following], air)
        return axis_fit(box, [target], air)[1].tolist(), mean_target.tolist(), (both[1].tolist(), both[2].tolist())

    gain_air, target_air, rot_lean = follow(box_rv, target_rv, next_rv)
    pos_gain_air, pos_target_air, pos_lean = follow(box_dp, target_dp, next_dp)
    result = {"checkpoint": str(args.checkpoint), "num_envs": args.num_envs, "steps": args.steps,
              "overrides": args.overrides, "in_air_share": air_share, "mean_abs_rotvec_xyz": mean_all,
              "mean_abs_rotvec_xyz_in_air": mean_air, "mean_abs_rotvec_xyz_on_table": mean_table,
              "tracking_gain_xyz_in_air": gain_air, "mean_abs_target_rotvec_xyz_in_air": target_air,
              "position_tracking_gain_xyz_in_air": pos_gain_air, "mean_abs_target_offset_xyz_in_air": pos_target_air,
              "rotation_current_next_gains_xyz_in_air": rot_lean, "position_current_next_gains_xyz_in_air": pos_lean}
    fmt = "{:.3f} / {:.3f} / {:.3f}".format
    print(f"rotation error about the box's x / y (grasp) / z axes, mean |component| (rad): all steps {fmt(*mean_all)}; "
          f"box in the air ({air_share:.2f} of the steps) {fmt(*mean_air)}; on the table {fmt(*mean_table)}")
    print(f"in the air, targets' mean |component| from rest {fmt(*target_air)} rad; the box follows them with "
          f"gains {fmt(*gain_air)}; their mean |offset| from the rest position along world x / y / z "
          f"{fmt(*pos_target_air)} m, followed with gains {fmt(*pos_gain_air)}")
    print(f"fitted on the current and the next target together: rotation {fmt(*rot_lean[0])} and {fmt(*rot_lean[1])}, "
          f"position {fmt(*pos_lean[0])} and {fmt(*pos_lean[1])}")
    if args.json:
        write_json(args.json, result)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
