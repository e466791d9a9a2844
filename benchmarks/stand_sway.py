"""How still a PD stand holds the body while the arms move: the bimanual G1's hands are sent from
the default pose to grip points beside the box (the scripted IK of benchmarks/scripted_lift.py)
and the pelvis and hands are followed for 3 s. A stand that rocks on its ankles moves every hand
target a policy or a script aims at in the world frame.

    python benchmarks/stand_sway.py                           # the task as configured
    python benchmarks/stand_sway.py env.sim.integrator=euler env.scene.robot=PATH/g1_arms_old.yaml

Prints, per time, the pelvis's forward offset and pitch and the left hand's distance from its
target; then the pelvis's largest offset and its oscillation over the last second.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import mujoco
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from scripted_lift import ScriptedHands  # noqa: E402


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


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--task", default="Humanoid-Bimanual")
    p.add_argument("--steps", type=int, default=150, help="env steps to follow (50 per second)")
    p.add_argument("overrides", nargs="*", help="config overrides key.path=value")
    args = p.parse_args(argv)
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
