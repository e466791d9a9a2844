"""Manipulation terms: object state in the robot frame, object-pose goals and rewards.

Object-pose goals come from a :class:`~contact_explicit.mdp.commands.BimanualObjectCommand`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import torch

from contact_explicit.mdp.commands.bimanual import BimanualObjectCommand
from contact_explicit.utils.math import quat_apply, quat_apply_inverse, quat_conjugate, quat_mul

if TYPE_CHECKING:
    from contact_explicit.envs import ManagerBasedRlEnv


def _pose_cmd(env: "ManagerBasedRlEnv", command_name: str) -> BimanualObjectCommand:
    return env.command_manager.get(command_name, BimanualObjectCommand)


def _object(env: "ManagerBasedRlEnv", object_name: str):
    if object_name not in env.objects:
        raise KeyError(f"unknown object '{object_name}'; scene objects: {', '.join(env.objects) or '(none)'}")
    return env.objects[object_name]


def _to_base(env: "ManagerBasedRlEnv", vec_w: torch.Tensor) -> torch.Tensor:
    return quat_apply_inverse(env.robot.root_quat_w, vec_w)


# Observations --------------------------------------------------------------------------


def object_pos_b(env: "ManagerBasedRlEnv", object_name: str = "object") -> torch.Tensor:
    """Object position relative to the robot base, base frame, (num_envs, 3)."""
    return _to_base(env, _object(env, object_name).pos_w - env.robot.root_pos_w)


def object_quat_b(env: "ManagerBasedRlEnv", object_name: str = "object") -> torch.Tensor:
    """Object orientation relative to the robot base (w, x, y, z), (num_envs, 4)."""
    return quat_mul(quat_conjugate(env.robot.root_quat_w), _object(env, object_name).quat_w)


def object_lin_vel_b(env: "ManagerBasedRlEnv", object_name: str = "object") -> torch.Tensor:
    """Object linear velocity in the base frame, (num_envs, 3)."""
    return _to_base(env, _object(env, object_name).lin_vel_w)


def object_ang_vel_b(env: "ManagerBasedRlEnv", object_name: str = "object") -> torch.Tensor:
    """Object angular velocity in the base frame, (num_envs, 3)."""
    obj = _object(env, object_name)
    return _to_base(env, quat_apply(obj.quat_w, obj.ang_vel_b))


def object_goal_delta(env: "ManagerBasedRlEnv", command_name: str) -> torch.Tensor:
    """Current and next target pose relative to the object: position difference in the base
    frame and orientation difference ``q_obj^-1 q_target``, (num_envs, 14)."""
    cmd = _pose_cmd(env, command_name)
    obj = cmd.object
    inv = quat_conjugate(obj.quat_w)
    parts = []
    for pos, quat in ((cmd.target_pos, cmd.target_quat), (cmd.next_target_pos, cmd.next_target_quat)):
        parts += [_to_base(env, pos - obj.pos_w), quat_mul(inv, quat)]
    return torch.cat(parts, dim=1)


def contact_goal_error_b(env: "ManagerBasedRlEnv", command_name: str) -> torch.Tensor:
    """p_1 minus each end-effector position, base frame, (num_envs, num_ee * 3)."""
    cmd = env.command_manager.get(command_name)
    robot = env.robot
    q = robot.root_quat_w[:, None, :].expand(-1, robot.num_ee, -1)
    return quat_apply_inverse(q, cmd.location - robot.ee_pos_w).flatten(1)


def task_one_hot(env: "ManagerBasedRlEnv", command_name: str) -> torch.Tensor:
    """One-hot task id (repose, reorient), (num_envs, 2): the baseline's task encoding."""
    return _pose_cmd(env, command_name).task_one_hot


def object_size(env: "ManagerBasedRlEnv", object_name: str = "object") -> torch.Tensor:
    """The object's size values padded to 3 (cuboid extents; cylinder radius, height; sphere radius), (num_envs, 3)."""
    return _object(env, object_name).size_padded.expand(env.num_envs, 3)


# Rewards -------------------------------------------------------------------------------


def object_pose_tracking(env: "ManagerBasedRlEnv", command_name: str, c_pos: float, eps_pos: float,
                         c_rot: float, eps_rot: float) -> torch.Tensor:
    """The paper's pose reward: c_pos / (eps_pos + dp) + c_rot / (eps_rot + dtheta)."""
    cmd = _pose_cmd(env, command_name)
    return c_pos / (eps_pos + cmd.pos_error) + c_rot / (eps_rot + cmd.rot_error)


def ee_impact_force(env: "ManagerBasedRlEnv", threshold: float) -> torch.Tensor:
    """Contact force above ``threshold`` (N) on the end-effectors, summed."""
    return (env.robot.ee_contact_force.norm(dim=-1) - threshold).clamp(min=0.0).sum(dim=1)


# Terminations --------------------------------------------------------------------------


def object_dropped(env: "ManagerBasedRlEnv", minimum_height: float, object_name: str = "object") -> torch.Tensor:
    """The object fell below ``minimum_height`` (m), e.g. off the table."""
    return _object(env, object_name).pos_w[:, 2] < minimum_height


def object_tilt(quat_w: torch.Tensor) -> torch.Tensor:
    """Angle between an object's z axis and the world's vertical (rad), (num_envs,) from (num_envs, 4) wxyz."""
    up_z = 1.0 - 2.0 * (quat_w[:, 1] ** 2 + quat_w[:, 2] ** 2)   # z component of R e_z
    return torch.acos(up_z.clamp(-1.0, 1.0))


def object_tipped(env: "ManagerBasedRlEnv", max_tilt: float, max_lift: float = 0.03,
                  object_name: str = "object") -> torch.Tensor:
    """The object lies tipped over near its rest height: its z axis tilted more than ``max_tilt``
    (rad) from the vertical while its centre is less than ``max_lift`` (m) above its rest height.
    A box knocked onto its side cannot be lifted or turned as planned; held in the air at the same
    tilt it is not tipped. Not for spheres (they roll)."""
    obj = _object(env, object_name)
    low = obj.pos_w[:, 2] < obj.default_pos[2] + max_lift
    return low & (object_tilt(obj.quat_w) > max_tilt)
