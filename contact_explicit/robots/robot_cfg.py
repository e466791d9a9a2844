"""Robot description: which MJCF, which bodies are end-effectors, default pose and PD gains.

A robot is plugged in by config alone: an MJCF file plus ``cfg/robots/<name>.yaml`` that
fills :class:`RobotCfg`. Joint-indexed settings are mappings from a regular expression over
joint names to a value; the first pattern that fully matches a joint wins.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import mujoco

from contact_explicit.utils.config import ConfigError, from_dict, load_yaml, to_dict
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


def robot_record(cfg: RobotCfg) -> dict:
    """The robot as a checkpoint records it: its config as plain data plus a digest of its MJCF
    file, so that a policy played on a robot changed since training (a new spawn height, other
    gains, an edited model) says so."""
    digest = file_sha256(cfg.mjcf_path)[:16] if cfg.mjcf_path.is_file() else None
    return {**to_dict(cfg), "mjcf_sha256": digest}
