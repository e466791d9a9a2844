"""Inverse kinematics on plain MuJoCo, for checks and scripted motions outside the batched step
(reachability of contact points, scripted grasps); one world, NumPy."""

from __future__ import annotations

import mujoco
import numpy as np


def _rotation_error(target_quat: np.ndarray, xmat: np.ndarray) -> np.ndarray:
    """Rotation vector (world frame, (3,)) that turns the frame ``xmat`` (9,) into ``target_quat``."""
    current, inverse, delta, vec = np.zeros(4), np.zeros(4), np.zeros(4), np.zeros(3)
    mujoco.mju_mat2Quat(current, xmat)
    mujoco.mju_negQuat(inverse, current)
    mujoco.mju_mulQuat(delta, target_quat, inverse)
    mujoco.mju_quat2Vel(vec, delta, 1.0)
    return vec


def site_ik(mjm: mujoco.MjModel, data: mujoco.MjData, site: int, joints: list[int], target: np.ndarray,
            iters: int = 300, damping: float = 1e-4, target_quat: np.ndarray | None = None,
            rot_weight: float = 0.1, rot_axes: np.ndarray | None = None) -> float:
    """Move ``site`` towards ``target`` (world frame, (3,)) by damped least squares over the hinge
    or slide ``joints`` (MuJoCo joint ids), within their limits, starting from ``data.qpos``,
    which is left at the solution; with ``target_quat`` (wxyz) also turn the site's frame towards
    it (rotation error weighted by ``rot_weight`` m/rad against position), about the world axes
    ``rot_axes`` ((k, 3) unit rows) only when given, freely about the others. Returns the
    distance (m) left between site and target."""
    qadr, dadr = mjm.jnt_qposadr[joints], mjm.jnt_dofadr[joints]
    lo, hi = mjm.jnt_range[joints].T
    jac = np.zeros((3, mjm.nv))
    jacr = np.zeros((3, mjm.nv))
    target = np.asarray(target, dtype=np.float64)
    axes = np.eye(3) if rot_axes is None else np.atleast_2d(np.asarray(rot_axes, dtype=np.float64))
    rows = 3 if target_quat is None else 3 + len(axes)
    for _ in range(iters):
        mujoco.mj_kinematics(mjm, data)
        mujoco.mj_comPos(mjm, data)
        mujoco.mj_jacSite(mjm, data, jac, jacr, site)
        j, err = jac[:, dadr], target - data.site_xpos[site]
        if target_quat is not None:
            j = np.vstack([j, rot_weight * axes @ jacr[:, dadr]])
            err = np.concatenate([err, rot_weight * axes @ _rotation_error(target_quat, data.site_xmat[site])])
        step = j.T @ np.linalg.solve(j @ j.T + damping * np.eye(rows), err)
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


def gravity_held_targets(mjm: mujoco.MjModel, data: mujoco.MjData, joints: list[int], actuators: list[int],
                         site_loads: list[tuple[int, np.ndarray]] = (), links: bool = True) -> np.ndarray:
    """Targets for the position ``actuators`` of ``joints`` (MuJoCo ids, same order) that hold the
    joints at rest where ``data.qpos`` has them: q + tau / kp, since a soft PD sags by tau / kp
    under a load tau; tau = tau_gravity - J^T f over the ``site_loads`` (site id, world force (3,)
    acting on the robot there, e.g. the weight of a held object). ``links=False`` leaves the
    links' own weight out of tau, for joints whose controller feeds it forward. Zeroes
    ``data.qvel`` and runs ``mj_forward``."""
    data.qvel[:] = 0.0
    mujoco.mj_forward(mjm, data)
    tau = data.qfrc_bias.copy() if links else np.zeros(mjm.nv)
    jac = np.zeros((3, mjm.nv))
    for site, force in site_loads:
        mujoco.mj_jacSite(mjm, data, jac, None, site)
        tau -= jac.T @ np.asarray(force, float)
    kp = mjm.actuator_gainprm[actuators, 0]
    return data.qpos[mjm.jnt_qposadr[joints]] + tau[mjm.jnt_dofadr[joints]] / kp
