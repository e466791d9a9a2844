"""Robot description: which MJCF, which bodies are end-effectors, default pose and PD gains.

A robot is plugged in by config alone: an MJCF file plus ``cfg/robots/<name>.yaml`` that
fills :class:`RobotCfg`. Joint-indexed settings are mappings from a regular expression over
joint names to a value; the first pattern that fully matches a joint wins.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import mujoco

from contact_explicit.utils.config import MISSING, ConfigError, config_changes, from_dict, load_yaml, to_dict
from contact_explicit.utils.io import file_sha256

#: Integrators a robot's gains or a task may ask for (mujoco-warp also has RK4, which contacts make costly).
INTEGRATORS = {"euler": mujoco.mjtIntegrator.mjINT_EULER, "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST}
#: Folder of the bundled robot MJCF files.
ROBOTS_DIR = Path(__file__).resolve().parent
#: Folder of the bundled robot YAML files.
ROBOT_CFG_DIR = ROBOTS_DIR.parents[1] / "cfg" / "robots"


@dataclass
class EndEffectorCfg:
    """One end-effector: a contact geom and a site at its contact point."""

    name: str
    """Short name used in logs and observations (e.g. ``FL``)."""
    geom: str
    """Collision geom whose contacts count as this end-effector's contacts."""
    site: str
    """Site whose position is the end-effector position."""


@dataclass
class ActuatorGroupCfg:
    """PD gains for the joints whose names match ``joints`` (MuJoCo position actuators)."""

    joints: str
    """Regular expression over joint names."""
    kp: float
    """Proportional gain (N m / rad)."""
    kd: float
    """Derivative gain (N m s / rad), realised as actuator damping."""
    effort_limit: float | None = None
    """Torque clamp (N m); None keeps the MJCF's forcerange."""
    armature: float | None = None
    """Reflected rotor inertia added to the joints (kg m^2); None keeps the MJCF's."""


@dataclass
class RobotCfg:
    """Everything the framework needs to know about a robot beyond its MJCF."""

    name: str
    """Robot name, matching its YAML file name."""
    mjcf: str
    """MJCF path, relative to ``contact_explicit/robots/`` (or absolute)."""
    base_body: str
    """Floating-base body (must carry the free joint)."""
    init_pos: list[float]
    """Base position (m) at reset, world frame."""
    init_quat: list[float] = field(default_factory=lambda: [1.0, 0.0, 0.0, 0.0])
    """Base orientation (w, x, y, z) at reset."""
    default_joint_pos: dict[str, float] = field(default_factory=dict)
    """Default joint angles (rad) by joint-name regex; unmatched joints default to 0."""
    actuators: list[ActuatorGroupCfg] = field(default_factory=list)
    """PD gains by joint group; every actuated joint must match one group."""
    end_effectors: list[EndEffectorCfg] = field(default_factory=list)
    """End-effectors in the order used by contact goals and observations."""
    fixed_base: bool = False
    """Weld the base to the world (no free joint) for manipulation on a fixed stand."""
    integrator: str = "euler"
    """Integrator the PD gains are stable under: euler, or implicitfast for a kd beyond explicit
    Euler's limit (kp dt^2 / I + 2 kd dt / I < 4 on the lightest link); a task's sim.integrator overrides it."""

    @property
    def mjcf_path(self) -> Path:
        path = Path(self.mjcf)
        return path if path.is_absolute() else ROBOTS_DIR / path

    def __post_init__(self) -> None:
        if len(self.init_pos) != 3:
            raise ConfigError(f"robot '{self.name}': init_pos must have 3 values, got {self.init_pos}")
        if len(self.init_quat) != 4:
            raise ConfigError(f"robot '{self.name}': init_quat must have 4 values, got {self.init_quat}")
        if self.integrator not in INTEGRATORS:
            raise ConfigError(f"robot '{self.name}': unknown integrator '{self.integrator}'; valid: {', '.join(INTEGRATORS)}")


def available_robots() -> list[str]:
    """Names of the robots with a YAML file under ``cfg/robots``."""
    return sorted(p.stem for p in ROBOT_CFG_DIR.glob("*.yaml"))


def load_robot_cfg(name: str) -> RobotCfg:
    """Load ``cfg/robots/<name>.yaml`` (or a path to a YAML file)."""
    path = Path(name)
    if path.suffix not in (".yaml", ".yml"):
        path = ROBOT_CFG_DIR / f"{name}.yaml"
        if not path.is_file():
            raise ConfigError(f"unknown robot '{name}'; valid: {', '.join(available_robots())}")
    cfg = from_dict(RobotCfg, load_yaml(path), where=f"robot[{path.stem}]")
    if not cfg.mjcf_path.is_file():
        raise ConfigError(f"robot '{cfg.name}': MJCF file '{cfg.mjcf_path}' does not exist")
    return cfg


def apply_actuator_gains(spec: mujoco.MjSpec, robot: RobotCfg,
                         groups: list[ActuatorGroupCfg] | None = None) -> None:
    """Write PD gains into the MJCF's position actuators: each actuated joint takes the first of
    ``groups`` (default: the robot's ``actuators``) whose pattern fully matches its name."""
    groups = robot.actuators if groups is None else groups
    for act in spec.actuators:
        joint = act.target
        group = next((g for g in groups if re.fullmatch(g.joints, joint)), None)
        if group is None:
            raise ConfigError(f"robot '{robot.name}': actuated joint '{joint}' matches no actuator group; "
                              f"groups: {', '.join(g.joints for g in groups) or '(none)'}")
        act.gainprm[0] = group.kp
        act.biasprm[0], act.biasprm[1], act.biasprm[2] = 0.0, -group.kp, -group.kd
        if group.effort_limit is not None:
            act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
            act.forcerange = [-group.effort_limit, group.effort_limit]
        if group.armature is not None:
            spec.joint(joint).armature = group.armature


def joint_gains(robot: RobotCfg, groups: list[ActuatorGroupCfg] | None = None) -> dict[str, dict]:
    """What each actuated joint of ``robot``'s MJCF gets from ``groups`` (default: the robot's
    ``actuators``), read back from the compiled model: ``{joint: {kp, kd, effort_limit, armature}}``
    (``effort_limit`` None where the actuator is not force-limited). Two group lists that give
    every joint the same gains (one restating another's groups, one splicing them in) record the
    same."""
    spec = mujoco.MjSpec.from_file(str(robot.mjcf_path))
    apply_actuator_gains(spec, robot, groups)
    model = spec.compile()
    gains = {}
    for i in range(model.nu):
        joint = model.joint(int(model.actuator_trnid[i, 0]))
        limited = bool(model.actuator_forcelimited[i])
        gains[joint.name] = {
            "kp": float(model.actuator_gainprm[i, 0]),
            "kd": float(-model.actuator_biasprm[i, 2]),
            "effort_limit": float(model.actuator_forcerange[i, 1]) if limited else None,
            "armature": float(model.dof_armature[joint.dofadr[0]]),
        }
    return gains


def robot_record(cfg: RobotCfg) -> dict:
    """The robot as a checkpoint records it: its config as plain data, the gains each joint gets
    from it (:func:`joint_gains`) and a digest of its MJCF file, so that a policy played on a robot
    changed since training (a new spawn height, other gains, an edited model) says so."""
    digest = file_sha256(cfg.mjcf_path)[:16] if cfg.mjcf_path.is_file() else None
    return {**to_dict(cfg), "joint_gains": joint_gains(cfg), "mjcf_sha256": digest}


def record_changes(trained: dict, robot: RobotCfg) -> list[tuple[str, Any, Any]]:
    """``(key, trained value, value now)`` for each way ``robot`` differs from a checkpoint's
    :func:`robot_record`. Gains are compared joint by joint, one entry per gain and pair of values
    naming the joints it changed on, so that actuator groups laid out anew to the same effect are
    no change. A record from before joint gains were recorded has its groups resolved on today's
    MJCF (whose edits its digest shows)."""
    trained, now = dict(trained), robot_record(robot)
    old_gains, new_gains = trained.pop("joint_gains", None), now.pop("joint_gains")
    if old_gains is None:
        try:
            groups = [from_dict(ActuatorGroupCfg, g, where="checkpoint robot.actuators") for g in trained["actuators"]]
            old_gains = joint_gains(robot, groups)
        except (ConfigError, KeyError, TypeError):  # groups that no longer fit: compare the lists themselves
            return config_changes(trained, now, "robot.")
    trained.pop("actuators", None)
    now.pop("actuators")
    changes = config_changes(trained, now, "robot.")
    by_value: dict[tuple, list[str]] = {}
    for joint in [*old_gains, *(j for j in new_gains if j not in old_gains)]:
        old, new = old_gains.get(joint, {}), new_gains.get(joint, {})
        for key in [*old, *(k for k in new if k not in old)]:
            before, after = old.get(key, MISSING), new.get(key, MISSING)
            if before != after:
                by_value.setdefault((key, before, after), []).append(joint)
    for (key, before, after), joints in by_value.items():
        names = ", ".join(joints[:2]) + (f" and {len(joints) - 2} more" if len(joints) > 2 else "")
        changes.append((f"robot.joint_gains.{key} ({names})", before, after))
    return changes
