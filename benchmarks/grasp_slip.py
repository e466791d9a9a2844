"""How fast a box squeezed between two sphere hands slips down, per friction cone and impratio.

Two sphere "hands" (radius 0.035 m, friction 1) squeeze the bimanual box (0.2 x 0.2 x 0.23 m,
0.6 kg, friction 2) from the sides with a constant force while gravity pulls it down. With
friction 2 any squeeze above 1.5 N carries the box in a rigid world; MuJoCo's soft contacts let
it creep, and the friction cone and impratio set how fast. Plain MuJoCo on the CPU:

    python benchmarks/grasp_slip.py
    python benchmarks/grasp_slip.py --forces 5 10 --seconds 4
"""

from __future__ import annotations

import argparse
import itertools
import sys

import mujoco

GRASP_XML = """
<mujoco>
  <option timestep="0.005"/>
  <worldbody>
    <body name="box" pos="0 0 1"><freejoint/>
      <geom type="box" size="0.1 0.1 0.115" mass="0.6" friction="2 0.005 0.0001" condim="4"/></body>
    <body pos="0 0.14 1"><joint name="left" type="slide" axis="0 1 0"/>
      <geom type="sphere" size="0.035" mass="0.3" friction="1 0.005 0.0001"/></body>
    <body pos="0 -0.14 1"><joint name="right" type="slide" axis="0 1 0"/>
      <geom type="sphere" size="0.035" mass="0.3" friction="1 0.005 0.0001"/></body>
  </worldbody>
  <actuator><motor joint="left" gear="-1"/><motor joint="right" gear="1"/></actuator>
</mujoco>"""
"""The grasp scene; the box's free joint comes first, so qpos[2] is its height."""


def grasp_model(cone: str = "pyramidal", impratio: float = 1.0) -> mujoco.MjModel:
    mjm = mujoco.MjModel.from_xml_string(GRASP_XML)
    mjm.opt.cone = mujoco.mjtCone.mjCONE_ELLIPTIC if cone == "elliptic" else mujoco.mjtCone.mjCONE_PYRAMIDAL
    mjm.opt.impratio = impratio
    return mjm


def box_slip(mjm: mujoco.MjModel, force: float, seconds: float = 2.0) -> tuple[float, float]:
    """(slide speed over the last second in m/s, total drop in m) under ``force`` N of squeeze."""
    d = mujoco.MjData(mjm)
    d.ctrl[:] = force
    steps = round(seconds / mjm.opt.timestep)
    last_second = steps - round(1.0 / mjm.opt.timestep)
    z0 = d.qpos[2]
    for i in range(steps):
        if i == last_second:
            z1 = d.qpos[2]
        mujoco.mj_step(mjm, d)
    return z1 - d.qpos[2], z0 - d.qpos[2]


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--forces", type=float, nargs="+", default=[2.0, 5.0, 10.0], help="squeeze forces (N)")
    p.add_argument("--impratios", type=float, nargs="+", default=[1.0, 10.0])
    p.add_argument("--seconds", type=float, default=2.0, help="squeeze duration (>= 1 s); slip is its last second")
    args = p.parse_args(argv)
    if args.seconds < 1.0:
        p.error(f"--seconds must be >= 1, got {args.seconds}")
    print(f"box slip (cm/s over the last of {args.seconds:g} s, total drop in brackets), MuJoCo {mujoco.__version__}")
    print("| cone, impratio | " + " | ".join(f"{f:g} N" for f in args.forces) + " |")
    print("|---|" + "---:|" * len(args.forces))
    for cone, imp in itertools.product(("pyramidal", "elliptic"), args.impratios):
        mjm = grasp_model(cone, imp)
        cells = []
        for f in args.forces:
            speed, drop = box_slip(mjm, f, args.seconds)
            cells.append("falls" if drop > 0.5 else f"{100 * speed:.2f} ({100 * drop:.1f} cm)")
        print(f"| {cone}, {imp:g} | " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
