"""A scripted squeeze-and-lift of the bimanual box through the policy's own action interface:
hand targets by IK (plain MuJoCo) turned into the arm action, per phase the box's lift, tilt and
pose error to a target straight above it, and the task's pose reward per step against a box left
at rest. It shows what a first, clumsy lift is worth to the policy.

    python benchmarks/scripted_lift.py                    # target 15 cm up, rest orientation
    python benchmarks/scripted_lift.py --lift 0.10 --squeeze 0.02 --wrists grip_axis
    python benchmarks/scripted_lift.py --survey           # grip heights x squeezes x wrist modes

``ScriptedHands`` and ``arm_chains`` also serve the tests (tests/test_bimanual.py) and the reach
survey (benchmarks/bimanual_reach.py).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import mujoco
import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from contact_explicit.sim.kinematics import chain_joints, gravity_held_targets, site_ik  # noqa: E402

#: How the IK turns the hands: not at all (positions only), kept as at the start, or kept only
#: about the axis through both hands, about which two point grips would let the box swing.
WRIST_MODES = ("free", "held", "grip_axis")
#: The world axis through both hands' grip points (the box's side-face normals at rest).
GRIP_AXIS = np.array([[0.0, 1.0, 0.0]])


def driven_joints(env, action: str = "arms") -> list[int]:
    """MuJoCo joint ids of the joints that action term ``action`` drives, in its order."""
    term = env.action_manager.terms[action]
    return [env.robot.mj_joint_ids[j] for j in term.joint_ids]


def arm_chains(env, action: str = "arms") -> list[list[int]]:
    """Per end-effector, the MuJoCo joint ids (root first) that action term ``action`` drives
    and that move the end-effector's site."""
    driven = driven_joints(env, action)
    return [chain_joints(env.sim.mj_model, site, driven) for site in env.robot.ee_site_ids]


class ScriptedHands:
    """Drives both hands of a 1-env bimanual task through its ``arms`` action: hand targets by IK
    (plain MuJoCo), gravity-compensated because the soft arm PD (kp ~ 14 N m/rad) sags by
    tau_gravity / kp."""

    def __init__(self, task_name: str, overrides: tuple[str, ...] = (), settle_steps: int = 50):
        from contact_explicit.rl.runner import make_env
        from contact_explicit.tasks import load_task

        torch.manual_seed(0)  # object friction is drawn at start-up
        task = load_task(task_name, ["env.num_envs=1", *overrides])
        self.env = env = make_env(task, device="cpu", verbose=False)
        env.reset()
        self.mjm, self.arms = env.sim.mj_model, env.action_manager.terms["arms"]
        self.obj = env.objects["object"]
        self.half_width = 0.5 * float(self.obj.cfg.size[1])
        """Half the box's extent between the faces the hands grip (m)."""
        # Solve the IK on the pose the body holds on its PD stand, not the spawn pose: any drop or
        # sag between the two moves every hand off its target (a 2 cm drop put the hands ~3 cm low
        # and ~1 cm ahead before g1_arms spawned at its settled height).
        for _ in range(settle_steps):
            env.step(torch.zeros(1, env.num_actions))
        self.data = mujoco.MjData(self.mjm)
        self.data.qpos[:] = env.sim.qpos[0].numpy()
        self.rest = self.obj.default_pos.numpy().astype(np.float64)
        self._chains = arm_chains(env)
        self._driven = driven_joints(env)
        mujoco.mj_kinematics(self.mjm, self.data)
        self.start_quats = []
        """Each hand site's orientation at the default pose (wxyz)."""
        for site in env.robot.ee_site_ids:
            q = np.zeros(4)
            mujoco.mju_mat2Quat(q, self.data.site_xmat[site])
            self.start_quats.append(q)

    def move(self, hand_offsets: list[list[float]], steps: int, each_step=None, wrists: str = "free") -> None:
        """Hold each hand's target (offset from the object's rest centre, world frame) for
        ``steps`` env steps, calling ``each_step()`` after every step; ``wrists`` (WRIST_MODES)
        says how the IK turns each hand."""
        mjm, data, arms = self.mjm, self.data, self.arms
        if wrists not in WRIST_MODES:
            raise ValueError(f"wrists='{wrists}'; valid: {', '.join(WRIST_MODES)}")
        for e, (site, joints, offset) in enumerate(zip(self.env.robot.ee_site_ids, self._chains, hand_offsets)):
            site_ik(mjm, data, site, joints, self.rest + offset,
                    target_quat=None if wrists == "free" else self.start_quats[e],
                    rot_axes=GRIP_AXIS if wrists == "grip_axis" else None)
        q = gravity_held_targets(mjm, data, self._driven, arms.actuator_ids)
        action = torch.tensor((q - arms.offset.numpy()) / arms.params.scale, dtype=torch.float32)[None]
        for _ in range(steps):
            self.env.step(action)
            if each_step is not None:
                each_step()

    def squeeze_lift(self, grip: float = 0.0, squeeze: float = 0.04, lift: float = 0.12,
                     steps: tuple[int, int, int, int] = (50, 50, 100, 50), approach: float = 0.05,
                     each_step=None, wrists: str = "free"):
        """The scripted lift, phase by phase: hands ``approach`` outside the side faces, then
        ``squeeze`` inside them, raised by ``lift``, and held; targets ``grip`` above the box's
        centre, each phase ``steps[i]`` env steps. A generator: yields each phase's name after it
        ran, so that callers measure where they like."""
        for phase, dy, dz, n in zip(("approach", "squeeze", "lift", "hold"), (approach, -squeeze, -squeeze, -squeeze),
                                    (0.0, 0.0, lift, lift), steps):
            y, z = self.half_width + dy, grip + dz
            self.move([[0.0, y, z], [0.0, -y, z]], n, each_step=each_step, wrists=wrists)
            yield phase


def lift_trial(grip: float, wrists: str, squeeze: float = 0.04, lift: float = 0.12,
               task: str = "Humanoid-Bimanual") -> tuple[float, float, list[bool]]:
    """Approach, squeeze ``squeeze`` into the side faces ``grip`` above the box's centre, lift by
    ``lift``, hold 1 s; returns the box's lift (m), its tilt (rad) and the hands' contact sensors."""
    from contact_explicit.mdp.manipulation import object_tilt

    hands = ScriptedHands(task)
    for _ in hands.squeeze_lift(grip, squeeze, lift, wrists=wrists):
        pass
    return (float(hands.obj.pos_w[0, 2]) - hands.rest[2], float(object_tilt(hands.obj.quat_w)[0]),
            hands.env.robot.ee_contact[0].tolist())


def survey() -> None:
    """``lift_trial`` over grip heights, squeezes, lifts and the three wrist modes (WRIST_MODES), one line each."""
    print(f"{'grip (m)':>8s} {'squeeze':>7s} {'lift to':>7s} {'wrists':>9s} {'lift (m)':>8s} {'tilt (rad)':>10s}  hand sensors")
    for grip in (0.0, 0.04):
        for squeeze in (0.02, 0.03, 0.04):
            for lift in (0.10, 0.12):
                for wrists in WRIST_MODES:
                    got, tilt, contacts = lift_trial(grip, wrists, squeeze, lift)
                    print(f"{grip:8.2f} {squeeze:7.2f} {lift:7.2f} {wrists:>9s} {got:8.3f} {tilt:10.3f}  "
                          f"{contacts}", flush=True)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--task", default="Humanoid-Bimanual-Repose")
    p.add_argument("--lift", type=float, default=0.15, help="hand lift and target height above rest (m)")
    p.add_argument("--squeeze", type=float, default=0.04, help="hand targets this far inside the faces (m)")
    p.add_argument("--grip_height", type=float, default=None,
                   help="hand targets this far above the box's centre (m); default: the task's repose contacts")
    p.add_argument("--wrists", choices=WRIST_MODES, default="free",
                   help="free: the IK places the hands only; held: it also keeps them turned as at the start; "
                        "grip_axis: it keeps their turn about the axis through both hands (world y) only")
    p.add_argument("--keep_orientation", action="store_const", const="held", dest="wrists",
                   help="the same as --wrists held")
    p.add_argument("--survey", action="store_true",
                   help="lift trials over grip heights, squeezes and wrist modes (Humanoid-Bimanual), then exit")
    p.add_argument("overrides", nargs="*", help="config overrides: key.path=value, or a YAML file of settings (cfg/recipes/)")
    args = p.parse_args(argv)
    if args.survey:
        survey()
        return 0

    from contact_explicit.mdp.manipulation import object_pose_tracking, object_tilt

    hands = ScriptedHands(args.task, tuple(args.overrides))
    env = hands.env
    cmd = env.command_manager.get("object_pose")
    pose_cfg = env.reward_manager.cfgs["object_pose"]
    target = torch.tensor(hands.rest, dtype=torch.float32) + torch.tensor([0.0, 0.0, args.lift])
    grip = cmd.params.repose_contacts[0].origin[2] if args.grip_height is None else args.grip_height

    def pin_target():  # the command would draw its own targets; keep this one
        cmd.target_pos[:] = target
        cmd.target_quat[:] = cmd.object.default_quat

    def pose_reward() -> float:
        return float(object_pose_tracking(env, **pose_cfg.params)[0]) * pose_cfg.weight

    pin_target()
    at_rest = pose_reward()
    print(f"{args.task}: target {args.lift:.2f} m above the box's rest pose, rest orientation, grip {grip:.2f} m "
          f"above its centre; "
          f"pose reward per step with the box at rest {at_rest:.3f} (weight included)")
    print(f"{'phase':10s} {'lift (m)':>9s} {'tilt (rad)':>10s} {'pos err (m)':>11s} {'rot err (rad)':>13s} "
          f"{'pose reward':>11s} {'hands on box':>12s}")
    for phase in hands.squeeze_lift(grip, args.squeeze, args.lift, steps=(50, 50, 100, 100), each_step=pin_target,
                                    wrists=args.wrists):
        lift = float(hands.obj.pos_w[0, 2]) - hands.rest[2]
        print(f"{phase:10s} {lift:9.3f} {float(object_tilt(hands.obj.quat_w)[0]):10.3f} {float(cmd.pos_error[0]):11.3f} "
              f"{float(cmd.rot_error[0]):13.3f} {pose_reward():11.3f} {str(env.robot.ee_contact[0].tolist()):>12s}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
