"""Can two point grips hold the box pitched about the line through them?

The repose hands hold the box's +-y faces, each at one point (sphere hands). About the line through
the two points the grip resists a turn only by torsional friction (``friction[1]`` of the object,
whose geom's friction acts in the hands), while gravity turns a pitched box back towards hanging
with its centre below that line. A repose target pitched about that line is then out of reach
beyond the angle friction holds, whatever the policy does.

Plain MuJoCo on the task's own model: the box is put ``--lift`` above its rest pose, pitched by
each of ``--pitch`` about its grip axis, the hands squeezed onto its repose contact points by IK
(``--squeeze`` inside the faces, the arms' targets holding that pose against gravity and the box's
weight, as ``mdp.ResetHandsOnObject`` does), and left for ``--seconds`` with the targets fixed: the
pitch it ends at, per torsional friction of ``--torsional``, for the task's fixed grip and for the
command's hanging grip (``repose_grip: hanging``: the points turned about the grip axis so that the
pitched box hangs from them). Then, for the task's repose targets (its full training ranges), the
part of each target's turn that lies about the grip axis (the twist of a swing-twist split in the
box's frame), and what of it a box held by the fixed grip keeps as rotation error (the start pitch
less the pitch held, interpolated over ``--pitch``) even with everything else exact.

    python benchmarks/grip_pitch.py cfg/recipes/g1_damped_arms.yaml
    python benchmarks/grip_pitch.py --torsional 0.005,0.02,0.05 --squeeze 0.02,0.04 cfg/recipes/g1_damped_arms.yaml
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def floats(text: str) -> list[float]:
    return [float(v) for v in text.split(",")]


def twist_about(q: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """Signed angle (rad) of the twist of unit quaternions ``q`` (n, 4), w first, about the unit
    ``axis`` (3,) of their own frame: q = swing * twist, twist a turn about ``axis``."""
    q = np.where(q[:, :1] < 0, -q, q)
    proj = q[:, 1:] @ axis
    return 2.0 * np.arctan2(proj, q[:, 0])


class PitchedHold:
    """Plain-MuJoCo holds of a task's object, pitched about its repose grip axis, on the task's
    model (built with ``repose_grip: hanging``, so both grips are at hand)."""

    def __init__(self, task_name: str = "Humanoid-Bimanual", overrides: list[str] | tuple[str, ...] = (),
                 command: str = "object_pose", action: str = "arms", object_name: str = "object"):
        import mujoco
        import torch
        from scripted_lift import arm_chains, driven_joints

        from contact_explicit.rl.runner import make_env
        from contact_explicit.tasks import load_task

        torch.manual_seed(0)
        task = load_task(task_name, [*overrides, "env.num_envs=1", f"env.commands.{command}.params.repose_grip=hanging"])
        task.env.curriculum = {}   # the task's full ranges, not a training curriculum's start
        self.env = env = make_env(task, device="cpu", verbose=False)
        for kind, name, terms in (("command", command, env.command_manager.terms),
                                  ("action", action, env.action_manager.terms)):
            if name not in terms:
                raise ValueError(f"task '{task_name}' has no {kind} term '{name}'; it has: {', '.join(terms)}")
        env.reset()
        self.cmd, self.mjm = env.command_manager.terms[command], env.sim.mj_model
        self.obj = env.objects[object_name]
        mjm = self.mjm
        self.geom = mujoco.mj_name2id(mjm, mujoco.mjtObj.mjOBJ_GEOM, object_name)
        self.hand_geoms = set(env.robot.ee_geom_ids)
        self.chains, self.driven = arm_chains(env, action), driven_joints(env, action)
        self.actuators = list(env.action_manager.terms[action].actuator_ids)
        self.start_qpos = env.sim.qpos[0].numpy().astype(np.float64)
        self.obj_qadr = int(mjm.jnt_qposadr[mujoco.mj_name2id(mjm, mujoco.mjtObj.mjOBJ_JOINT, object_name)])
        # Every actuator's target where the reset pose has its joint (legs and waist hold it).
        self.hold_ctrl = self.start_qpos[mjm.jnt_qposadr[mjm.actuator_trnid[:, 0]]].copy()
        normals = np.array([r.direction for r in self.cmd.params.repose_contacts], dtype=np.float64)
        self.normals = normals / np.linalg.norm(normals, axis=1, keepdims=True)   # (num_ee, 3), box frame, outward
        axis = (self.cmd.local_contacts[0, 0] - self.cmd.local_contacts[0, 1]).numpy().astype(np.float64)
        self.axis = axis / np.linalg.norm(axis)                                   # the grip axis, box frame
        self.rest_quat = self.obj.default_quat.numpy().astype(np.float64)

    def __call__(self, pitch: float, torsional: float, squeeze: float = 0.02, hanging: bool = False,
                 lift: float = 0.10, seconds: float = 2.0) -> tuple[float, float, int]:
        """(end pitch about the grip axis (rad), end height above the rest pose (m), the hand-object
        contacts' dim) of the object put ``lift`` up, pitched by ``pitch``, squeezed by the fixed or
        the hanging grip and left for ``seconds`` with the arms' targets fixed."""
        import mujoco

        turn, quat = np.zeros(4), np.zeros(4)
        mujoco.mju_axisAngle2Quat(turn, self.axis, pitch)
        mujoco.mju_mulQuat(quat, self.rest_quat, turn)
        pos = self.obj.default_pos.numpy().astype(np.float64) + np.array([0.0, 0.0, lift])
        end_pos, end_quat, dim = self.hold_pose(pos, quat, torsional, squeeze, hanging, seconds)
        end = float(twist_about(_from_rest(self.rest_quat, end_quat[None]), self.axis)[0])
        return end, float(end_pos[2] - self.obj.default_pos[2]), dim

    def hold_pose(self, pos: np.ndarray, quat: np.ndarray, torsional: float, squeeze: float = 0.02,
                  hanging: bool = False, seconds: float = 2.0) -> tuple[np.ndarray, np.ndarray, int]:
        """Put the object at ``pos`` (3,), ``quat`` (4,) (world frame), squeeze it by the fixed or the
        hanging grip for that orientation, leave it ``seconds`` with the arms' targets fixed: its end
        position (3,) and orientation (4,) and the hand-object contacts' dim (0: none)."""
        import mujoco
        import torch

        from contact_explicit.sim.kinematics import gravity_held_targets, site_ik

        env, cmd, m = self.env, self.cmd, self.mjm.__copy__()
        m.geom_friction[self.geom, 1] = torsional
        rot = np.zeros(9)
        mujoco.mju_quat2Mat(rot, quat)
        rot = rot.reshape(3, 3)
        grip = cmd.repose_contacts_for(torch.tensor(quat, dtype=torch.float32)[None])[0] if hanging else cmd.local_contacts[0]
        local = grip.numpy().astype(np.float64) - cmd.params.contact_offset * self.normals   # just touching
        data = mujoco.MjData(m)
        data.qpos[:] = self.start_qpos
        q = self.obj_qadr

        def arm_pose(inset: float) -> np.ndarray:
            data.qpos[q:q + 3], data.qpos[q + 3:q + 7] = pos, quat
            for e, (site, joints) in enumerate(zip(env.robot.ee_site_ids, self.chains)):
                site_ik(m, data, site, joints, pos + rot @ (local[e] - inset * self.normals[e]))
            return data.qpos[m.jnt_qposadr[self.driven]].copy()

        grasp = arm_pose(0.0)
        arm_pose(squeeze)
        weight = self.obj.cfg.mass * m.opt.gravity / len(env.robot.ee_site_ids)
        ctrl = self.hold_ctrl.copy()
        ctrl[self.actuators] = gravity_held_targets(m, data, self.driven, self.actuators,
                                                    [(site, weight) for site in env.robot.ee_site_ids], links=True)
        data.qpos[m.jnt_qposadr[self.driven]] = grasp
        data.qpos[q:q + 3], data.qpos[q + 3:q + 7] = pos, quat
        data.qvel[:] = 0.0
        data.ctrl[:] = ctrl
        dim = 0
        for _ in range(int(round(seconds / m.opt.timestep))):
            mujoco.mj_step(m, data)
            for c in data.contact[:data.ncon]:
                if {c.geom1, c.geom2} & self.hand_geoms and self.geom in (c.geom1, c.geom2):
                    dim = max(dim, int(c.dim))
        return data.qpos[q:q + 3].copy(), data.qpos[q + 3:q + 7].copy(), dim


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--task", default="Humanoid-Bimanual")
    p.add_argument("--command", default="object_pose", help="the task's BimanualObjectCommand term")
    p.add_argument("--action", default="arms", help="the action term whose joints move the hands")
    p.add_argument("--object", default="object", help="the object's name in the scene")
    p.add_argument("--pitch", type=floats, default=floats("0,0.1,0.2,0.3,0.45,0.6"),
                   help="start pitches about the grip axis (rad), comma-separated")
    p.add_argument("--torsional", type=floats, default=floats("0.005,0.02,0.05"),
                   help="torsional friction coefficients (m) of the box, comma-separated (the task's: 0.005)")
    p.add_argument("--squeeze", type=floats, default=floats("0.02"),
                   help="how far (m) inside the faces the arms' targets put the hands, comma-separated")
    p.add_argument("--lift", type=float, default=0.10, help="height (m) above the rest pose")
    p.add_argument("--seconds", type=float, default=2.0, help="time held (s)")
    p.add_argument("overrides", nargs="*", help="config overrides: key.path=value, or a YAML file of settings (cfg/recipes/)")
    args = p.parse_args(argv)

    from contact_explicit.utils.config import ConfigError

    try:
        hold = PitchedHold(args.task, args.overrides, args.command, args.action, args.object)
    except (ConfigError, ValueError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    cmd, axis, rest_quat = hold.cmd, hold.axis, hold.rest_quat
    print(f"{args.task}: box {args.lift:.2f} m up, squeezed between the hands and held {args.seconds:.1f} s; "
          f"start -> end pitch about the grip axis (rad), end height above rest (m)")
    pitches = np.array(args.pitch)
    kept = {}     # (squeeze, torsional) -> the fixed grip's end pitch per start pitch
    for squeeze in args.squeeze:
        for torsional in args.torsional:
            for hanging in (False, True):
                row, dims, ends = [], set(), []
                for pitch in pitches:
                    end, height, dim = hold(float(pitch), torsional, squeeze, hanging, args.lift, args.seconds)
                    dims.add(dim)
                    ends.append(end if height > 0.5 * args.lift else 0.0)   # a dropped box holds nothing
                    row.append(f"{pitch:.2f} -> {end:+.3f} ({height:+.3f} m)")
                if not hanging:
                    kept[(squeeze, torsional)] = np.array(ends)
                print(f"{'hanging' if hanging else 'fixed'} grip, squeeze {squeeze:.3f} m, torsional friction "
                      f"{torsional:.3f} m (contact dim {'/'.join(map(str, sorted(dims)))}): " + "; ".join(row))

    bank_pos, bank_quat = cmd.target_bank()
    rel = _from_rest(rest_quat, bank_quat.numpy().astype(np.float64))
    twist = np.abs(twist_about(rel, axis))
    print(f"repose targets of the bank ({len(twist)}, full ranges): turn about the grip axis, mean |twist| "
          f"{twist.mean():.3f} rad, median {np.median(twist):.3f}, above 0.3 rad in {np.mean(twist > 0.3):.0%}")
    order = np.argsort(pitches)
    for (squeeze, torsional), ends in kept.items():
        # Beyond the largest start pitch the box is taken to hold no more than there.
        held = np.interp(twist, pitches[order], np.clip(np.abs(ends[order]), 0.0, pitches[order]))
        print(f"fixed grip, squeeze {squeeze:.3f}, torsional {torsional:.3f}: rotation error the grip axis alone "
              f"leaves, mean over the bank: {np.mean(twist - held):.3f} rad")
    return 0


def _from_rest(rest_quat: np.ndarray, quats: np.ndarray) -> np.ndarray:
    """rest^-1 * q for each of ``quats`` (n, 4), w first: the turns from the rest orientation (4,)."""
    import torch

    from contact_explicit.utils.math import quat_conjugate, quat_mul

    q = torch.as_tensor(quats, dtype=torch.float64)
    rest = torch.as_tensor(rest_quat, dtype=torch.float64).expand_as(q)
    return quat_mul(quat_conjugate(rest), q).numpy()


if __name__ == "__main__":
    sys.exit(main())
