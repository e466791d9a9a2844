"""Bimanual object command: object-pose goals plus the hands' contact goals on the object.

Two tasks, drawn per environment:

* ``repose``: after an approach command (hands in the air, reaching for the object), both hands
  hold two opposite faces for the rest of the episode while the object tracks target poses in
  the air; the hold is a sequence of contact commands, and a new target is drawn when one ends
  with the object within ``pos_threshold`` and ``rot_threshold`` of the current target while both
  hands touch it (``repose_goal_per_command``; or at once whenever it is, with that off).
* ``reorient``: the hands alternate between a detach command and a hold command. Each hold
  command asks for the object to turn ``reorient_angle`` about the vertical, on the table where
  it stood when the episode began (``reorient_pos``), from the heading it has when the hold
  begins (the plan is re-anchored on the object, so one missed turn does not leave every later
  target further out of reach); the plan moves on to detach once that pose is reached (or the
  plan is overdue). Before each hold the hands regrasp: the contact points move to the faces
  that the shape's yaw symmetry puts where the nominal ones are, so that turn after turn each
  hand keeps to its own side of the object.

Contact locations are points in the object frame (between regrasps), so they move with the object: a point
``contact_offset`` outside the surface (trimesh, any shape), pushed out along the normal to where
the hand's site is when the hand touches it (``ee_site_offset``). Target poses are
relative to the object's rest pose: positions offset in the world frame from the rest position,
orientations as roll-pitch-yaw from the rest orientation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
import torch

from contact_explicit.mdp.commands.contact_goal import ContactGoalBase
from contact_explicit.mdp.events import range_bounds
from contact_explicit.sim.objects import contact_locations
from contact_explicit.utils.batched import masked_assign_, sample_uniform
from contact_explicit.utils.config import ConfigError
from contact_explicit.utils.math import (offset_pose, quat_angle_error, quat_apply, quat_conjugate, quat_mul,
                                         rotate_z, yaw_from_quat)

TASKS = ("repose", "reorient")


@dataclass
class HandContactCfg:
    """Where one hand touches the object: a ray from ``origin`` along ``direction`` (object frame)."""

    origin: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    """Start of the ray inside the object (m)."""
    direction: list[float] = field(default_factory=lambda: [0.0, 1.0, 0.0])
    """Direction towards the face to touch."""


class BimanualObjectCommand(ContactGoalBase):
    """Object-pose targets and hand contact goals for repose and reorient (see module docstring)."""

    @dataclass
    class Params:
        object_name: str = "object"
        """Scene object to manipulate."""
        tasks: list[str] = ("repose", "reorient")
        """Tasks drawn per environment."""
        task_weights: list[float] | None = None
        """Relative probability of each task; None is uniform."""
        command_duration: tuple[float, float] = (1.0, 1.5)
        """Duration S of each contact command (s)."""
        delta: float = 0.3
        """Reach window at the end of an air command (s)."""
        contact_offset: float = 0.005
        """Contact points lie this far outside the surface (m)."""
        ee_site_offset: float | None = None
        """Distance from an end-effector's site to its touching surface (m); None uses the contact
        geom's radius (a sphere hand's site is its centre). Each contact location is where the site
        is when the hand touches its contact point, as the locomotion commands place footholds at
        the foot centre's height, so the distance rewards and the contact-location error reach 0."""
        repose_contacts: list[HandContactCfg] = field(default_factory=lambda: [
            HandContactCfg(direction=[0.0, 1.0, 0.0]), HandContactCfg(direction=[0.0, -1.0, 0.0])])
        """Per hand (robot end-effector order): contact ray for repose (two opposite faces)."""
        repose_grip: Literal["fixed", "hanging"] = "fixed"
        """Where on their faces the repose hands hold. ``fixed``: at ``repose_contacts`` throughout.
        ``hanging``: those points turned about the grip axis (the line through them, which the rays
        must run along) so that at the target orientation the object's centre hangs straight below
        that line. Two point grips cannot hold the object turned about it (only torsional friction
        resists, and gravity swings it back: benchmarks/grip_pitch.py), so a target turned about it
        is reached only by holding elsewhere; the next contact locations are the next target's."""
        reorient_contacts: list[HandContactCfg] = field(default_factory=lambda: [
            HandContactCfg(origin=[-0.065, 0.0, 0.0], direction=[0.0, 1.0, 0.0]),
            HandContactCfg(origin=[-0.065, 0.0, 0.0], direction=[0.0, -1.0, 0.0])])
        """Per hand: contact ray for reorient. Opposite faces, both 6.5 cm towards the robot: a
        45 degree turn carries one hand's point forward, and from the faces' centres the arms would
        fall 4-5 cm short of it (tests/test_bimanual.py checks the reach by IK); the hands turn
        the box by friction, moving in opposite directions."""
        pos_range: dict[str, tuple[float, float]] = field(default_factory=lambda: {
            "x": (0.0, 0.1), "y": (-0.15, 0.15), "z": (0.05, 0.25)})
        """Repose target position offsets from the rest position (m)."""
        rot_range: dict[str, tuple[float, float]] = field(default_factory=lambda: {
            "roll": (-0.6, 0.6), "pitch": (-0.6, 0.6), "yaw": (-0.6, 0.6)})
        """Repose target roll, pitch, yaw from the rest orientation (rad)."""
        reorient_angle: float = math.pi / 4
        """Yaw turn asked by each reorient hold command (rad)."""
        reorient_regrasp: bool = True
        """Before each reorient hold, turn the contact points about the object's vertical by a
        multiple of the shape's yaw symmetry (``ObjectCfg.yaw_symmetry``; any angle for a cylinder
        or sphere) so that they straddle the nominal points over the coming turn. False keeps them
        fixed in the object frame: after two 45 degree turns of the box they would face towards
        and away from the robot, and after four each hand would have to reach the other's side."""
        pos_threshold: float = 0.05
        """A pose goal is reached within this position error (m) ..."""
        rot_threshold: float = 0.2
        """... and this rotation error (rad)."""
        target_bank_size: int = 65536
        """Repose targets drawn once from the ranges and then picked at random (>> num_envs)."""
        range_scale: float = 1.0
        """Scale of the repose ranges about their points nearest the rest pose (1: as configured;
        a curriculum, mdp.PoseRangeCurriculum, sets it per environment during training)."""
        advance_requires_contact: bool = True
        """Contact commands advance only when the hands' contacts equal I_1."""
        goal_requires_contact: bool = True
        """A repose goal counts only while both hands touch the object: a box pushed onto an edge
        by one hand rises ~2 cm, within the first targets of the curriculum, without being held."""
        repose_goal_per_command: bool = True
        """A repose goal is reached when a hold command ends with the object within the thresholds
        (at most one goal per command, so the bonus pays for reaching and holding a target). False:
        whenever the object is within them; a target met as it becomes current then counts at once,
        and with targets close together (a curriculum's narrow first ranges) the bonus is paid step
        after step while the box is held still, then vanishes as the ranges widen."""
        goal_requires_lift: bool | None = None
        """A repose goal counts only while the object touches nothing of the world (table, terrain):
        a box rocked onto an edge between the hands comes within 0.05 m of a target 5 cm above its
        rest pose while standing on the table. None or False: no such condition (as before)."""
        max_overdue_s: float = 2.0
        """A contact command overdue this long advances anyway (no bonus)."""

    def __init__(self, env, cfg, name=""):
        super().__init__(env, cfg, name)
        p = self.params
        self.delta = p.delta
        if p.object_name not in env.objects:
            raise ConfigError(f"{name}.params.object_name: unknown object '{p.object_name}'; "
                              f"scene objects: {', '.join(env.objects) or '(none)'}")
        for t in p.tasks:
            if t not in TASKS:
                raise ConfigError(f"{name}.params.tasks: unknown task '{t}'; valid: {', '.join(TASKS)}")
        self.object = env.objects[p.object_name]
        E = env.robot.num_ee
        for key in ("repose_contacts", "reorient_contacts"):
            if len(getattr(p, key)) != E:
                raise ConfigError(f"{name}.params.{key} needs one entry per end-effector "
                                  f"({', '.join(env.robot.ee_names)}), got {len(getattr(p, key))}")
        weights = p.task_weights or [1.0] * len(p.tasks)
        if len(weights) != len(p.tasks) or min(weights) < 0 or sum(weights) <= 0:
            raise ConfigError(f"{name}.params.task_weights must be {len(p.tasks)} non-negative values, got {weights}")
        probs = torch.zeros(len(TASKS))
        for t, w in zip(p.tasks, weights):
            probs[TASKS.index(t)] = w
        self._task_probs = probs.to(self.device)
        self._draws_repose = bool(probs[TASKS.index("repose")] > 0)   # a host bool: checked per reset
        # Contact locations of the end-effector sites in the object frame: (num_tasks, num_ee, 3).
        if p.ee_site_offset is None:
            site_offset = env.sim.mj_model.geom_size[env.robot.ee_geom_ids, 0]
        else:
            site_offset = np.full(E, p.ee_site_offset)
        local = []
        for key in ("repose_contacts", "reorient_contacts"):
            rays = getattr(p, key)
            local.append(contact_locations(self.object.cfg, np.array([r.origin for r in rays]),
                                           np.array([r.direction for r in rays]), p.contact_offset + site_offset))
        self.local_contacts = torch.tensor(np.stack(local), dtype=torch.float32, device=self.device)
        self._hanging_contacts = self._hanging_table(site_offset) if p.repose_grip == "hanging" else None

        try:
            self._pos_lo, self._pos_hi = range_bounds(p.pos_range, ("x", "y", "z"), self.device)
            self._rot_lo, self._rot_hi = range_bounds(p.rot_range, ("roll", "pitch", "yaw"), self.device)
        except ConfigError as err:
            raise ConfigError(f"{name}: {err}") from None
        self._build_target_bank(p.target_bank_size)

        N, dev = self.num_envs, self.device
        self.task = torch.zeros(N, dtype=torch.long, device=dev)
        """0 = repose, 1 = reorient, (num_envs,)."""
        self.row = torch.zeros(N, dtype=torch.long, device=dev)
        """Contact-command counter since reset, (num_envs,)."""
        self.turns = torch.zeros(N, device=dev)
        """Reorient: number of turns asked so far (hold commands begun), (num_envs,)."""
        self._hold_at_start = torch.zeros(N, dtype=torch.bool, device=dev)
        # Envs whose next reset starts holding (set by a reset event through start_holding).
        self.grasp_yaw = torch.zeros(N, device=dev)
        """Turn of the contact points about the object's vertical, object frame (rad), (num_envs,):
        0 for repose; chosen per reorient cycle (see ``Params.reorient_regrasp``)."""
        self._yaw_symmetry = self.object.cfg.yaw_symmetry
        # Reorient constants: rest orientation (inverse), turn steps ahead, the first turn from rest.
        rest_quat = self.object.default_quat.expand(N, 4)
        self._zero_heading = torch.zeros(N, device=dev)
        self._rest_quat_inv = quat_conjugate(rest_quat)
        self._rest_quat_2 = rest_quat.expand(2, N, 4)
        self._turns_ahead = p.reorient_angle * torch.tensor([[1.0], [2.0]], device=dev)
        self.reorient_pos = self.object.default_pos.expand(N, 3).clone()
        """Reorient: where the object turns, world frame, (num_envs, 3): its place on the table when
        the episode began, the rest position unless a reset event moved it."""
        self.target_pos = torch.zeros(N, 3, device=dev)
        """Object target position, world frame, (num_envs, 3)."""
        self.target_quat = torch.zeros(N, 4, device=dev)
        """Object target orientation, (num_envs, 4)."""
        self.next_target_pos = torch.zeros(N, 3, device=dev)
        """The target after the current one, (num_envs, 3)."""
        self.next_target_quat = torch.zeros(N, 4, device=dev)
        """The target orientation after the current one, (num_envs, 4)."""
        self._init_goal_buffers(E)
        self.goal_ended = torch.zeros(N, dtype=torch.bool, device=dev)
        """Where a pose goal ended this step, (num_envs,) bool: a reorient hold (turn made or given
        up) or a repose target reached. Its errors at that moment are ``goal_end_*_error``."""
        self.goal_end_pos_error = torch.zeros(N, device=dev)
        """Object position error the goal ended with (m), (num_envs,); valid where ``goal_ended``."""
        self.goal_end_rot_error = torch.zeros(N, device=dev)
        """Object rotation error the goal ended with (rad), (num_envs,); valid where ``goal_ended``."""
        self.metrics.update({"object_pos_error": torch.zeros(N, device=dev),
                             "object_rot_error": torch.zeros(N, device=dev),
                             "object_in_air": torch.zeros(N, device=dev),
                             "pose_goals_reached": torch.zeros(N, device=dev)})

    # Targets -------------------------------------------------------------------------------

    @property
    def task_one_hot(self) -> torch.Tensor:
        """(num_envs, num_tasks) one-hot task id, for the one-hot baseline."""
        return torch.nn.functional.one_hot(self.task, len(TASKS)).float()

    def eval_groups(self) -> tuple[torch.Tensor, list[str]]:
        """Each environment's task (repose or reorient)."""
        return self.task, list(TASKS)

    def _rest(self) -> tuple[torch.Tensor, torch.Tensor]:
        n = self.num_envs
        return self.object.default_pos.expand(n, 3), self.object.default_quat.expand(n, 4)

    def _build_target_bank(self, size: int) -> None:
        """Draw ``size`` repose target offsets once; each step then picks from them with one
        gather instead of sampling the ranges for every environment."""
        lo = torch.cat([self._pos_lo, self._rot_lo])
        hi = torch.cat([self._pos_hi, self._rot_hi])
        self._bank_offsets = sample_uniform(lo, hi, (size, 6), self.device)
        """Position offsets and roll-pitch-yaw at range scale 1, (size, 6)."""
        # The point of each range nearest the rest pose: where a shrunk range ends up.
        self._range_origin = torch.clamp(torch.zeros(6, device=self.device), lo, hi)
        self.range_scale = torch.zeros(self.num_envs, device=self.device)
        """Each environment's scale of the repose ranges, (num_envs,) (see :meth:`set_range_scale`)."""
        self.full_range = torch.zeros(self.num_envs, dtype=torch.bool, device=self.device)
        """Environments whose repose targets come from the full ranges whatever their scale,
        (num_envs,) (a curriculum's draw per episode; see ``PoseRangeCurriculum``)."""
        self.set_range_scale(self.params.range_scale)

    def set_range_scale(self, scale: float | torch.Tensor) -> None:
        """Shrink (scale < 1) the repose ranges about their points nearest the rest pose, for all
        environments (a number or a 0-dim tensor) or each its own (a (num_envs,) tensor); targets
        drawn from then on use it. A number must lie in [0, 1]; a tensor (a curriculum's decision,
        made on the device) is clamped to it, with no host sync."""
        if isinstance(scale, torch.Tensor):
            scale = scale.clamp(0.0, 1.0)
        elif not 0.0 <= scale <= 1.0:
            raise ConfigError(f"{self.name}: range scale must be in [0, 1], got {scale}")
        self.range_scale.copy_(torch.as_tensor(scale, dtype=torch.float32, device=self.device).expand_as(self.range_scale))

    def _poses_from_offsets(self, o: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Offsets from the rest pose (M, 6: position, roll-pitch-yaw) as world positions (M, 3)
        and orientations (M, 4)."""
        return offset_pose(self.object.default_pos, self.object.default_quat, o)

    def target_bank(self, scale: float = 1.0) -> tuple[torch.Tensor, torch.Tensor]:
        """Every repose target of the bank at range ``scale``: positions (size, 3) and
        orientations (size, 4), world frame (for analysis scripts, e.g. benchmarks/bimanual_reach.py)."""
        return self._poses_from_offsets(self._range_origin + scale * (self._bank_offsets - self._range_origin))

    def _repose_target(self) -> tuple[torch.Tensor, torch.Tensor]:
        """One target per environment from the bank, shrunk by its range scale (where not
        ``full_range``): positions (num_envs, 3) and orientations (num_envs, 4), world frame."""
        idx = torch.randint(self._bank_offsets.shape[0], (self.num_envs,), device=self.device)
        scale = self.range_scale.masked_fill(self.full_range, 1.0)
        return self._poses_from_offsets(self._range_origin + scale[:, None] * (self._bank_offsets[idx] - self._range_origin))

    def _turns_from(self, heading: torch.Tensor) -> torch.Tensor:
        """The rest orientation turned about the vertical by one and by two turns more than
        ``heading`` (num_envs,), in one pass: (2, num_envs, 4)."""
        half = 0.5 * (heading + self._turns_ahead)                  # (2, num_envs)
        zero = self._zero_heading.expand_as(half)
        return quat_mul(self._rest_quat_2, torch.stack([half.cos(), zero, zero, half.sin()], dim=-1))

    @property
    def heading(self) -> torch.Tensor:
        """The object's turn about the vertical from its rest orientation (rad), (num_envs,)."""
        return yaw_from_quat(quat_mul(self._rest_quat_inv, self.object.quat_w))

    def _grasp_yaw_for(self, heading: torch.Tensor) -> torch.Tensor:
        """Contact-point turn (num_envs,) for a hold that starts at ``heading`` (num_envs,): the
        middle of the coming turn, rounded to the shape's yaw symmetry (none: 0)."""
        if not self.params.reorient_regrasp:
            return torch.zeros_like(heading)
        middle = heading + 0.5 * self.params.reorient_angle
        sym = self._yaw_symmetry
        return middle if sym == 0.0 else sym * torch.round(middle / sym)

    def _set_targets(self, mask: torch.Tensor, pos, quat, next_pos, next_quat) -> None:
        m = mask[:, None]
        masked_assign_(self.target_pos, m, pos)
        masked_assign_(self.target_quat, m, quat)
        masked_assign_(self.next_target_pos, m, next_pos)
        masked_assign_(self.next_target_quat, m, next_quat)

    def _advance_repose(self, mask: torch.Tensor) -> None:
        """Make the next repose target current and draw a new next one where ``mask`` is set."""
        self._set_targets(mask, self.next_target_pos, self.next_target_quat, *self._repose_target())

    def _plan_turn(self, mask: torch.Tensor, heading: torch.Tensor) -> None:
        """Reorient: one turn from ``heading`` (the object's, (num_envs,)) and the turn after it, where ``mask`` is set."""
        turned = self._turns_from(heading)
        self._set_targets(mask, self.reorient_pos, turned[0], self.reorient_pos, turned[1])

    # Errors --------------------------------------------------------------------------------

    @property
    def pos_error(self) -> torch.Tensor:
        """|p_obj - p_target| (m), (num_envs,)."""
        return (self.object.pos_w - self.target_pos).norm(dim=1)

    @property
    def rot_error(self) -> torch.Tensor:
        """Rotation angle between object and target (rad), (num_envs,)."""
        return quat_angle_error(self.object.quat_w, self.target_quat)

    # Contact plan --------------------------------------------------------------------------

    #: Turns of the repose grip about its axis tabulated for ``repose_grip: hanging`` (1.4 degrees
    #: apart: at a grip 4 cm off the centre, points within 0.5 mm of the exact ones).
    HANGING_STEPS = 256

    def _hanging_table(self, site_offset: np.ndarray) -> torch.Tensor:
        """Repose contact locations for the grip turned by each of :attr:`HANGING_STEPS` angles in
        [-pi, pi) about the grip axis through the object's centre, (steps, num_ee, 3), object frame.
        Also keeps the grip axis and the lever's rest direction (from the centre to the axis), unit
        vectors (3,), for :meth:`hanging_angle`."""
        p = self.params
        origins = np.array([r.origin for r in p.repose_contacts], dtype=np.float64)
        dirs = np.array([r.direction for r in p.repose_contacts], dtype=np.float64)
        dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
        axis = dirs[0]
        if len(dirs) != 2 or abs(float(dirs[0] @ dirs[1]) + 1.0) > 1e-6:
            raise ConfigError(f"{self.name}.params.repose_grip 'hanging' needs two repose contact rays in opposite "
                              f"directions (the grip axis), got directions {dirs.tolist()}")
        off_axis = origins - (origins @ axis)[:, None] * axis      # from the centre to each ray's line
        lever = off_axis[0]
        if not np.allclose(off_axis[0], off_axis[1], atol=1e-6) or np.linalg.norm(lever) < 1e-4:
            raise ConfigError(f"{self.name}.params.repose_grip 'hanging' needs both repose rays on one line off the "
                              f"object's centre (the centre hangs below it), got origins {origins.tolist()}")
        self._grip_axis = torch.tensor(axis, dtype=torch.float32, device=self.device)
        self._grip_lever = torch.tensor(lever / np.linalg.norm(lever), dtype=torch.float32, device=self.device)
        self._up = torch.tensor([0.0, 0.0, 1.0], device=self.device)     # made once: the step reads it
        table = []
        for angle in -math.pi + 2.0 * math.pi * np.arange(self.HANGING_STEPS) / self.HANGING_STEPS:
            # Rodrigues: origins turned by angle about the axis (directions lie along it: unchanged).
            c, s_ = math.cos(angle), math.sin(angle)
            turned = origins * c + np.cross(axis, origins) * s_ + (origins @ axis)[:, None] * axis * (1.0 - c)
            table.append(contact_locations(self.object.cfg, turned, dirs, p.contact_offset + site_offset))
        return torch.tensor(np.stack(table), dtype=torch.float32, device=self.device)

    def hanging_angle(self, quat: torch.Tensor) -> torch.Tensor:
        """Turn of the repose grip about its axis (rad, in [-pi, pi]), (num_envs,), that puts the
        object's centre straight below the grip axis when the object has orientation ``quat``
        (num_envs, 4): the lever from the centre to the axis pointing up, as far as the axis allows."""
        if self._hanging_contacts is None:
            raise RuntimeError(f"{self.name}: hanging_angle needs params.repose_grip 'hanging'")
        up = quat_apply(quat_conjugate(quat), self._up.expand(quat.shape[0], 3))
        a, lever = self._grip_axis, self._grip_lever
        # Up, in the plane perpendicular to the axis, measured from the lever's rest direction.
        return torch.atan2((torch.cross(lever.expand_as(up), up, dim=-1) * a).sum(-1), (up * lever).sum(-1))

    def repose_contacts_for(self, quat: torch.Tensor) -> torch.Tensor:
        """Repose contact locations (n, num_ee, 3), object frame, for targets of orientation ``quat``
        (n, 4): ``repose_contacts`` (fixed grip), or for a hanging grip the tabulated turn nearest
        to :meth:`hanging_angle`."""
        if self._hanging_contacts is None:
            return self.local_contacts[0].expand(quat.shape[0], -1, -1)
        steps = self.HANGING_STEPS
        k = torch.round((self.hanging_angle(quat) + math.pi) * (steps / (2.0 * math.pi))).long().remainder(steps)
        return self._hanging_contacts[k]

    def _row_indicator(self, row: torch.Tensor) -> torch.Tensor:
        """Hands wanted in contact at contact-command ``row`` (num_envs,) -> (num_envs, num_ee) bool.

        Repose: row 0 approaches, every later row holds. Reorient: even rows detach, odd rows hold.
        """
        hold = torch.where(self.task == 0, row >= 1, torch.remainder(row, 2) == 1)
        return hold[:, None].expand(-1, self.env.robot.num_ee)

    def _refresh(self) -> None:
        local = self.local_contacts[self.task]                    # (N, E, 3)
        # The regrasp: the points turned back by grasp_yaw about the object's z axis (vertical at rest).
        local = rotate_z(local, -self.grasp_yaw[:, None])
        next_local = local
        if self._hanging_contacts is not None:
            # Repose holds where the current target, and next where the next one, hangs from the grip.
            repose = (self.task == 0)[:, None, None]
            now, then = self.repose_contacts_for(torch.cat([self.target_quat, self.next_target_quat])).chunk(2)
            next_local = torch.where(repose, then, local)
            local = torch.where(repose, now, local)
        q = self.object.quat_w[:, None, :].expand(-1, local.shape[1], -1)
        pos = self.object.pos_w[:, None, :]
        self.location.copy_(pos + quat_apply(q, local))
        self.next_location.copy_(pos + quat_apply(q, next_local))
        self.indicator.copy_(self._row_indicator(self.row))
        self.next_indicator.copy_(self._row_indicator(self.row + 1))

    def start_holding(self, env_mask: torch.Tensor) -> None:
        """Start the next episode of the envs in ``env_mask`` (num_envs,) as repose holding the
        object: no approach command, the plan begins at its first hold. For reset events that put
        the hands on the object (mdp.ResetHandsOnObject); events run before the command's reset,
        which consumes the request, so an episode that starts held is not first told to let go."""
        if not self._draws_repose:
            raise ConfigError(f"{self.name}: an episode can start holding the object only as repose, "
                              f"and the tasks are {list(self.params.tasks)}")
        self._hold_at_start |= env_mask

    # Manager hooks -------------------------------------------------------------------------

    def compute(self, dt: float) -> None:
        p = self.params
        pos_err, rot_err = self.pos_error, self.rot_error
        acted = self._measure_step()
        self._update_metrics()
        # The object's errors join the contact metrics here, computed once for both and the goal rule.
        self.metrics["object_pos_error"] += pos_err * acted
        self.metrics["object_rot_error"] += rot_err * acted
        in_air = ~self.object.supported
        self.metrics["object_in_air"] += in_air.float() * acted
        pose_ok = (pos_err < p.pos_threshold) & (rot_err < p.rot_threshold)
        is_repose = self.task == 0
        holding = self.indicator.all(dim=1)

        # Contact commands: advance when the time is up and the rule holds.
        self.time_left_contact.sub_(dt)
        due = self.time_left_contact <= 0.0
        contact_ok = self._contacts_match_plan()
        ok = due & contact_ok if p.advance_requires_contact else due
        # A reorient hold ends only once the turn is done.
        ok = ok & (is_repose | ~holding | pose_ok)
        # Only a reorient hold carries a goal that can be missed: repose targets wait until reached,
        # and a detach or reach command moving on overdue is no pose goal.
        advance = self._advance(due, ok, dt, p.max_overdue_s, has_goal=~is_repose & holding)

        # Pose goals: repose when reached (at a command's end, or at once); reorient when its hold
        # command ends.
        held = holding & contact_ok if p.goal_requires_contact else holding
        if p.goal_requires_lift:
            held = held & in_air
        repose_reached = pose_ok & held & ok if p.repose_goal_per_command else pose_ok & held
        reached = torch.where(is_repose, repose_reached, ok & holding)
        self.goal_reached.copy_(reached.float())
        self.metrics["goals_reached"] += self.goal_reached
        self.metrics["pose_goals_reached"] += self.goal_reached
        # Reorient asks for the next turn when a detach command ends and a hold begins.
        starts_hold = advance & ~is_repose & ~holding
        self.turns += starts_hold.float()
        # ... and regrasps when a hold ends: the detach command's reach targets the new points.
        ends_hold = advance & ~is_repose & holding
        # The errors a goal ends with, before its target moves on: per turn, a reorient error
        # comparable across policies (the all-steps mean also counts turns in progress).
        self.goal_ended.copy_(ends_hold | (is_repose & reached))
        self.goal_end_pos_error.copy_(pos_err)
        self.goal_end_rot_error.copy_(rot_err)
        heading = self.heading
        masked_assign_(self.grasp_yaw, ends_hold, self._grasp_yaw_for(heading))
        self._advance_repose(is_repose & reached)
        self._plan_turn(starts_hold, heading)
        self.row += advance.long()
        self._draw_duration(advance, p.command_duration)
        self._refresh()

    def reset(self, env_mask: torch.Tensor) -> None:
        self._reset_metrics(env_mask)
        new_task = torch.multinomial(self._task_probs, self.num_envs, replacement=True)
        held = self._hold_at_start & env_mask
        masked_assign_(self.task, env_mask, torch.where(held, TASKS.index("repose"), new_task))
        self.row.masked_fill_(env_mask, 0)
        self.row.add_(held.long())          # row 1: the first hold (repose row 0 approaches)
        self._hold_at_start.masked_fill_(env_mask, False)
        self.overdue.masked_fill_(env_mask, 0.0)
        self.turns.masked_fill_(env_mask, 0.0)
        self.goal_ended.masked_fill_(env_mask, False)
        # Reorient plans from the object's heading and place as the reset left them: the rest pose
        # unless a reset event moved it (e.g. mdp.reset_object_pose_uniform). Its turns stay there,
        # at the rest height; repose targets stay relative to the rest pose.
        heading = self.heading
        masked_assign_(self.grasp_yaw, env_mask, self._grasp_yaw_for(heading) * (self.task == 1))
        rest_pos, _ = self._rest()
        masked_assign_(self.reorient_pos, env_mask[:, None], torch.cat([self.object.pos_w[:, :2], rest_pos[:, 2:]], dim=1))
        # Repose: two targets from the bank. Reorient: the object as it stands until the first hold,
        # then one turn from there.
        as_is, first_turn = self._turns_from(heading - self.params.reorient_angle)
        (pos, quat), (next_pos, next_quat) = self._repose_target(), self._repose_target()
        r = (self.task == 0)[:, None]
        self._set_targets(env_mask, torch.where(r, pos, self.reorient_pos), torch.where(r, quat, as_is),
                          torch.where(r, next_pos, self.reorient_pos), torch.where(r, next_quat, first_turn))
        self._draw_duration(env_mask, self.params.command_duration)

    def refresh(self) -> None:
        self._refresh()

    def episode_metrics(self) -> dict[str, torch.Tensor]:
        out = super().episode_metrics()
        steps = self._steps.clamp(min=1)
        out["object_pos_error"] = self.metrics["object_pos_error"] / steps
        out["object_rot_error"] = self.metrics["object_rot_error"] / steps
        # Share of the steps with the object off the table (held up, or falling).
        out["object_in_air"] = self.metrics["object_in_air"] / steps
        out["pose_goals_reached"] = self.metrics["pose_goals_reached"].clone()
        return out

    TARGET_COLOUR = (0.2, 0.9, 0.3, 0.35)
    """The object's target pose: a translucent green box of the object's extents (as in the paper's figures)."""

    def debug_markers(self, env_id: int) -> list:
        """The hands' contact goals (see the base class) and the object's target pose."""
        from contact_explicit.viz import Marker

        return [*super().debug_markers(env_id),
                Marker(self.target_pos[env_id].tolist(), 0.02, self.TARGET_COLOUR,
                       half_extents=self.object.cfg.half_extents, quat=self.target_quat[env_id].tolist())]
