"""Observation terms: pure functions of the env returning ``(num_envs, dim)`` tensors."""

from __future__ import annotations

from typing import TYPE_CHECKING

import torch

if TYPE_CHECKING:
    from contact_explicit.envs import ManagerBasedRlEnv


def base_lin_vel(env: "ManagerBasedRlEnv") -> torch.Tensor:
    """Base linear velocity in the base frame, (num_envs, 3). Privileged on hardware without estimation."""
    return env.robot.root_lin_vel_b


def base_ang_vel(env: "ManagerBasedRlEnv") -> torch.Tensor:
    """Base angular velocity in the base frame (IMU gyro), (num_envs, 3)."""
    return env.robot.root_ang_vel_b


def projected_gravity(env: "ManagerBasedRlEnv") -> torch.Tensor:
    """Gravity direction in the base frame, (num_envs, 3)."""
    return env.robot.projected_gravity_b


def base_height(env: "ManagerBasedRlEnv") -> torch.Tensor:
    """Base height above the world origin plane, (num_envs, 1)."""
    return env.robot.root_pos_w[:, 2:3]


def joint_pos_rel(env: "ManagerBasedRlEnv", joints: str = ".*") -> torch.Tensor:
    """Positions of the joints matching ``joints`` relative to the default pose, (num_envs, num_selected)."""
    idx = env.robot.joint_index(joints)
    return env.robot.joint_pos[:, idx] - env.robot.default_joint_pos[idx]


def joint_vel(env: "ManagerBasedRlEnv", joints: str = ".*") -> torch.Tensor:
    """Velocities of the joints matching ``joints``, (num_envs, num_selected)."""
    return env.robot.joint_vel[:, env.robot.joint_index(joints)]


def last_action(env: "ManagerBasedRlEnv") -> torch.Tensor:
    """The raw action of the previous step, (num_envs, num_actions)."""
    return env.action_manager.action


def generated_commands(env: "ManagerBasedRlEnv", command_name: str) -> torch.Tensor:
    """A command term's command, flattened to (num_envs, dim)."""
    return env.command_manager.get(command_name).command.flatten(1)


def ee_contact(env: "ManagerBasedRlEnv") -> torch.Tensor:
    """Measured end-effector contact states as 0/1, (num_envs, num_ee). Privileged (critic)."""
    return env.robot.ee_contact.float()


def ee_friction(env: "ManagerBasedRlEnv") -> torch.Tensor:
    """Sliding friction of each end-effector geom, (num_envs, num_ee). Privileged (critic)."""
    return env.sim.model_fields["geom_friction"][:, env.robot.ee_geom_index, 0]
