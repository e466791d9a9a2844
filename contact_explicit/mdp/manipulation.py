"""Manipulation terms: object state in the robot frame, object-pose goals and rewards.

Object-pose goals come from a :class:`~contact_explicit.mdp.commands.BimanualObjectCommand`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import torch

from contact_explicit.managers.manager_base import ManagerTerm
from contact_explicit.mdp.commands.bimanual import BimanualObjectCommand
from contact_explicit.utils.config import ConfigError
from contact_explicit.utils.math import quat_apply, quat_apply_inverse, quat_conjugate, quat_mul, quat_unique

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
    frame and orientation difference ``q_obj^-1 q_target`` with w >= 0, (num_envs, 14).

    The sign matters: the object's quaternion is integrated continuously, so past half a turn
    about the vertical its w is negative, while reorient targets are built from the wrapped
    heading; uncanonicalized, the same 45 degree turn would read as q before half a turn and
    as -q after it (docs/results.md, fifty-seventh session)."""
    cmd = _pose_cmd(env, command_name)
    obj = cmd.object
    inv = quat_conjugate(obj.quat_w)
    parts = []
    for pos, quat in ((cmd.target_pos, cmd.target_quat), (cmd.next_target_pos, cmd.next_target_quat)):
        parts += [_to_base(env, pos - obj.pos_w), quat_unique(quat_mul(inv, quat))]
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
                         c_rot: float, eps_rot: float, tasks: list[str] | None = None) -> torch.Tensor:
    """The paper's pose reward: c_pos / (eps_pos + dp) + c_rot / (eps_rot + dtheta), (num_envs,).
    With ``tasks`` (task groups of command ``command_name``) only the envs running one of them
    count, so that two terms can weigh position and rotation differently per task: a repose
    target is mostly a position in the air, a reorient turn a rotation in place (docs/results.md,
    thirty-ninth session)."""
    cmd = _pose_cmd(env, command_name)
    reward = c_pos / (eps_pos + cmd.pos_error) + c_rot / (eps_rot + cmd.rot_error)
    return _only_in_tasks(env, reward, command_name, tasks)


def ee_impact_force(env: "ManagerBasedRlEnv", threshold: float) -> torch.Tensor:
    """Contact force above ``threshold`` (N) on the end-effectors, summed."""
    return (env.robot.ee_contact_force.norm(dim=-1) - threshold).clamp(min=0.0).sum(dim=1)


def ee_downward_force(env: "ManagerBasedRlEnv", threshold: float = 0.0, command_name: str | None = None,
                      tasks: list[str] | None = None) -> torch.Tensor:
    """Downward force (N) each end-effector presses with beyond ``threshold``, summed over them,
    (num_envs,). A grip that presses an object onto its support holds the contact robustly without
    lifting it; penalised, the hands must carry the object's weight to hold it (docs/results.md,
    thirty-sixth session). With ``tasks`` (names of the task groups of command ``command_name``,
    e.g. ``[repose]`` of a BimanualObjectCommand) only the envs running one of them count: a
    reorient turn on the table may press the box, and penalised there it was lost (docs/results.md,
    thirty-eighth session)."""
    force = (-env.robot.ee_contact_force[..., 2] - threshold).clamp(min=0.0).sum(dim=1)
    return _only_in_tasks(env, force, command_name, tasks)


def _only_in_tasks(env: "ManagerBasedRlEnv", value: torch.Tensor, command_name: str | None,
                   tasks: list[str] | None) -> torch.Tensor:
    """``value`` (num_envs,) where the env runs one of ``tasks``, 0 elsewhere; all of it without ``tasks``."""
    return value if tasks is None else value * task_mask(env, command_name, tasks)


def task_mask(env: "ManagerBasedRlEnv", command_name: str | None, tasks: list[str]) -> torch.Tensor:
    """(num_envs,) float, 1 where the env runs one of ``tasks``, by the ``eval_groups()`` (each env's
    group index, group names) of command ``command_name``."""
    if command_name is None:
        raise ConfigError(f"tasks {list(tasks)} need a command_name: the command whose tasks they are")
    command = env.command_manager.get(command_name)
    groups = getattr(command, "eval_groups", None)
    if groups is None:
        raise ConfigError(f"command '{command_name}' ({type(command).__name__}) has no task groups")
    group, names = groups()
    unknown = [t for t in tasks if t not in names]
    if unknown:
        raise ConfigError(f"unknown task(s) {unknown} of command '{command_name}'; valid: {', '.join(names)}")
    mask = group == names.index(tasks[0])
    for name in tasks[1:]:
        mask = mask | (group == names.index(name))
    return mask.float()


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


# Events --------------------------------------------------------------------------------


class ResetHandsOnObject(ManagerTerm):
    """Reset event: a share of the resets start with both hands touching the object at their
    repose contact points, pressing, not at the default pose; the object at rest, or ``lift``
    above it, held in the air. A first lift needs the hands on the object before any lift pays,
    and a lifted object before holding it up pays; starting some episodes there lets the policy
    meet those states from the first iterations (reference-state initialisation). The arm
    action's target starts at the grasp plus the gravity sag of the soft arm PD (tau_gravity /
    kp; only the object's share where the action feeds the arms' weight forward), so the hands
    stay put until the policy's own actions take over through the action filter.
    The drawn episodes are repose episodes that begin at their first hold command
    (:meth:`BimanualObjectCommand.start_holding`): held hands are not first told to let go.

    The arm pose is solved once, by inverse kinematics in plain MuJoCo on the scene at its default
    state (the object raised by ``lift``), for the hand sites just touching (the contact points
    less the command's ``contact_offset``) and, for the target, ``squeeze`` further in; resets
    write both to the drawn envs without leaving the device.
    """

    @dataclass
    class Params:
        command_name: str = "object_pose"
        """Object-pose command whose repose contact points the hands start at."""
        action_name: str = "arms"
        """Action term whose joints are set (the other joints keep their reset values)."""
        fraction: float = 0.5
        """Share of resets that start with the hands on the object, in [0, 1]."""
        squeeze: float = 0.02
        """The held target puts the hand sites this far (m) inside the faces, so the PD presses."""
        max_error: float = 0.02
        """Largest distance (m) the IK may leave between a hand and its point; farther is a config error."""
        lift: float = 0.0
        """The drawn episodes start with the object this far (m) above its rest pose, between the
        hands (0: at rest on the table)."""

    def __init__(self, env: "ManagerBasedRlEnv", cfg, name: str = ""):
        super().__init__(env, cfg, name)
        p = self.params
        if not 0.0 <= p.fraction <= 1.0:
            raise ConfigError(f"{name}.params.fraction must be in [0, 1], got {p.fraction}")
        if p.lift < 0.0:
            raise ConfigError(f"{name}.params.lift must be >= 0 (m above the rest pose), got {p.lift}")
        self.joint_ids: torch.Tensor | None = None
        """Joints of the action term, (num_arm_joints,); with ``grasp_pos`` solved at the first
        reset (the event manager is built before the action manager)."""
        self.grasp_pos: torch.Tensor | None = None
        """The grasp's positions of those joints, (num_arm_joints,)."""
        self.grasp_target: torch.Tensor | None = None
        """The actuator targets that hold the grasp against gravity, (num_arm_joints,)."""
        self.object_pos: torch.Tensor | None = None
        """Where the drawn episodes start the object: its rest position raised by ``lift``, (3,)."""
        self._names_checked = False

    def _solve(self) -> None:
        """The grasp, by IK from env 0's state just after its first reset (the scene's default state)."""
        import mujoco

        from contact_explicit.sim.kinematics import chain_joints, gravity_held_targets, site_ik

        env, p = self.env, self.params
        self.joint_ids = torch.as_tensor(env.action_manager.terms[p.action_name].joint_ids, device=self.device)
        cmd = _pose_cmd(env, p.command_name)
        mjm, robot, obj = env.sim.mj_model, env.robot, cmd.object
        data = mujoco.MjData(mjm)
        data.qpos[:] = env.sim.qpos[0].cpu().numpy()
        driven = [robot.mj_joint_ids[j] for j in self.joint_ids.tolist()]
        qadr = mjm.jnt_qposadr[driven]
        normals = torch.tensor([r.direction for r in cmd.params.repose_contacts], dtype=torch.float32)
        normals = normals / normals.norm(dim=-1, keepdim=True)                 # (num_ee, 3), outward
        just_touching = cmd.local_contacts[0].cpu() - cmd.params.contact_offset * normals   # repose, object frame
        self.object_pos = obj.default_pos + torch.tensor([0.0, 0.0, p.lift], device=self.device)

        def arm_pose(inset: float):
            """Arm joint positions with the hand sites ``inset`` inside the just-touching points."""
            local = just_touching - inset * normals
            pos = self.object_pos.cpu()[None] + quat_apply(obj.default_quat.cpu().expand(len(local), 4), local)
            for e, site in enumerate(robot.ee_site_ids):
                err = site_ik(mjm, data, site, chain_joints(mjm, site, driven), pos[e].double().numpy())
                if err > p.max_error:
                    raise ConfigError(f"{self.name}: the hands cannot reach their repose contact points (hand {e} "
                                      f"stays {err:.3f} m away, max_error {p.max_error}); move the object or the contacts")
            return data.qpos[qadr].copy()

        self.grasp_pos = torch.tensor(arm_pose(0.0), dtype=torch.float32, device=self.device)
        arm_pose(p.squeeze)
        # Lifted, the hands also carry the object's weight, shared between them.
        weight = obj.cfg.mass * mjm.opt.gravity / len(robot.ee_site_ids)
        loads = [(site, weight) for site in robot.ee_site_ids] if p.lift > 0.0 else []
        action = env.action_manager.terms[p.action_name]
        held = gravity_held_targets(mjm, data, driven, action.actuator_ids, loads,
                                    links=not getattr(action.params, "gravity_compensation", False))
        self.grasp_target = torch.tensor(held, dtype=torch.float32, device=self.device)

    def _check_names(self) -> None:
        """The action and command terms named must exist, also while the event is off (fraction 0),
        so that a misspelt name fails when the env is built, not when the event is turned on."""
        env, p = self.env, self.params
        if p.action_name not in env.action_manager.terms:
            raise ConfigError(f"{self.name}.params.action_name: unknown action term '{p.action_name}'; "
                              f"terms: {', '.join(env.action_manager.terms)}")
        _pose_cmd(env, p.command_name)
        self._names_checked = True

    def __call__(self, env: "ManagerBasedRlEnv", env_mask: torch.Tensor) -> None:
        if not self._names_checked:
            self._check_names()   # at the first reset, in the env's constructor
        if self.params.fraction == 0.0:
            return          # off (the bimanual tasks' default): no work, no random draw
        if self.grasp_pos is None:
            self._solve()   # once: a host copy at the first reset, none after
        drawn = env_mask & (torch.rand(env.num_envs, device=self.device) < self.params.fraction)
        pos = env.robot.joint_pos.clone()    # joint_pos may be a view of the sim's qpos
        pos[:, self.joint_ids] = self.grasp_pos
        env.robot.write_joint_state(drawn, pos, env.robot.joint_vel)
        env.action_manager.terms[self.params.action_name].start_at(drawn, self.grasp_target)
        cmd = _pose_cmd(env, self.params.command_name)
        if self.params.lift > 0.0:
            cmd.object.write_state(drawn, self.object_pos.expand(env.num_envs, 3),
                                   cmd.object.default_quat.expand(env.num_envs, 4))
        cmd.start_holding(drawn)
