"""Does a held box stop short of its target because the hands sag, or because the policy asks short?

Rolls a Humanoid-Bimanual policy out on repose only (noise-free, the ranges as configured) and, at
sampled steps with the box in the air, compares three points per env: where the box's grip should
be (the midpoint of the two repose contact points on the box at its target pose), where the hands
are (the midpoint of the hand sites), and where the policy's joint targets would put the hands on
rigid arms (forward kinematics of the action term's targets, plain MuJoCo). The soft arm PD
(kp ~ 14 N m/rad) holds the arms' own weight through gravity compensation but not the box's
(unless ``env.actions.arms.params.payload`` names it), so the hands settle below and inside their
targets; if the targets' midpoint reaches the target grip where the hands' does not, the shortfall
is the arms' compliance, not the policy's choice. Per point: the mean distance from the target
grip, and the least-squares gain (with an intercept) of its offset from the rest grip on the target
grip's offset, per world axis (1: follows, 0: ignores).

    python benchmarks/hand_sag.py --checkpoint CKPT --num_envs 32 --steps 500 \\
        cfg/recipes/g1_damped_arms.yaml cfg/recipes/palm_friction.yaml
"""

from __future__ import annotations

import torch

from bimanual_rollout import load_rollout, parse_rollout_args, rollout_parser
from repose_error_axes import axis_fit


def gains(offset: torch.Tensor, target: torch.Tensor) -> list[float]:
    """Per-axis least-squares gain (a line with an intercept) of ``offset`` on ``target`` (n, 3): 3 floats."""
    return axis_fit(offset[None], [target[None]], torch.ones(1, offset.shape[0]))[1].tolist()


def main(argv: list[str] | None = None) -> int:
    p = rollout_parser(__doc__, num_envs=32, steps=500)
    p.add_argument("--every", type=int, default=5, help="sample every this many env steps (default 5)")
    args = parse_rollout_args(p, argv)
    if args.every < 1:
        p.error(f"--every must be at least 1, got {args.every}")

    import mujoco

    from contact_explicit.utils.io import write_json
    from contact_explicit.utils.math import quat_apply

    loaded = load_rollout(args, "repose")
    if loaded is None:
        return 2
    env, policy = loaded
    obj, cmd = env.objects["object"], env.command_manager.terms["object_pose"]
    arms = env.action_manager.terms["arms"]
    mjm, sites = env.sim.mj_model, env.robot.ee_site_ids
    arm_qpos = mjm.jnt_qposadr[[env.robot.mj_joint_ids[j] for j in arms.joint_ids]]
    local = cmd.local_contacts[0]                                     # (num_ee, 3): repose contacts
    rest_grip = (obj.default_pos + quat_apply(obj.default_quat.expand(local.shape[0], 4), local)).mean(0).cpu()
    data = mujoco.MjData(mjm)
    grip, hands, asked = [], [], []                                   # (samples, 3) per step sampled
    obs = env.reset()
    policy.reset()
    with torch.inference_mode():
        for t in range(args.steps):
            obs, _, dones, _ = env.step(policy(obs))
            policy.reset(dones)
            if t < args.warmup_steps or t % args.every:
                continue
            held = ~obj.supported
            n_ee = local.shape[0]
            points = cmd.target_pos[:, None] + quat_apply(cmd.target_quat[:, None].expand(-1, n_ee, 4),
                                                          local.expand(env.num_envs, -1, -1))   # (num_envs, num_ee, 3)
            grip.append(points[held].mean(1).cpu())
            hands.append(env.robot.ee_pos_w[held].mean(1).cpu())
            qpos, targets = env.sim.qpos[held].cpu().numpy(), arms.target[held].cpu().numpy()
            for q, target in zip(qpos, targets):      # the hands on rigid arms at the joint targets
                data.qpos[:] = q
                data.qpos[arm_qpos] = target
                mujoco.mj_kinematics(mjm, data)
                asked.append(torch.tensor(data.site_xpos[sites].mean(0), dtype=torch.float32)[None])
    grip, hands = torch.cat(grip), torch.cat(hands)
    if len(grip) == 0:
        print("the box was never in the air at a sampled step: nothing to compare")
        return 1
    asked = torch.cat(asked)
    target_offset = grip - rest_grip
    result = {"checkpoint": str(args.checkpoint), "num_envs": args.num_envs, "steps": args.steps,
              "overrides": args.overrides, "samples": len(grip),
              "hands_distance_m": float((hands - grip).norm(dim=1).mean()),
              "targets_distance_m": float((asked - grip).norm(dim=1).mean()),
              "targets_minus_hands_xyz_m": (asked - hands).mean(dim=0).tolist(),
              "hands_gain_xyz": gains(hands - rest_grip, target_offset),
              "targets_gain_xyz": gains(asked - rest_grip, target_offset),
              "target_grip_mean_abs_offset_xyz_m": target_offset.abs().mean(dim=0).tolist()}
    fmt = "{:.3f} / {:.3f} / {:.3f}".format
    print(f"{len(grip)} samples with the box in the air; the target grip's mean |offset| from rest "
          f"{fmt(*result['target_grip_mean_abs_offset_xyz_m'])} m (world x / y / z)")
    print(f"hands' midpoint:   {result['hands_distance_m']:.3f} m from the target grip, gains {fmt(*result['hands_gain_xyz'])}")
    print(f"targets' midpoint: {result['targets_distance_m']:.3f} m from the target grip, gains {fmt(*result['targets_gain_xyz'])}; "
          f"targets minus hands {fmt(*result['targets_minus_hands_xyz_m'])} m")
    if args.json:
        write_json(args.json, result)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
