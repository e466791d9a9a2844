"""How still a PD stand holds the body while the arms move: the bimanual G1's hands are sent from
the default pose to grip points beside the box (the scripted IK of benchmarks/scripted_lift.py)
and the pelvis and hands are followed for 3 s. A stand that rocks on its ankles moves every hand
target a policy or a script aims at in the world frame.

    python benchmarks/stand_sway.py                           # the task as configured
    python benchmarks/stand_sway.py env.sim.integrator=euler env.scene.robot=PATH/g1_arms_old.yaml

Prints, per time, the pelvis's forward offset and pitch and the left hand's distance from its
target; then the pelvis's largest offset and its oscillation over the last second.

``--rest`` instead leaves every actuator at its default target and the object out of reach, and
steps plain MuJoCo on the env's own model (the task's time step, solver and cone) for ``--seconds``:
it prints the joint speeds (rms, rad/s) of the arms, of the legs and waist, and the base's turn
rate over the last two thirds. A stand that never comes to rest moves the hands with it.

    python benchmarks/stand_sway.py --rest [env.scene.robot=g1_arms_damped] [env.sim.dt=0.002]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import mujoco
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from scripted_lift import ScriptedHands, driven_joints  # noqa: E402


def stand_sway(task: str = "Humanoid-Bimanual", overrides: tuple[str, ...] = (), steps: int = 150) -> dict[str, np.ndarray]:
    """Send both hands 5 cm outside the box's side faces and record, per env step, the pelvis's
    position (num_steps, 3), its pitch (num_steps,) in rad and the hands' distances from their
    targets (num_steps, 2) in m."""
    hands = ScriptedHands(task, overrides)
    env, base = hands.env, hands.env.robot.cfg.base_body
    body = mujoco.mj_name2id(hands.mjm, mujoco.mjtObj.mjOBJ_BODY, base)
    offsets = np.array([[0.0, hands.half_width + 0.05, 0.0], [0.0, -hands.half_width - 0.05, 0.0]])
    pelvis, pitch, hand_err = [], [], []

    def record():
        pelvis.append(env.sim.xpos[0, body].numpy().astype(np.float64))
        w, x, y, z = env.sim.xquat[0, body].numpy().astype(np.float64)
        pitch.append(np.arcsin(np.clip(2.0 * (w * y - z * x), -1.0, 1.0)))
        sites = env.sim.site_xpos[0, env.robot.ee_site_ids].numpy()
        hand_err.append(np.linalg.norm(sites - (hands.rest + offsets), axis=-1))

    start = env.sim.xpos[0, body].numpy().astype(np.float64)
    hands.move(offsets.tolist(), steps, each_step=record)
    return {"pelvis": np.array(pelvis) - start, "pitch": np.array(pitch), "hand_error": np.array(hand_err),
            "step_dt": np.array(env.step_dt)}


def stand_rest(task: str = "Humanoid-Bimanual", overrides: tuple[str, ...] = (), seconds: float = 6.0) -> dict[str, float]:
    """Step the stand at its default targets, the object 3 m away, in plain MuJoCo on the env's
    model for ``seconds``; rms joint speeds (rad/s) of the arms and of the other joints, and the
    base's angular speed, over the last two thirds."""
    from contact_explicit.rl.runner import make_env
    from contact_explicit.tasks import load_task

    env = make_env(load_task(task, list(overrides)), device="cpu", verbose=False)
    m = env.sim.mj_model  # the task's options (time step, solver, cone) are set on it
    d = mujoco.MjData(m)
    d.qpos[:] = env.sim.qpos[0].numpy()
    d.qvel[:] = 0.0
    free = [j for j in range(m.njnt) if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE]
    base = m.body(env.robot.cfg.base_body).id
    for j in free:
        if m.jnt_bodyid[j] != base:
            d.qpos[m.jnt_qposadr[j]] += 3.0
    driven = set(driven_joints(env))  # the arms, as the policy's action term drives them
    hinges = [j for j in range(m.njnt) if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE]
    arm = [m.jnt_dofadr[j] for j in hinges if j in driven]
    other = [m.jnt_dofadr[j] for j in hinges if j not in driven]
    base_dof = m.jnt_dofadr[next(j for j in free if m.jnt_bodyid[j] == base)]
    d.ctrl[:] = d.qpos[m.jnt_qposadr[m.actuator_trnid[:, 0]]]
    n = int(round(seconds / m.opt.timestep))
    arm_v, other_v, turn = [], [], []
    for i in range(n):
        mujoco.mj_step(m, d)
        if i >= n // 3:
            arm_v.append(d.qvel[arm].copy()); other_v.append(d.qvel[other].copy())
            turn.append(d.qvel[base_dof + 3: base_dof + 6].copy())
    rms = lambda x: float(np.sqrt(np.mean(np.square(x))))  # noqa: E731
    return {"arms": rms(arm_v), "legs_waist": rms(other_v), "base_turn": rms(turn), "dt": float(m.opt.timestep)}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--task", default="Humanoid-Bimanual")
    p.add_argument("--steps", type=int, default=150, help="env steps to follow (50 per second)")
    p.add_argument("--rest", action="store_true", help="no arm motion: how far the stand is from rest")
    p.add_argument("--seconds", type=float, default=6.0, help="with --rest: simulated time (default 6 s)")
    p.add_argument("overrides", nargs="*", help="config overrides: key.path=value, or a YAML file of settings (cfg/recipes/)")
    args = p.parse_args(argv)
    if args.rest:
        r = stand_rest(args.task, tuple(args.overrides), args.seconds)
        print(f"{args.task} {' '.join(args.overrides)}: at the default targets, dt {r['dt']} s, "
              f"last {2 * args.seconds / 3:.1f} s of {args.seconds:.1f}")
        print(f"rms joint speed (rad/s): arms {r['arms']:.4f}, legs and waist {r['legs_waist']:.4f}; "
              f"base turn rate {r['base_turn']:.4f}")
        return 0
    out = stand_sway(args.task, tuple(args.overrides), args.steps)
    dt = float(out["step_dt"])
    print(f"{args.task} {' '.join(args.overrides)}: hands to 5 cm outside the box's side faces")
    print(f"{'t (s)':>6s} {'pelvis x (m)':>12s} {'pitch (rad)':>11s} {'hand error (m)':>14s}")
    for i in [k for k in (4, 9, 19, 29, 49, 74, 99, 124, 149) if k < args.steps]:
        print(f"{(i + 1) * dt:6.2f} {out['pelvis'][i, 0]:12.4f} {out['pitch'][i]:11.4f} {out['hand_error'][i, 0]:14.4f}")
    last = out["pelvis"][-int(round(1.0 / dt)):, 0]
    print(f"pelvis: largest forward offset {np.abs(out['pelvis'][:, 0]).max():.4f} m, "
          f"over the last second {last.min():.4f}..{last.max():.4f} m (std {last.std():.4f})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
