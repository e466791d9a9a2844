"""Plain-MuJoCo models of the project's robots for the robot tests: the MJCF on a floor plane,
with the robot YAML's PD gains written in by the framework's own code."""

from __future__ import annotations

import re

import mujoco
import numpy as np

from contact_explicit.robots.robot_cfg import INTEGRATORS, apply_actuator_gains


def plain_model(cfg, dt: float, gains: bool = True) -> mujoco.MjModel:
    """The robot of ``cfg`` (a RobotCfg) standing on a plane, compiled by plain MuJoCo."""
    spec = mujoco.MjSpec.from_file(str(cfg.mjcf_path))
    if gains:
        apply_actuator_gains(spec, cfg)
    spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0.0, 0.0, 0.05],
                            contype=1, conaffinity=1)
    model = spec.compile()
    model.opt.timestep = dt
    model.opt.integrator = INTEGRATORS[cfg.integrator]  # what the robot's gains are stable under
    return model


def default_qpos(cfg, model: mujoco.MjModel) -> np.ndarray:
    """Default joint angles in actuated-joint (qpos[7:]) order; the first full match wins."""
    q = np.zeros(model.nq - 7)
    for j in range(1, model.njnt):
        name = model.joint(j).name
        for pattern, value in cfg.default_joint_pos.items():
            if re.fullmatch(pattern, name):
                q[model.jnt_qposadr[j] - 7] = value
                break
    return q
