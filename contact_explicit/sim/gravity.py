"""Gravity torques of a robot's joints, batched over worlds: what a controller feeds forward to
hold its links up (PD plus gravity compensation)."""

from __future__ import annotations

import mujoco
import torch

from contact_explicit.sim.simulation import Simulation
from contact_explicit.utils.config import ConfigError


def _hinge_mask(mjm: mujoco.MjModel, joints: list[int], what: str) -> torch.Tensor:
    """Whether each of ``joints`` is a hinge (True) or a slide (False), (num_joints,) bool; any
    other kind raises :class:`ConfigError` naming ``what`` needs them."""
    kinds = {int(mujoco.mjtJoint.mjJNT_HINGE): True, int(mujoco.mjtJoint.mjJNT_SLIDE): False}
    bad = [mjm.joint(j).name for j in joints if int(mjm.jnt_type[j]) not in kinds]
    if bad:
        raise ConfigError(f"{what} need hinge or slide joints; not: {', '.join(bad)}")
    return torch.tensor([kinds[int(mjm.jnt_type[j])] for j in joints])


def _beyond(mjm: mujoco.MjModel, joints: list[int], bodies: list[int]) -> torch.Tensor:
    """Whether each of ``bodies`` lies beyond each of ``joints``: is the joint's own body or a
    descendant of it, (num_joints, num_bodies) bool."""
    beyond = torch.zeros(len(joints), len(bodies), dtype=torch.bool)
    for row, j in enumerate(joints):
        root = int(mjm.jnt_bodyid[j])
        for col, b in enumerate(bodies):
            a = int(b)
            while a > root:
                a = int(mjm.body_parentid[a])
            beyond[row, col] = a == root
    return beyond


def _body_masses(sim: Simulation) -> torch.Tensor:
    """Body masses, (num_envs or 1, nbody): a view of the batched field when randomised."""
    masses = sim.model_fields.get("body_mass")
    if masses is not None:
        return masses
    return torch.tensor(sim.mj_model.body_mass, dtype=torch.float32, device=sim.device)[None]


class GravityTorque:
    """The torque (or force, for a slide joint) each of ``joints`` needs to hold the bodies beyond
    it against gravity: the gravity part of MuJoCo's ``qfrc_bias`` on those joints, i.e. its value
    at rest. Computed from the worlds' current centres of mass, joint anchors and axes (the last
    kinematics pass) and each world's body masses (randomised ones included).

    Objects the robot touches are not its bodies: their weight is not in it.
    """

    def __init__(self, sim: Simulation, joints: list[int]):
        """``joints``: MuJoCo joint ids, hinge or slide."""
        mjm = sim.mj_model
        hinge = _hinge_mask(mjm, joints, "gravity torques")
        self.sim = sim
        beyond = _beyond(mjm, joints, list(range(mjm.nbody)))
        used = beyond.any(dim=0).nonzero().squeeze(1)
        device = sim.device
        self._joints = torch.tensor(joints, dtype=torch.long, device=device)
        self._bodies = used.to(device)
        self._beyond = beyond[:, used].float().to(device)                 # (num_joints, num_bodies)
        self._hinge = hinge.to(device)[None, :, None, None]
        self._lift = -torch.tensor(mjm.opt.gravity, dtype=torch.float32, device=device)   # (3,) per kg
        self._mass = _body_masses(sim)
        """Body masses, (num_envs or 1, nbody): a view of the batched field when randomised."""

    def __call__(self) -> torch.Tensor:
        """Holding torques, (num_envs, num_joints)."""
        sim = self.sim
        com = sim.xipos[:, self._bodies]                                   # (num_envs, num_bodies, 3)
        force = self._mass[:, self._bodies, None] * self._lift             # (num_envs or 1, num_bodies, 3)
        anchor = sim.xanchor[:, self._joints, None]                        # (num_envs, num_joints, 1, 3)
        axis = sim.xaxis[:, self._joints, None]
        moment = torch.linalg.cross(com[:, None] - anchor, force[:, None])        # (num_envs, num_joints, num_bodies, 3)
        per_body = torch.where(self._hinge, moment, force[:, None]) * axis
        return (per_body.sum(dim=-1) * self._beyond).sum(dim=-1)


class PayloadTorque:
    """The torque (or force) each of ``joints`` needs to hold up a carried object's weight, shared
    equally among the end-effectors that hold it: the object's weight m g, split n ways, taken as
    an upward force at each holding end-effector's site, through the joints it lies beyond,
    tau_j = sum_e axis_j . ((p_e - anchor_j) x F_e) (hinge) or axis_j . F_e (slide), i.e. J_e^T F_e.
    What an arm controller that knows its load feeds forward; :class:`GravityTorque` leaves it out.
    """

    def __init__(self, sim: Simulation, joints: list[int], ee_sites: list[int], object_body: int):
        """``joints``: MuJoCo joint ids, hinge or slide; ``ee_sites``: MuJoCo site ids of the
        end-effectors; ``object_body``: the carried object's MuJoCo body id."""
        mjm = sim.mj_model
        hinge = _hinge_mask(mjm, joints, "payload torques")
        self.sim = sim
        # Whether each end-effector's site lies beyond each joint (on a body of its subtree).
        beyond = _beyond(mjm, joints, [int(mjm.site_bodyid[s]) for s in ee_sites]).float()
        device = sim.device
        self._joints = torch.tensor(joints, dtype=torch.long, device=device)
        self._sites = torch.tensor(ee_sites, dtype=torch.long, device=device)
        self._beyond = beyond.to(device)                                   # (num_joints, num_ee)
        self._hinge = hinge.to(device)[None, :, None, None]
        self._lift = -torch.tensor(mjm.opt.gravity, dtype=torch.float32, device=device)   # (3,) per kg
        self._body = object_body
        self._mass = _body_masses(sim)
        """Body masses, (num_envs or 1, nbody): a view of the batched field when randomised."""

    def __call__(self, holding: torch.Tensor) -> torch.Tensor:
        """Holding torques, (num_envs, num_joints), for ``holding`` (num_envs, num_ee) bool: the
        end-effectors that share the weight (none: no torque)."""
        sim = self.sim
        share = holding.float() / holding.sum(dim=1, keepdim=True).clamp_min(1)      # (num_envs, num_ee)
        force = (self._mass[:, self._body, None] * share)[..., None] * self._lift     # (num_envs, num_ee, 3)
        site = sim.site_xpos[:, self._sites]                                          # (num_envs, num_ee, 3)
        anchor = sim.xanchor[:, self._joints, None]                                   # (num_envs, num_joints, 1, 3)
        axis = sim.xaxis[:, self._joints, None]
        moment = torch.linalg.cross(site[:, None] - anchor, force[:, None].expand_as(site[:, None] - anchor))
        per_ee = torch.where(self._hinge, moment, force[:, None]) * axis            # (num_envs, num_joints, num_ee, 3)
        return (per_ee.sum(dim=-1) * self._beyond).sum(dim=-1)
