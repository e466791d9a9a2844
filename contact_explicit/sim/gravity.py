"""Gravity torques of a robot's joints, batched over worlds: what a controller feeds forward to
hold its links up (PD plus gravity compensation)."""

from __future__ import annotations

import mujoco
import torch

from contact_explicit.sim.simulation import Simulation
from contact_explicit.utils.config import ConfigError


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
        kinds = {int(mujoco.mjtJoint.mjJNT_HINGE): True, int(mujoco.mjtJoint.mjJNT_SLIDE): False}
        bad = [mjm.joint(j).name for j in joints if int(mjm.jnt_type[j]) not in kinds]
        if bad:
            raise ConfigError(f"gravity torques need hinge or slide joints; not: {', '.join(bad)}")
        self.sim = sim
        # Bodies beyond each joint: its own body and every descendant of it.
        beyond = torch.zeros(len(joints), mjm.nbody, dtype=torch.bool)
        for row, j in enumerate(joints):
            root = int(mjm.jnt_bodyid[j])
            for b in range(mjm.nbody):
                a = b
                while a > root:
                    a = int(mjm.body_parentid[a])
                beyond[row, b] = a == root
        used = beyond.any(dim=0).nonzero().squeeze(1)
        device = sim.device
        self._joints = torch.tensor(joints, dtype=torch.long, device=device)
        self._bodies = used.to(device)
        self._beyond = beyond[:, used].float().to(device)                 # (num_joints, num_bodies)
        self._hinge = torch.tensor([kinds[int(mjm.jnt_type[j])] for j in joints], device=device)[None, :, None, None]
        self._lift = -torch.tensor(mjm.opt.gravity, dtype=torch.float32, device=device)   # (3,) per kg
        masses = sim.model_fields.get("body_mass")
        self._mass = masses if masses is not None else torch.tensor(mjm.body_mass, dtype=torch.float32, device=device)[None]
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
