"""Simulation backend: scene composition (MjSpec), batched mujoco-warp worlds, robot views."""

from contact_explicit.sim.articulation import Articulation
from contact_explicit.sim.scene import ContactSensorCfg, Scene, SceneCfg, TerrainCfg, build_scene
from contact_explicit.sim.simulation import SimCfg, Simulation, resolve_device
