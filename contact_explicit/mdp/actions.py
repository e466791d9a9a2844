"""Action terms."""

from __future__ import annotations

from dataclasses import dataclass

import torch

from contact_explicit.managers.action_manager import ActionTerm
from contact_explicit.sim.gravity import GravityTorque, PayloadTorque
from contact_explicit.utils.batched import masked_assign_
from contact_explicit.utils.config import ConfigError


class JointPositionAction(ActionTerm):
    """Joint-position targets for MuJoCo position actuators (the PD runs inside the physics).

    ``target = offset + scale * a`` with ``offset`` the default pose (or 0), optionally
    low-pass filtered: ``filtered = alpha * target + (1 - alpha) * filtered_prev``.

    With ``gravity_compensation`` the joints also get, as a feedforward torque, what holds the
    links beyond them up (:class:`~contact_explicit.sim.gravity.GravityTorque`, updated every env
    step): PD plus gravity compensation, as arm controllers run it. Under soft gains the targets
    then say where a joint settles, not where it would sag to, and a hand resting on an object
    does not lay its arm's weight on it. With ``payload`` naming a scene object, the hands holding
    that object off its support also get its weight's share fed forward
    (:class:`~contact_explicit.sim.gravity.PayloadTorque`): a controller that knows its load.
    """

    @dataclass
    class Params:
        joints: str = ".*"
        """Regular expression over joint names this term drives (in joint order)."""
        scale: float = 0.25
        """Action scale (rad per unit action)."""
        use_default_offset: bool = True
        """Add the robot's default joint pose to the scaled action."""
        ema_alpha: float = 1.0
        """Exponential filter weight of the new target; 1 disables the filter."""
        clip: float | None = None
        """Clip raw actions to [-clip, clip] before scaling."""
        gravity_compensation: bool = False
        """Feed the joints' gravity torques forward (clamped to their effort limits)."""
        payload: str | None = None
        """With ``gravity_compensation``: a scene object whose weight the end-effectors touching it
        share while it is off its support (``scene.ee_contact_with`` must name it); None: none."""

    def __init__(self, env, cfg, name=""):
        super().__init__(env, cfg, name)
        p = self.params
        if not 0.0 < p.ema_alpha <= 1.0:
            raise ConfigError(f"{name}.params.ema_alpha must be in (0, 1], got {p.ema_alpha}")
        robot = env.robot
        joints = robot.find_joints(p.joints)
        act_of = dict(zip(robot.actuated_joints, robot.actuator_ids))
        missing = [robot.joint_names[j] for j in joints if j not in act_of]
        if missing:
            raise ConfigError(f"{name}: joints without a position actuator: {', '.join(missing)}")
        self.joint_ids = joints
        self.actuator_ids = [act_of[j] for j in joints]
        self._ctrl_idx = torch.tensor(self.actuator_ids, dtype=torch.long, device=self.device)
        self.action_dim = len(joints)
        self.offset = robot.default_joint_pos[joints].clone() if p.use_default_offset else torch.zeros(len(joints), device=self.device)
        self.target = self.offset.expand(self.num_envs, -1).clone()
        """Joint targets sent to the actuators, (num_envs, action_dim)."""
        self._gravity = None
        if p.gravity_compensation:
            mjm = env.sim.mj_model
            ids = [robot.mj_joint_ids[j] for j in joints]
            self._gravity = GravityTorque(env.sim, ids)
            self._dof_idx = torch.tensor([int(mjm.jnt_dofadr[i]) for i in ids], dtype=torch.long, device=self.device)
            self._effort = robot.effort_limits[[robot.actuated_joints.index(j) for j in joints]]
        self._payload = None
        if p.payload is not None:
            if not p.gravity_compensation:
                raise ConfigError(f"{name}.params.payload needs gravity_compensation: true")
            if p.payload not in env.objects:
                raise ConfigError(f"{name}.params.payload: unknown object '{p.payload}'; the scene has: "
                                  f"{', '.join(env.objects) or 'none'}")
            if env.cfg.scene.ee_contact_with != p.payload:
                raise ConfigError(f"{name}.params.payload '{p.payload}' needs scene.ee_contact_with: {p.payload} "
                                  f"(the end-effectors' contacts tell who holds it), got {env.cfg.scene.ee_contact_with!r}")
            self._object = env.objects[p.payload]
            mjm = env.sim.mj_model
            self._payload = PayloadTorque(env.sim, [robot.mj_joint_ids[j] for j in joints], robot.ee_site_ids,
                                          int(mjm.geom_bodyid[self._object.geom_id]))

    def process(self, actions: torch.Tensor) -> None:
        p = self.params
        if p.clip is not None:
            actions = actions.clamp(-p.clip, p.clip)
        new = self.offset + p.scale * actions
        if p.ema_alpha < 1.0:
            self.target.mul_(1.0 - p.ema_alpha).add_(new, alpha=p.ema_alpha)
        else:
            self.target.copy_(new)

    def apply(self) -> None:
        self.env.sim.ctrl_target[:, self._ctrl_idx] = self.target
        if self._gravity is not None:
            # Held for the decimation's physics steps: the arms move little in 20 ms.
            torque = self._gravity()
            if self._payload is not None:
                torque = torque + self._payload(self.env.robot.ee_contact & ~self._object.supported[:, None])
            self.env.sim.qfrc_applied[:, self._dof_idx] = torch.clamp(torque, -self._effort, self._effort)

    def reset(self, env_mask: torch.Tensor) -> None:
        masked_assign_(self.target, env_mask[:, None], self.offset)   # the manager zeroes the raw actions

    def start_at(self, env_mask: torch.Tensor, target: torch.Tensor) -> None:
        """Start the (filtered) target at ``target`` (action_dim,) or (num_envs, action_dim) where
        ``env_mask`` is set: for reset events that set a pose to be held, not sprung out of (the
        action manager resets before the reset events run). The last raw actions become the one
        that keeps this target, ``(target - offset) / scale``, so the last-action observation and
        the action-rate penalty meet a held pose as they would after holding it. With ``clip``
        set, a target beyond the clipped range gets the clipped action: the nearest one the
        policy can send, since no action holds that target."""
        m = env_mask[:, None]
        masked_assign_(self.target, m, target)
        held = (target - self.offset) / self.params.scale
        if self.params.clip is not None:
            held = held.clamp(-self.params.clip, self.params.clip)
        manager = self.env.action_manager
        for raw in (manager.action, manager.prev_action):
            masked_assign_(raw[:, self.action_slice], m, held)
