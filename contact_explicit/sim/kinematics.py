"""Inverse kinematics on plain MuJoCo, for checks and scripted motions outside the batched step
(reachability of contact points, scripted grasps); one world, NumPy."""

from __future__ import annotations

import mujoco
import numpy as np


def site_ik(mjm: mujoco.MjModel, data: mujoco.MjData, site: int, joints: list[int], target: np.ndarray,
            iters: int = 300, damping: float = 1e-4) -> float:
    """Move ``site`` towards ``target`` (world frame, (3,)) by damped least squares over the hinge
    or slide ``joints`` (MuJoCo joint ids), within their limits, starting from ``data.qpos``,
    which is left at the solution. Returns the distance (m) left between site and target."""
    qadr, dadr = mjm.jnt_qposadr[joints], mjm.jnt_dofadr[joints]
    lo, hi = mjm.jnt_range[joints].T
    jac = np.zeros((3, mjm.nv))
    target = np.asarray(target, dtype=np.float64)
    for _ in range(iters):
        mujoco.mj_kinematics(mjm, data)
        mujoco.mj_comPos(mjm, data)
        mujoco.mj_jacSite(mjm, data, jac, None, site)
        j = jac[:, dadr]
        step = j.T @ np.linalg.solve(j @ j.T + damping * np.eye(3), target - data.site_xpos[site])
        # Half steps: full Gauss-Newton steps overshoot near the joint limits.
        data.qpos[qadr] = np.clip(data.qpos[qadr] + 0.5 * step, lo, hi)
    mujoco.mj_kinematics(mjm, data)
    return float(np.linalg.norm(target - data.site_xpos[site]))


def chain_joints(mjm: mujoco.MjModel, site: int, among: list[int] | None = None) -> list[int]:
    """Joint ids (root first) between the world and ``site``'s body, optionally only those in
    ``among`` (e.g. the joints an action term drives): the joints that can move the site."""
    joints, body = [], int(mjm.site_bodyid[site])
    while body > 0:
        start, count = int(mjm.body_jntadr[body]), int(mjm.body_jntnum[body])
        joints[:0] = range(start, start + count)
        body = int(mjm.body_parentid[body])
    keep = set(joints) if among is None else set(among)
    return [j for j in joints if j in keep]
