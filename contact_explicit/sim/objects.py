"""Manipulated objects: configuration, MJCF bodies, surface geometry (trimesh) and batched views.

An object is a free rigid body of one primitive shape. Its geometry also exists as a trimesh
mesh in the object frame, from which contact locations are computed: a ray from a point inside
the object along a direction meets the surface, and the contact location is that point moved
``offset`` along the surface normal. The same code serves every shape, and a mesh object only
needs its trimesh.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import mujoco
import numpy as np
import torch
import trimesh

from contact_explicit.utils.batched import masked_assign_
from contact_explicit.utils.config import ConfigError

#: Number of size values each shape takes, and their meaning.
SHAPES = {
    "cuboid": (3, "full extents x, y, z (m)"),
    "cylinder": (2, "radius and height (m), axis along z"),
    "sphere": (1, "radius (m)"),
}

#: Name of the contact sensor group (``sim.scene.build_scene``) that tells, per free object,
#: whether it touches the world (table, terrain): an object held in the air touches only the robot.
OBJECT_SUPPORT_SENSOR = "object_support"


@dataclass
class ObjectCfg:
    """A free rigid object resting in the scene."""

    shape: str = "cuboid"
    """Primitive shape: cuboid, cylinder or sphere."""
    size: list[float] = field(default_factory=lambda: [0.2, 0.2, 0.23])
    """Shape dimensions: cuboid full extents; cylinder radius, height; sphere radius (m)."""
    mass: float = 0.6
    """Mass (kg)."""
    friction: list[float] = field(default_factory=lambda: [2.0, 0.005, 0.0001])
    """Sliding, torsional and rolling friction."""
    pos: list[float] = field(default_factory=lambda: [0.4, 0.0, 0.9])
    """Rest position of the object's centre, world frame (m); with ``on_table`` its height is derived."""
    on_table: bool = False
    """Rest upright on the scene's table: the centre's height becomes table top + half height."""
    rgba: list[float] = field(default_factory=lambda: [0.85, 0.45, 0.15, 1.0])
    """Colour."""

    def __post_init__(self) -> None:
        if self.shape not in SHAPES:
            raise ConfigError(f"unknown object shape '{self.shape}'; valid: {', '.join(SHAPES)}")
        n, meaning = SHAPES[self.shape]
        if len(self.size) != n or any(not isinstance(v, (int, float)) or v <= 0 for v in self.size):
            raise ConfigError(f"object shape '{self.shape}' needs size = {n} positive values ({meaning}), got {self.size}")
        if self.mass <= 0:
            raise ConfigError(f"object mass must be positive, got {self.mass}")
        if len(self.pos) != 3:
            raise ConfigError(f"object pos needs 3 values, got {self.pos}")

    @property
    def half_extents(self) -> list[float]:
        """Half-sizes of the object's bounding box in its own frame (m)."""
        if self.shape == "cuboid":
            return [v / 2 for v in self.size]
        if self.shape == "cylinder":
            return [self.size[0], self.size[0], self.size[1] / 2]
        return [self.size[0]] * 3

    @property
    def yaw_symmetry(self) -> float:
        """Smallest turn about the vertical that maps the upright shape onto itself (rad); 0 when
        any turn does (cylinder, sphere)."""
        if self.shape == "cuboid":
            return math.pi / 2 if self.size[0] == self.size[1] else math.pi
        return 0.0

    @property
    def half_height(self) -> float:
        """Distance from the centre to the bottom when resting upright (m)."""
        return self.half_extents[2]


@dataclass
class TableCfg:
    """A static table (a box) the object rests on."""

    pos: list[float] = field(default_factory=lambda: [0.45, 0.0, 0.39])
    """Centre of the table box, world frame (m)."""
    size: list[float] = field(default_factory=lambda: [0.25, 0.4, 0.39])
    """Half-extents (m)."""
    friction: list[float] = field(default_factory=lambda: [0.8, 0.005, 0.0001])
    """Friction of the table top."""

    @property
    def top(self) -> float:
        """Height of the table top (m)."""
        return self.pos[2] + self.size[2]


def add_object(spec: mujoco.MjSpec, name: str, cfg: ObjectCfg, priority: int = 0) -> None:
    """Add ``cfg`` to ``spec`` as body ``name`` with free joint ``name`` and geom ``name``."""
    body = spec.worldbody.add_body(name=name, pos=cfg.pos)
    body.add_freejoint(name=name)
    if cfg.shape == "cuboid":
        kind, size = mujoco.mjtGeom.mjGEOM_BOX, [s / 2 for s in cfg.size]
    elif cfg.shape == "cylinder":
        kind, size = mujoco.mjtGeom.mjGEOM_CYLINDER, [cfg.size[0], cfg.size[1] / 2, 0.0]
    else:
        kind, size = mujoco.mjtGeom.mjGEOM_SPHERE, [cfg.size[0], 0.0, 0.0]
    # contype/conaffinity 1/1: collides with the world and with the robot (robot geoms are 1/0).
    body.add_geom(name=name, type=kind, size=size, mass=cfg.mass, friction=cfg.friction, contype=1, conaffinity=1,
                  condim=4, rgba=cfg.rgba, priority=priority)


def add_table(spec: mujoco.MjSpec, cfg: TableCfg, priority: int = 0) -> None:
    spec.worldbody.add_geom(name="table", type=mujoco.mjtGeom.mjGEOM_BOX, pos=cfg.pos, size=cfg.size,
                            friction=cfg.friction, contype=1, conaffinity=1, rgba=[0.55, 0.4, 0.3, 1.0],
                            priority=priority)


# Geometry ---------------------------------------------------------------------------------


def object_mesh(cfg: ObjectCfg) -> trimesh.Trimesh:
    """The object's surface as a mesh in its own frame (centre at the origin)."""
    if cfg.shape == "cuboid":
        return trimesh.creation.box(extents=cfg.size)
    if cfg.shape == "cylinder":
        return trimesh.creation.cylinder(radius=cfg.size[0], height=cfg.size[1], sections=64)
    return trimesh.creation.icosphere(subdivisions=4, radius=cfg.size[0])


def ray_surface(mesh: trimesh.Trimesh, origins: np.ndarray, directions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """First surface hit of rays (origins, directions: (n, 3)) and the face normals there, (n, 3) each.

    Moller-Trumbore over all triangles (meshes here are small; this runs once at start-up, and
    it avoids trimesh's optional rtree dependency).
    """
    tri = mesh.triangles                                   # (T, 3, 3)
    d = directions / np.linalg.norm(directions, axis=1, keepdims=True)
    e1, e2 = tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]  # (T, 3)
    p = np.cross(d[:, None, :], e2[None])                   # (n, T, 3)
    det = np.einsum("ntk,tk->nt", p, e1)
    ok = np.abs(det) > 1e-12
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    s = origins[:, None, :] - tri[None, :, 0]
    u = np.einsum("ntk,ntk->nt", s, p) * inv
    q = np.cross(s, e1[None])
    v = np.einsum("nk,ntk->nt", d, q) * inv
    t = np.einsum("tk,ntk->nt", e2, q) * inv
    hit = ok & (u >= -1e-9) & (v >= -1e-9) & (u + v <= 1 + 1e-9) & (t > 1e-9)
    t = np.where(hit, t, np.inf)
    first = t.argmin(axis=1)
    if not np.isfinite(t[np.arange(len(d)), first]).all():
        raise ValueError("a ray from inside the object did not meet its surface")
    points = origins + d * t[np.arange(len(d)), first][:, None]
    return points, mesh.face_normals[first]


def contact_locations(cfg: ObjectCfg, origins: np.ndarray, directions: np.ndarray,
                      offset: float | np.ndarray) -> np.ndarray:
    """Contact locations in the object frame, ``offset`` (one, or one per ray) outside the surface
    along its normal, (n, 3)."""
    points, normals = ray_surface(object_mesh(cfg), np.asarray(origins, float), np.asarray(directions, float))
    return points + np.asarray(offset, float).reshape(-1, 1) * normals


# Batched view -----------------------------------------------------------------------------


class RigidObject:
    """Batched state views of one free object, shapes ``(num_envs, ...)``."""

    def __init__(self, name: str, cfg: ObjectCfg, sim):
        mjm = sim.mj_model
        self.name, self.cfg, self.sim = name, cfg, sim
        jid = mujoco.mj_name2id(mjm, mujoco.mjtObj.mjOBJ_JOINT, name)
        self._q = int(mjm.jnt_qposadr[jid])
        self._v = int(mjm.jnt_dofadr[jid])
        self.geom_id = mujoco.mj_name2id(mjm, mujoco.mjtObj.mjOBJ_GEOM, name)
        sid = mujoco.mj_name2id(mjm, mujoco.mjtObj.mjOBJ_SENSOR, f"{OBJECT_SUPPORT_SENSOR}/{name}")
        self._support_adr = int(mjm.sensor_adr[sid])
        self.default_pos = torch.tensor(cfg.pos, dtype=torch.float32, device=sim.device)
        self.default_quat = torch.tensor([1.0, 0.0, 0.0, 0.0], device=sim.device)
        self.size_padded = torch.tensor((list(cfg.size) + [0.0, 0.0])[:3], dtype=torch.float32, device=sim.device)
        """The shape's size values padded with zeros to 3, (3,)."""

    @property
    def pos_w(self) -> torch.Tensor:
        """Centre position, (num_envs, 3)."""
        return self.sim.qpos[:, self._q:self._q + 3]

    @property
    def quat_w(self) -> torch.Tensor:
        """Orientation (w, x, y, z), (num_envs, 4)."""
        return self.sim.qpos[:, self._q + 3:self._q + 7]

    @property
    def lin_vel_w(self) -> torch.Tensor:
        """Linear velocity, world frame, (num_envs, 3)."""
        return self.sim.qvel[:, self._v:self._v + 3]

    @property
    def ang_vel_b(self) -> torch.Tensor:
        """Angular velocity, object frame, (num_envs, 3)."""
        return self.sim.qvel[:, self._v + 3:self._v + 6]

    @property
    def supported(self) -> torch.Tensor:
        """Whether the object touches the world (table, terrain) rather than only the robot or
        nothing, (num_envs,) bool; False while it is held in the air."""
        return self.sim.sensordata[:, self._support_adr] > 0

    def write_state(self, mask: torch.Tensor, pos: torch.Tensor, quat: torch.Tensor) -> None:
        """Place the object at rest at (pos, quat) where ``mask`` (num_envs,) is set."""
        m = mask[:, None]
        q, v = self._q, self._v
        masked_assign_(self.sim.qpos[:, q:q + 3], m, pos)
        masked_assign_(self.sim.qpos[:, q + 3:q + 7], m, quat)
        masked_assign_(self.sim.qvel[:, v:v + 6], m, 0.0)
