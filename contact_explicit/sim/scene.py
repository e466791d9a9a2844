"""Scene composition: robot MJCF + terrain + contact sensors, compiled with MuJoCo's MjSpec."""

from __future__ import annotations

import re
from dataclasses import dataclass, field

import mujoco
import torch

from contact_explicit.robots.robot_cfg import INTEGRATORS, RobotCfg, apply_actuator_gains, load_robot_cfg
from contact_explicit.sim.objects import OBJECT_SUPPORT_SENSOR, ObjectCfg, TableCfg, add_object, add_table
from contact_explicit.utils.config import ConfigError


@dataclass
class BoxCfg:
    """A static box on the ground (a block, step or stepping stone)."""

    pos: list[float]
    """Centre (m), world frame."""
    size: list[float]
    """Half-extents (m)."""


@dataclass
class TerrainCfg:
    """Ground the robot stands on."""

    type: str = "plane"
    """Terrain kind; only ``plane`` is built in."""
    friction: list[float] = field(default_factory=lambda: [1.0, 0.005, 0.0001])
    """Sliding, torsional and rolling friction of the ground."""
    size: float = 0.0
    """Half-extent of the plane (m); 0 is infinite."""
    boxes: list[BoxCfg] = field(default_factory=list)
    """Static boxes placed on the plane (same in every world)."""


class TerrainHeight:
    """Height of the terrain under world xy points: the plane (z = 0) or the top of a box."""

    def __init__(self, cfg: TerrainCfg, device: str):
        boxes = [[b.pos[0], b.pos[1], b.pos[2] + b.size[2], b.size[0], b.size[1]] for b in cfg.boxes]
        self.boxes = torch.tensor(boxes, dtype=torch.float32, device=device).reshape(-1, 5)
        """(num_boxes, 5): centre x, centre y, top z, half-extent x, half-extent y (axis-aligned)."""

    def __call__(self, xy: torch.Tensor) -> torch.Tensor:
        """Terrain height (m) under ``xy`` (..., 2), shape (...)."""
        if self.boxes.shape[0] == 0:
            return torch.zeros(xy.shape[:-1], device=xy.device)
        b = self.boxes
        d = (xy[..., None, :] - b[:, :2]).abs()                                  # (..., B, 2)
        inside = (d[..., 0] <= b[:, 3]) & (d[..., 1] <= b[:, 4])                  # (..., B)
        return torch.where(inside, b[:, 2], torch.zeros_like(b[:, 2])).amax(dim=-1).clamp(min=0.0)


@dataclass
class ContactSensorCfg:
    """Contact sensors on robot bodies or geoms: one sensor per matching name.

    Contacts with the robot itself are excluded by construction (robot geoms never collide with
    each other), so a sensor reports contact with the world, objects and terrain.
    """

    bodies: str | None = None
    """Regular expression over robot body names (whole-body contact)."""
    geoms: str | None = None
    """Regular expression over geom names (used when ``bodies`` is None)."""
    force: bool = False
    """Also record the net contact force (world frame: MuJoCo's netforce reduction)."""


@dataclass
class SceneCfg:
    """What goes into the compiled model besides physics options."""

    robot: str = "go2"
    """Robot name (``cfg/robots/<robot>.yaml``) or path to a robot YAML file."""
    terrain: TerrainCfg = field(default_factory=TerrainCfg)
    """The ground."""
    contact_sensors: dict[str, ContactSensorCfg] = field(default_factory=dict)
    """Extra named contact sensors (the end-effectors always get one, named ``end_effectors``)."""
    table: TableCfg | None = None
    """A static table, for manipulation."""
    objects: dict[str, ObjectCfg] = field(default_factory=dict)
    """Free rigid objects by name (body, free joint and geom all take the name)."""
    ee_contact_with: str | None = None
    """Object whose contacts the end-effector sensors count (a manipulation task's contact goals are
    on the object: a hand on the table is not holding it); None counts anything but the robot."""

    def __post_init__(self) -> None:
        if self.ee_contact_with is not None and self.ee_contact_with not in self.objects:
            raise ConfigError(f"scene.ee_contact_with: unknown object '{self.ee_contact_with}'; "
                              f"scene objects: {', '.join(self.objects) or '(none)'}")
        for name, obj in self.objects.items():
            if not obj.on_table:
                continue
            if self.table is None:
                raise ConfigError(f"scene.objects.{name}.on_table is true but the scene has no table (set scene.table)")
            # Resting upright on the top, whatever the shape: a new shape needs no new height.
            obj.pos = [obj.pos[0], obj.pos[1], self.table.top + obj.half_height]


#: Name of the contact sensor group every scene gets for the robot's end-effectors.
EE_SENSOR = "end_effectors"

# MuJoCo gives a contact the friction of its higher-priority geom (the larger of the two only on a
# tie), so without priorities a foot with friction 0.4 on a floor of 1.0 slides at 1.0 and
# randomising foot friction below the floor's does nothing. Priorities make each configured
# friction the one that acts: the end-effector's on the ground, the object's in the hands, the
# table's under the object (and under the hands).
PRIORITY_END_EFFECTOR = 1
PRIORITY_OBJECT = 2
PRIORITY_TABLE = 3


@dataclass
class SensorGroup:
    """Addresses of one named contact-sensor group in ``sensordata``."""

    names: list[str]
    """Matched body or geom names, one per sensor."""
    found_adr: list[int]
    """sensordata index of each sensor's contact count."""
    force_adr: list[int] | None
    """sensordata index of each sensor's force triple, if recorded."""


@dataclass
class Scene:
    """A compiled scene and the names the framework needs to look up in it."""

    model: mujoco.MjModel
    robot: RobotCfg
    sensors: dict[str, SensorGroup]


def _add_contact_sensor(spec: mujoco.MjSpec, name: str, objtype, objname: str, force: bool,
                        partner: str | None = None) -> None:
    """Contact sensor on ``objname``; with ``partner`` (a body) only contacts with that body count."""
    found, forcebit = 1 << int(mujoco.mjtConDataField.mjCONDATA_FOUND), 1 << int(mujoco.mjtConDataField.mjCONDATA_FORCE)
    reduce = 3 if force else 1  # netforce sums all matching contacts; mindist keeps one
    ref = {} if partner is None else {"reftype": mujoco.mjtObj.mjOBJ_BODY, "refname": partner}
    spec.add_sensor(
        name=name,
        type=mujoco.mjtSensor.mjSENS_CONTACT,
        objtype=objtype,
        objname=objname,
        intprm=[found | (forcebit if force else 0), reduce, 1],
        **ref,
    )


def _fix_base(spec: mujoco.MjSpec, robot: RobotCfg) -> None:
    """Weld the base to the world at the spawn pose: drop its free joint."""
    base = spec.body(robot.base_body)
    if base is None:
        raise ConfigError(f"robot '{robot.name}': base_body '{robot.base_body}' is not a body of the MJCF")
    for joint in list(base.joints):
        if joint.type == mujoco.mjtJoint.mjJNT_FREE:
            spec.delete(joint)
    base.pos = robot.init_pos
    base.quat = robot.init_quat


def build_scene(cfg: SceneCfg) -> Scene:
    """Compose robot, terrain and sensors into one MjModel (``MjSpec``) and index its sensors."""
    robot = load_robot_cfg(cfg.robot)
    try:
        spec = mujoco.MjSpec.from_file(str(robot.mjcf_path))
    except Exception as err:  # MuJoCo raises ValueError with the parser's message
        raise ConfigError(f"robot '{robot.name}': MJCF '{robot.mjcf_path}' failed to load: {err}") from None

    apply_actuator_gains(spec, robot)
    spec.option.integrator = INTEGRATORS[robot.integrator]

    if cfg.terrain.type != "plane":
        raise ConfigError(f"scene.terrain.type: unknown terrain '{cfg.terrain.type}'; valid: plane")
    spec.worldbody.add_geom(
        name="terrain",
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[cfg.terrain.size, cfg.terrain.size, 0.05],
        friction=cfg.terrain.friction,
        contype=1,
        conaffinity=1,
        rgba=[0.35, 0.4, 0.45, 1.0],
    )
    if robot.fixed_base:
        _fix_base(spec, robot)
    if cfg.table is not None:
        add_table(spec, cfg.table, PRIORITY_TABLE)
    for name, obj in cfg.objects.items():
        add_object(spec, name, obj, PRIORITY_OBJECT)
    for i, box in enumerate(cfg.terrain.boxes):
        if len(box.pos) != 3 or len(box.size) != 3 or min(box.size) <= 0:
            raise ConfigError(f"scene.terrain.boxes[{i}]: pos needs 3 values and size 3 positive half-extents, "
                              f"got pos={box.pos} size={box.size}")
        spec.worldbody.add_geom(name=f"terrain_box{i}", type=mujoco.mjtGeom.mjGEOM_BOX, pos=box.pos, size=box.size,
                                friction=cfg.terrain.friction, contype=1, conaffinity=1, rgba=[0.5, 0.45, 0.4, 1.0])
    spec.worldbody.add_light(pos=[0, 0, 3], dir=[0, 0, -1], type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL)

    groups: dict[str, tuple[list[str], bool]] = {}
    geom_names = [g.name for g in spec.geoms if g.name]
    for ee in robot.end_effectors:
        if ee.geom not in geom_names:
            raise ConfigError(f"robot '{robot.name}': end-effector '{ee.name}' names geom '{ee.geom}', "
                              f"which the MJCF lacks")
        spec.geom(ee.geom).priority = PRIORITY_END_EFFECTOR
        _add_contact_sensor(spec, f"{EE_SENSOR}/{ee.name}", mujoco.mjtObj.mjOBJ_GEOM, ee.geom, force=True,
                            partner=cfg.ee_contact_with)
    groups[EE_SENSOR] = ([ee.name for ee in robot.end_effectors], True)
    for name in cfg.objects:   # the object's geom against every world geom (table, terrain, boxes)
        _add_contact_sensor(spec, f"{OBJECT_SUPPORT_SENSOR}/{name}", mujoco.mjtObj.mjOBJ_GEOM, name, force=False,
                            partner="world")
    if cfg.objects:
        groups[OBJECT_SUPPORT_SENSOR] = (list(cfg.objects), False)

    body_names = [b.name for b in spec.bodies if b.name and b.name != "world"]
    for group, sensor in cfg.contact_sensors.items():
        pattern, pool, objtype = (
            (sensor.bodies, body_names, mujoco.mjtObj.mjOBJ_BODY) if sensor.bodies is not None
            else (sensor.geoms, geom_names, mujoco.mjtObj.mjOBJ_GEOM))
        if pattern is None:
            raise ConfigError(f"scene.contact_sensors.{group}: give 'bodies' or 'geoms'")
        matched = [n for n in pool if re.fullmatch(pattern, n)]
        if not matched:
            raise ConfigError(f"scene.contact_sensors.{group}: pattern '{pattern}' matches no name; "
                              f"valid: {', '.join(pool)}")
        for name in matched:
            _add_contact_sensor(spec, f"{group}/{name}", objtype, name, sensor.force)
        groups[group] = (matched, sensor.force)

    try:
        model = spec.compile()
    except Exception as err:
        raise ConfigError(f"scene for robot '{robot.name}' failed to compile: {err}") from None

    sensors = {}
    for group, (names, force) in groups.items():
        adr = [int(model.sensor_adr[model.sensor(f"{group}/{n}").id]) for n in names]
        sensors[group] = SensorGroup(names, adr, [a + 1 for a in adr] if force else None)
    return Scene(model=model, robot=robot, sensors=sensors)
