"""Event terms: ``func(env, env_mask, **params)`` changing state or model fields where the mask is set.

Every write is masked with ``torch.where`` over all environments, so events never need to know
on the host which environments they act on.
"""

from __future__ import annotations

import functools
import re
from typing import TYPE_CHECKING

import torch

from contact_explicit.utils.batched import masked_assign_, sample_uniform
from contact_explicit.utils.config import ConfigError
from contact_explicit.utils.math import offset_pose

if TYPE_CHECKING:
    from contact_explicit.envs import ManagerBasedRlEnv

_POSE_KEYS = ("x", "y", "z", "roll", "pitch", "yaw")


def range_bounds(ranges: dict[str, tuple[float, float]], keys: tuple[str, ...], device: str
                 ) -> tuple[torch.Tensor, torch.Tensor]:
    """Lower and upper bounds (len(keys),) of named ranges (missing keys: 0), built once per
    distinct range set; an unknown key is a ConfigError naming the valid ones."""
    return _bounds(tuple((k, tuple(v)) for k, v in ranges.items()), tuple(keys), device)


@functools.lru_cache(maxsize=256)
def _bounds(items: tuple, keys: tuple[str, ...], device: str) -> tuple[torch.Tensor, torch.Tensor]:
    ranges = dict(items)
    for k in ranges:
        if k not in keys:
            raise ConfigError(f"unknown range key '{k}'; valid: {', '.join(keys)}")
    lo = torch.tensor([float(ranges.get(k, (0.0, 0.0))[0]) for k in keys], device=device)
    hi = torch.tensor([float(ranges.get(k, (0.0, 0.0))[1]) for k in keys], device=device)
    return lo, hi


def _uniform(env, ranges: dict[str, tuple[float, float]], keys=_POSE_KEYS) -> torch.Tensor:
    """(num_envs, len(keys)) samples; a key missing from ``ranges`` samples 0."""
    lo, hi = range_bounds(ranges, keys, env.device)
    return sample_uniform(lo, hi, (env.num_envs, len(keys)), env.device)


def reset_root_state_uniform(env: "ManagerBasedRlEnv", env_mask: torch.Tensor,
                             pose_range: dict[str, tuple[float, float]],
                             velocity_range: dict[str, tuple[float, float]] | None = None) -> None:
    """Base pose = default + uniform offsets (x, y, z, roll, pitch, yaw); velocity uniform."""
    robot = env.robot
    pos, quat = offset_pose(robot.default_root_pos, robot.default_root_quat, _uniform(env, pose_range))
    vel = _uniform(env, velocity_range or {})
    robot.write_root_state(env_mask, pos, quat, vel[:, :3], vel[:, 3:])


def reset_object_pose_uniform(env: "ManagerBasedRlEnv", env_mask: torch.Tensor,
                              pose_range: dict[str, tuple[float, float]], object_name: str = "object",
                              fraction: float = 1.0) -> None:
    """Scene object at rest at its default pose + uniform offsets: x, y, z in the world frame (m),
    roll, pitch, yaw about the default orientation's axes (rad), in a random ``fraction`` of the
    envs reset (the others keep the pose their reset gave; 0: off, no random draw). Commands read
    the object at their reset, which follows the reset events (a reorient plan starts from the
    drawn heading)."""
    if object_name not in env.objects:
        raise ConfigError(f"reset_object_pose_uniform: unknown object '{object_name}'; "
                          f"scene objects: {', '.join(env.objects) or '(none)'}")
    if not 0.0 <= fraction <= 1.0:
        raise ConfigError(f"reset_object_pose_uniform: fraction must be in [0, 1], got {fraction}")
    if fraction == 0.0:
        return
    if fraction < 1.0:
        env_mask = env_mask & (torch.rand(env.num_envs, device=env.device) < fraction)
    obj = env.objects[object_name]
    obj.write_state(env_mask, *offset_pose(obj.default_pos, obj.default_quat, _uniform(env, pose_range)))


def reset_joints_by_scale(env: "ManagerBasedRlEnv", env_mask: torch.Tensor,
                          position_range: tuple[float, float] = (1.0, 1.0),
                          velocity_range: tuple[float, float] = (0.0, 0.0)) -> None:
    """Joint positions = default * U(position_range), clamped to limits; velocities U(velocity_range)."""
    robot = env.robot
    shape = (env.num_envs, robot.num_joints)
    scale = sample_uniform(*position_range, shape, env.device)
    pos = (robot.default_joint_pos * scale).clamp(robot.joint_limits[:, 0], robot.joint_limits[:, 1])
    vel = sample_uniform(*velocity_range, shape, env.device)
    robot.write_joint_state(env_mask, pos, vel)


def reset_joints_by_offset(env: "ManagerBasedRlEnv", env_mask: torch.Tensor,
                           position_range: tuple[float, float], velocity_range: tuple[float, float] = (0.0, 0.0),
                           joints: str = ".*", hold_action: str | None = None) -> None:
    """Positions of the joints matching ``joints`` = default + U(position_range) (rad), clamped to
    their limits, velocities U(velocity_range); the other joints keep their reset state.

    ``hold_action`` names a joint-position action term whose target then starts at the new pose of
    its joints: without it the PD target is still the default pose and the limbs spring back to it
    in the first steps, so the policy would never meet the drawn posture at rest.
    """
    terms = env.action_manager.terms
    if hold_action is not None and hold_action not in terms:
        raise ConfigError(f"reset_joints_by_offset: unknown hold_action '{hold_action}'; action terms: {', '.join(terms)}")
    robot = env.robot
    idx = robot.joint_index(joints)
    default = robot.default_joint_pos[idx]                       # (num_selected,)
    limits = robot.joint_limits[idx]                             # (num_selected, 2)
    shape = (env.num_envs, default.shape[0])
    pos, vel = robot.joint_pos.clone(), robot.joint_vel.clone()  # views of the sim's state
    pos[:, idx] = (default + sample_uniform(*position_range, shape, env.device)).clamp(limits[:, 0], limits[:, 1])
    vel[:, idx] = sample_uniform(*velocity_range, shape, env.device)
    robot.write_joint_state(env_mask, pos, vel)
    if hold_action is not None:
        term = terms[hold_action]
        term.start_at(env_mask, pos[:, robot.joint_index(term.params.joints)])


def push_by_setting_velocity(env: "ManagerBasedRlEnv", env_mask: torch.Tensor,
                             velocity_range: dict[str, tuple[float, float]]) -> None:
    """Add a random base velocity (x, y, z, roll, pitch, yaw keys) where the mask is set."""
    robot = env.robot
    dv = _uniform(env, velocity_range)
    robot.write_root_state(env_mask, robot.root_pos_w.clone(), robot.root_quat_w.clone(),
                           robot.root_lin_vel_w + dv[:, :3], robot.root_ang_vel_b + dv[:, 3:])


def _matching_ids(env, kind: str, pattern: str) -> list[int]:
    """Ids of the model's geoms or bodies (``kind``) whose names fully match ``pattern``."""
    mjm = env.sim.mj_model
    count, lookup = (mjm.ngeom, mjm.geom) if kind == "geom" else (mjm.nbody, mjm.body)
    names = [lookup(i).name for i in range(count)]
    ids = [i for i, n in enumerate(names) if n and re.fullmatch(pattern, n)]
    if not ids:
        raise ConfigError(f"{kind} pattern '{pattern}' matches no {kind}; {kind}s: {', '.join(n for n in names if n)}")
    return ids


def _field(env, name: str) -> tuple[torch.Tensor, torch.Tensor]:
    if name not in env.sim.model_fields:
        raise ConfigError(f"model field '{name}' is not batched; add it to sim.batched_fields "
                          f"(batched: {', '.join(env.sim.model_fields)})")
    return env.sim.model_fields[name], env.sim.default_model_fields[name]


def randomize_friction(env: "ManagerBasedRlEnv", env_mask: torch.Tensor, friction_range: tuple[float, float],
                       geoms: str = ".*") -> None:
    """Sliding friction of the matching geoms ~ U(friction_range), one draw per env and geom."""
    field, _ = _field(env, "geom_friction")
    ids = _matching_ids(env, "geom", geoms)
    new = sample_uniform(*friction_range, (env.num_envs, len(ids)), env.device)
    field[:, ids, 0] = torch.where(env_mask[:, None], new, field[:, ids, 0])


def randomize_body_mass(env: "ManagerBasedRlEnv", env_mask: torch.Tensor, bodies: str,
                        mass_add_range: tuple[float, float] = (0.0, 0.0),
                        com_range: tuple[float, float] = (0.0, 0.0)) -> None:
    """Add U(mass_add_range) kg to the default mass and U(com_range) m to each CoM axis.

    Refreshes mass-derived constants (eager ``set_const``): use it as a ``startup`` event.
    """
    ids = _matching_ids(env, "body", bodies)
    mass, mass0 = _field(env, "body_mass")
    ipos, ipos0 = _field(env, "body_ipos")
    inertia, inertia0 = _field(env, "body_inertia")
    m = env_mask[:, None]
    dm = sample_uniform(*mass_add_range, (env.num_envs, len(ids)), env.device)
    new_mass = mass0[:, ids] + dm
    mass[:, ids] = torch.where(m, new_mass, mass[:, ids])
    # Inertia scales with mass at fixed shape.
    inertia[:, ids] = torch.where(m[..., None], inertia0[:, ids] * (new_mass / mass0[:, ids].clamp(min=1e-9))[..., None],
                                  inertia[:, ids])
    dc = sample_uniform(*com_range, (env.num_envs, len(ids), 3), env.device)
    ipos[:, ids] = torch.where(m[..., None], ipos0[:, ids] + dc, ipos[:, ids])
    env.sim.recompute_constants()


def randomize_actuator_gains(env: "ManagerBasedRlEnv", env_mask: torch.Tensor,
                             kp_scale_range: tuple[float, float] = (1.0, 1.0),
                             kd_scale_range: tuple[float, float] = (1.0, 1.0)) -> None:
    """Scale position-actuator stiffness and damping from their defaults (motor strength)."""
    gain, gain0 = _field(env, "actuator_gainprm")
    bias, bias0 = _field(env, "actuator_biasprm")
    nu = gain.shape[1]
    kp = sample_uniform(*kp_scale_range, (env.num_envs, nu), env.device)
    kd = sample_uniform(*kd_scale_range, (env.num_envs, nu), env.device)
    m = env_mask[:, None]
    masked_assign_(gain[:, :, 0], m, gain0[:, :, 0] * kp)
    masked_assign_(bias[:, :, 1], m, bias0[:, :, 1] * kp)
    masked_assign_(bias[:, :, 2], m, bias0[:, :, 2] * kd)


def randomize_joint_damping(env: "ManagerBasedRlEnv", env_mask: torch.Tensor,
                            scale_range: tuple[float, float] = (1.0, 1.0)) -> None:
    """Scale every dof's damping from its default by U(scale_range)."""
    damping, damping0 = _field(env, "dof_damping")
    s = sample_uniform(*scale_range, damping.shape, env.device)
    masked_assign_(damping, env_mask[:, None], damping0 * s)
