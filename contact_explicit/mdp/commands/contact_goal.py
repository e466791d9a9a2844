"""Contact-goal command: where and when each end-effector must touch the world.

Per environment and end-effector ``e`` the command holds the next two contact locations
``p_1, p_2`` (world frame), the next two contact indicators ``I_1, I_2``, the duration ``S`` of
the current contact command and the time left ``s``. Phases follow the paper:

    hold    if I_1 = 1
    reach   if I_1 = 0 and s <= delta
    detach  if I_1 = 0 and s >  delta

The plan is a gait (cyclic indicator rows, ``cfg/gaits.yaml``) laid out as footholds: a base
path from a stride length, stance widths, a heading or a yaw rate, and per-foot offsets, all
sampled per environment at start-up (optionally per reset). Row ``n`` of the plan (an absolute
counter) lasts one command duration; the plan advances one row when ``s`` has run out and the
advance rule holds (desired contact achieved, base over the footholds); a goal reached that way
earns the progress bonus. A plan that stays overdue for ``max_overdue_s`` advances anyway, so
a policy that cannot make the contact is not stuck forever.

Tensors are ``(num_envs, num_ee, ...)``; nothing loops over environments or end-effectors.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import torch

from contact_explicit.managers.command_manager import CommandTerm
from contact_explicit.mdp.commands.gaits import GaitTable
from contact_explicit.utils.batched import masked_assign_, sample_uniform
from contact_explicit.utils.config import ConfigError
from contact_explicit.utils.math import quat_apply_inverse, rotate_z, yaw_from_quat


def foothold_positions(n_land: torch.Tensor, theta0: torch.Tensor, origin: torch.Tensor, heading: torch.Tensor,
                       yaw_rate: torch.Tensor, stride: torch.Tensor, rows_per_cycle: torch.Tensor,
                       row_time: float, foot_local: torch.Tensor, height: float,
                       terrain_height=None) -> torch.Tensor:
    """Footholds of plan rows ``n_land`` (num_envs, num_ee) as world positions (num_envs, num_ee, 3).

    The base reference moves ``stride / rows_per_cycle`` per row along ``theta + heading`` while
    its yaw ``theta`` turns by ``yaw_rate * row_time`` per row; a foothold is the base reference
    of its landing row plus the foot's local position (num_envs, num_ee, 2) rotated by that yaw.
    The sum over rows has the closed form ``sin(n d/2) / sin(d/2)`` (``n`` for d -> 0), valid for
    negative rows too (footholds placed before the plan started). The foothold height is
    ``height`` above ``terrain_height(xy)`` (a callable; None is flat ground at z = 0).
    """
    n = n_land.float()
    dtheta = (yaw_rate * row_time)[:, None]                      # (N, 1)
    half = 0.5 * dtheta
    small = half.abs() < 1e-6
    ratio = torch.where(small, n, torch.sin(n * half) / torch.where(small, torch.ones_like(half), torch.sin(half)))
    step = (stride / rows_per_cycle.float())[:, None]            # (N, 1) m per row
    ang = (theta0 + heading)[:, None] + (n - 1.0) * half          # (N, E)
    base_xy = origin[:, None, :] + (step * ratio)[..., None] * torch.stack([torch.cos(ang), torch.sin(ang)], dim=-1)
    theta = theta0[:, None] + dtheta * n                          # (N, E)
    xy = base_xy + rotate_z(foot_local[..., :2], theta)
    z = torch.full_like(xy[..., 0], height)
    if terrain_height is not None:
        z = z + terrain_height(xy)
    return torch.cat([xy, z[..., None]], dim=-1)


def lateral_gaps(foot_local: torch.Tensor, side: torch.Tensor, pair: torch.Tensor, num_pairs: int) -> torch.Tensor:
    """Left-right distance between the footholds of each pair, (num_envs, num_pairs).

    ``foot_local`` (num_envs, num_ee, 2) are footholds in the plan's base-yaw frame (y to the
    left); ``side`` (num_ee,) is +1 for a left end-effector, -1 for a right one; ``pair``
    (num_ee,) its pair index. A pair's gap is its lowest left y minus its highest right y:
    negative where the footholds cross.
    """
    y = foot_local[..., 1]
    return torch.stack([y[:, (pair == k) & (side > 0)].min(dim=1).values - y[:, (pair == k) & (side < 0)].max(dim=1).values
                        for k in range(num_pairs)], dim=1)


def contact_phases(indicator: torch.Tensor, time_left: torch.Tensor, delta: float) -> dict[str, torch.Tensor]:
    """Reach / hold / detach masks (num_envs, num_ee) from ``I_1`` (num_envs, num_ee) and ``s`` (num_envs,)."""
    late = (time_left <= delta)[:, None]
    return {"hold": indicator, "reach": ~indicator & late, "detach": ~indicator & ~late}


class ContactGoalBase(CommandTerm):
    """What every contact-goal command exposes, whatever plans its goals (gaits, objects).

    Subclasses fill ``indicator``/``next_indicator`` (I_1, I_2), ``location``/``next_location``
    (p_1, p_2, world frame), ``time_left_contact`` (s), ``duration`` (S) and ``goal_reached``;
    this class derives phases, base-frame locations, tracking metrics and debug markers.
    """

    #: Duration-independent reach window (s); subclasses read it from their params.
    delta: float

    def _init_goal_buffers(self, num_ee: int) -> None:
        N, dev = self.num_envs, self.device
        self.indicator = torch.zeros(N, num_ee, dtype=torch.bool, device=dev)
        """I_1: contact wanted now, (num_envs, num_ee)."""
        self.next_indicator = torch.zeros(N, num_ee, dtype=torch.bool, device=dev)
        """I_2: contact wanted after the next switch, (num_envs, num_ee)."""
        self.location = torch.zeros(N, num_ee, 3, device=dev)
        """p_1: contact location of the current goal, world frame, (num_envs, num_ee, 3)."""
        self.next_location = torch.zeros(N, num_ee, 3, device=dev)
        """p_2: contact location after the next switch, world frame, (num_envs, num_ee, 3)."""
        self.duration = torch.zeros(N, device=dev)
        """Duration S of the current contact command (s), (num_envs,)."""
        self.time_left_contact = torch.zeros(N, device=dev)
        """Time left s in the current contact command (s), (num_envs,); negative while overdue."""
        self.goal_reached = torch.zeros(N, device=dev)
        """1 where a goal was reached (the plan advanced by its rule) this step, (num_envs,)."""
        self.goal_missed = torch.zeros(N, device=dev)
        """1 where a goal was given up this step (its command moved on overdue, without the goal),
        (num_envs,): it ends a streak of goals in a row (see ``rl.evaluate``)."""
        self.overdue = torch.zeros(N, device=dev)
        """Time the current contact command has been due without advancing (s), (num_envs,)."""
        self.advanced = torch.zeros(N, dtype=torch.bool, device=dev)
        """Where the contact command moved on to the next switch this step (its rule, or overdue),
        (num_envs,) bool."""
        self.metrics = {k: torch.zeros(N, device=dev) for k in
                        ("contact_location_error", "hamming_distance", "goals_reached")}
        self._loc_count = torch.zeros(N, device=dev)

    def _contacts_match_plan(self, swing_up: bool = True) -> torch.Tensor:
        """Whether every end-effector's actual contact equals I_1, (num_envs,) bool; with
        ``swing_up`` False only those wanted down (I_1 = 1) are checked."""
        contact = self.env.robot.ee_contact
        match = contact == self.indicator if swing_up else contact | ~self.indicator
        return match.all(dim=1)

    def _advance(self, due: torch.Tensor, ok: torch.Tensor, dt: float, max_overdue_s: float,
                 has_goal: torch.Tensor | None = None) -> torch.Tensor:
        """Contact commands that move on, (num_envs,) bool: those whose rule ``ok`` holds, and those
        due for ``max_overdue_s`` without it (no goal); the others that are due count overdue time.
        A forced one sets ``goal_missed`` where the command carries a goal (``has_goal``, (num_envs,)
        bool; None: every command does)."""
        forced = due & ~ok & (self.overdue >= max_overdue_s)
        advance = ok | forced
        self.advanced.copy_(advance)
        self.goal_missed.copy_((forced if has_goal is None else forced & has_goal).float())
        # Overdue time grows while a due switch waits, and restarts at 0 otherwise.
        self.overdue.add_(dt).mul_(due & ~advance)
        return advance

    def _draw_duration(self, mask: torch.Tensor, rng: tuple[float, float]) -> None:
        lo, hi = rng
        new = sample_uniform(lo, hi, self.num_envs, self.device)
        masked_assign_(self.duration, mask, new)
        masked_assign_(self.time_left_contact, mask, new)

    def eval_groups(self) -> tuple[torch.Tensor, list[str]] | None:
        """Per-environment group id (num_envs,) and the group names, so that evaluation can report
        metrics per gait or per task; None when the command has no groups."""
        return None

    @property
    def phases(self) -> dict[str, torch.Tensor]:
        """Reach / hold / detach masks, (num_envs, num_ee) bool each."""
        return contact_phases(self.indicator, self.time_left_contact, self.delta)

    @property
    def command(self) -> torch.Tensor:
        """(num_envs, num_ee, 8): I_1, I_2, p_1 (world), p_2 (world)."""
        return torch.cat([self.indicator[..., None].float(), self.next_indicator[..., None].float(),
                          self.location, self.next_location], dim=-1)

    def locations_b(self) -> tuple[torch.Tensor, torch.Tensor]:
        """p_1 and p_2 relative to the base, in the base frame, (num_envs, num_ee, 3) each."""
        robot = self.env.robot
        q = robot.root_quat_w[:, None, :].expand(-1, robot.num_ee, -1)
        base = robot.root_pos_w[:, None, :]
        return quat_apply_inverse(q, self.location - base), quat_apply_inverse(q, self.next_location - base)

    def _reset_metrics(self, env_mask: torch.Tensor) -> None:
        for v in self.metrics.values():
            v.masked_fill_(env_mask, 0.0)
        self._loc_count.masked_fill_(env_mask, 0.0)
        self._steps.masked_fill_(env_mask, 0.0)
        self.goal_reached.masked_fill_(env_mask, 0.0)
        self.goal_missed.masked_fill_(env_mask, 0.0)
        self.advanced.masked_fill_(env_mask, False)

    def _update_metrics(self) -> None:
        robot = self.env.robot
        contact = robot.ee_contact
        acted = self._acted
        both = self.indicator & contact & acted[:, None]
        err = (self.location - robot.ee_pos_w).norm(dim=-1)
        self.metrics["contact_location_error"] += (err * both).sum(dim=1)
        self._loc_count += both.float().sum(dim=1)
        self.metrics["hamming_distance"] += (self.indicator != contact).float().mean(dim=1) * acted

    def episode_metrics(self) -> dict[str, torch.Tensor]:
        steps = self._steps.clamp(min=1)
        return {
            "contact_location_error": self.metrics["contact_location_error"] / self._loc_count.clamp(min=1),
            "hamming_distance": self.metrics["hamming_distance"] / steps,
            "goals_reached": self.metrics["goals_reached"].clone(),
        }

    PHASE_COLOURS = {"hold": (0.1, 0.8, 0.2, 0.9), "reach": (1.0, 0.8, 0.0, 0.9), "detach": (0.2, 0.4, 1.0, 0.9)}

    def debug_markers(self, env_id: int) -> list:
        """Markers (``contact_explicit.viz.Marker``) of env ``env_id``'s goals: p_1 coloured by
        phase, p_2 small and faint."""
        from contact_explicit.viz import Marker

        phases = {k: v[env_id].tolist() for k, v in self.phases.items()}
        p1, p2 = self.location[env_id].tolist(), self.next_location[env_id].tolist()
        out = []
        for e in range(len(p1)):
            phase = next(k for k in ("hold", "reach", "detach") if phases[k][e])
            out.append(Marker(p1[e], 0.03, self.PHASE_COLOURS[phase]))
            out.append(Marker(p2[e], 0.015, (0.8, 0.8, 0.8, 0.5)))
        return out


class ContactGoalCommand(ContactGoalBase):
    """Contact goals for every end-effector of the robot (see module docstring)."""

    @dataclass
    class Params:
        gaits: list[str] = ("trot",)
        """Gaits drawn per environment (names in cfg/gaits.yaml)."""
        gait_weights: list[float] | None = None
        """Relative probability of each gait; None is uniform."""
        command_duration: tuple[float, float] = (0.34, 0.36)
        """Duration S of each contact command (s), drawn per command."""
        delta: float = 0.1
        """Reach window: the last ``delta`` seconds of an air command are the reach phase (s)."""
        stride_length: tuple[float, float] = (0.0, 0.3)
        """Distance each foot advances per gait cycle (m)."""
        stance_width: tuple[float, float] = (0.1, 0.3)
        """Distance between left and right footholds (m), drawn per front/hind pair."""
        foot_x: list[float] | None = None
        """Nominal longitudinal foothold of each end-effector in the base frame (m); None takes the
        end-effectors' positions at the robot's default joint pose."""
        foot_side: list[int] = (1, -1, 1, -1)
        """+1 for a left end-effector, -1 for a right one."""
        foot_pair: list[int] = (0, 0, 1, 1)
        """Which stance width (pair index) each end-effector uses."""
        foot_offset: tuple[float, float] = (-0.15, 0.15)
        """Per-foot longitudinal and lateral offsets (m), drawn per environment."""
        heading: tuple[float, float] = (-math.pi, math.pi)
        """Direction of travel relative to the robot's initial yaw (rad)."""
        yaw_rate: tuple[float, float] = (-math.pi, math.pi)
        """Yaw rate of curved plans (rad/s)."""
        curved_fraction: float = 0.5
        """Fraction of environments following a curved path (the others go straight)."""
        max_stance_turn: float | None = None
        """Largest turn of a curved plan while a foot stands (rad): each gait's yaw rates are scaled
        down so that the rate's bound x command time x the gait's longest stance stays below it;
        None keeps the sampled rates whatever the gait (the paper's way). With ``switch_gait`` a
        plan keeps the scale of the gait it was drawn for."""
        min_lateral_gap: float | None = None
        """Smallest left-right distance between the two footholds of a pair after the offsets (m):
        where the drawn offsets bring them closer (or across), both move apart symmetrically to this
        gap. None keeps the drawn offsets (the paper's way), which cross in about 15% of plans; a
        narrow or crossed pair is where most unpushed falls happen (docs/results.md, 33rd session).
        Needs a left and a right end-effector in every pair."""
        resample_plan_on_reset: bool = False
        """Draw a new plan (gait and geometry) at every reset instead of once at start-up."""
        switch_gait: bool = False
        """Draw a new gait when the resampling timer fires (switching gaits inside an episode)."""
        advance_requires_contact: bool = True
        """Advance only when every end-effector's actual contact equals I_1."""
        advance_swing_up: bool = True
        """With ``advance_requires_contact``, also ask the feet with I_1 = 0 to be up at the switch
        (the paper's rule as read here); False checks only the feet meant to be down, so a swing
        foot that landed early in the reach window holds no switch back, but nothing then makes a
        swing foot leave the ground (docs/results.md, 23rd and 28th sessions)."""
        progress_threshold: float | None = 0.3
        """Advance only when the base (on the ground) is within this distance of the footholds' centre (m)."""
        max_overdue_s: float = 1.0
        """Advance anyway (no bonus) after the plan has waited this long (s)."""
        contact_height: float | None = None
        """Height of the end-effector site above the terrain in contact (m); None uses the contact geom's radius."""

    def __init__(self, env, cfg, name=""):
        super().__init__(env, cfg, name)
        p = self.params
        robot = env.robot
        E = robot.num_ee
        for field_name in ("foot_x", "foot_side", "foot_pair"):
            if getattr(p, field_name) is not None and len(getattr(p, field_name)) != E:
                raise ConfigError(f"{name}.params.{field_name} needs one value per end-effector "
                                  f"({E}: {', '.join(robot.ee_names)}), got {list(getattr(p, field_name))}")
        self.gait_table = GaitTable.build(list(p.gaits), E, self.device)
        weights = p.gait_weights or [1.0] * len(p.gaits)
        if len(weights) != len(p.gaits) or min(weights) < 0 or sum(weights) <= 0:
            raise ConfigError(f"{name}.params.gait_weights must be {len(p.gaits)} non-negative values, got {weights}")
        self._gait_probs = torch.tensor(weights, dtype=torch.float32, device=self.device)
        if p.contact_height is None:
            sizes = env.sim.mj_model.geom_size[robot.ee_geom_ids, 0]
            self.height = float(sizes.mean())
        else:
            self.height = p.contact_height
        self.row_time = 0.5 * (p.command_duration[0] + p.command_duration[1])
        # Per gait: the factor on its yaw rates. A crawl foot stands three rows, a trot foot one, so
        # at the same yaw rate a crawl plan turns three times as far under a planted foot.
        self._yaw_scale = torch.ones(len(p.gaits), device=self.device)
        if p.max_stance_turn is not None:
            if not p.max_stance_turn > 0:
                raise ConfigError(f"{name}.params.max_stance_turn must be > 0 (rad) or null, got {p.max_stance_turn}")
            peak = max(abs(p.yaw_rate[0]), abs(p.yaw_rate[1]))
            turn = peak * self.row_time * self.gait_table.stance_rows.float()
            self._yaw_scale = (p.max_stance_turn / turn.clamp(min=1e-9)).clamp(max=1.0)
        N, dev = self.num_envs, self.device
        if p.foot_x is None:
            self._foot_x = robot.default_ee_pos_b[:, 0].clone()
        else:
            self._foot_x = torch.tensor(p.foot_x, dtype=torch.float32, device=dev)
        self._foot_side = torch.tensor(p.foot_side, dtype=torch.float32, device=dev)
        self._foot_pair = torch.tensor(p.foot_pair, dtype=torch.long, device=dev)
        num_pairs = int(self._foot_pair.max()) + 1
        if p.min_lateral_gap is not None:
            if not p.min_lateral_gap >= 0:
                raise ConfigError(f"{name}.params.min_lateral_gap must be >= 0 (m) or null, got {p.min_lateral_gap}")
            sides = [{s for s, k in zip(p.foot_side, p.foot_pair) if k == pair} for pair in range(num_pairs)]
            if any(not (1 in s and -1 in s) for s in sides):
                raise ConfigError(f"{name}.params.min_lateral_gap needs a left and a right end-effector in every "
                                  f"pair, got foot_pair {list(p.foot_pair)} with foot_side {list(p.foot_side)}")

        # Plan geometry, per environment.
        self.gait = torch.zeros(N, dtype=torch.long, device=dev)
        self.theta0 = torch.zeros(N, device=dev)
        self.origin = torch.zeros(N, 2, device=dev)
        self.heading = torch.zeros(N, device=dev)
        self.yaw_rate = torch.zeros(N, device=dev)
        self.stride = torch.zeros(N, device=dev)
        self.width = torch.zeros(N, num_pairs, device=dev)
        self.offsets = torch.zeros(N, E, 2, device=dev)
        # Plan progress.
        self.row = torch.zeros(N, dtype=torch.long, device=dev)
        """Absolute plan row n, (num_envs,)."""
        self.delta = p.delta
        self._init_goal_buffers(E)
        all_envs = torch.ones(N, dtype=torch.bool, device=dev)
        self._sample_plan(all_envs)

    # ---------------------------------------------------------------------------------------
    # Sampling
    # ---------------------------------------------------------------------------------------

    def eval_groups(self) -> tuple[torch.Tensor, list[str]]:
        """Each environment's gait."""
        return self.gait, self.gait_table.names

    def _uniform(self, rng: tuple[float, float], *shape) -> torch.Tensor:
        return sample_uniform(rng[0], rng[1], (self.num_envs, *shape), self.device)

    def _sample_gait(self, mask: torch.Tensor) -> None:
        new = torch.multinomial(self._gait_probs, self.num_envs, replacement=True)
        masked_assign_(self.gait, mask, new)

    def _sample_plan(self, mask: torch.Tensor) -> None:
        """Gait and plan geometry for the environments in ``mask``."""
        p = self.params
        self._sample_gait(mask)
        m1, m3 = mask[:, None], mask[:, None, None]
        masked_assign_(self.heading, mask, self._uniform(p.heading))
        curved = torch.rand(self.num_envs, device=self.device) < p.curved_fraction
        masked_assign_(self.yaw_rate, mask, self._uniform(p.yaw_rate) * curved * self._yaw_scale[self.gait])
        masked_assign_(self.stride, mask, self._uniform(p.stride_length))
        masked_assign_(self.width, m1, self._uniform(p.stance_width, self.width.shape[1]))
        masked_assign_(self.offsets, m3, self._uniform(p.foot_offset, *self.offsets.shape[1:]))
        if p.min_lateral_gap is not None:
            self._widen_pairs(mask, p.min_lateral_gap)

    def _widen_pairs(self, mask: torch.Tensor, min_gap: float) -> None:
        """Move each pair's lateral offsets apart, symmetrically, where the pair's footholds are
        closer than ``min_gap`` left to right; the environments in ``mask`` only."""
        push = 0.5 * (min_gap - self.pair_gaps()).clamp(min=0.0) * mask[:, None]      # (N, num_pairs)
        self.offsets[..., 1] += self._foot_side * push[:, self._foot_pair]

    # ---------------------------------------------------------------------------------------
    # Plan
    # ---------------------------------------------------------------------------------------

    @property
    def foot_local(self) -> torch.Tensor:
        """Foot positions relative to the base reference, base-yaw frame, (num_envs, num_ee, 2)."""
        y = self._foot_side * 0.5 * self.width[:, self._foot_pair]
        return torch.stack([self._foot_x.expand_as(y), y], dim=-1) + self.offsets

    def pair_gaps(self) -> torch.Tensor:
        """Left-right distance between each pair's footholds, (num_envs, num_pairs); negative where they cross."""
        return lateral_gaps(self.foot_local, self._foot_side, self._foot_pair, self.width.shape[1])

    def base_over_footholds(self) -> torch.Tensor:
        """The progress rule: the base within ``progress_threshold`` of the current footholds'
        centre, (num_envs,) bool; all True without a threshold."""
        threshold = self.params.progress_threshold
        if threshold is None:
            return torch.ones(self.num_envs, dtype=torch.bool, device=self.device)
        centre = self.location[..., :2].mean(dim=1)
        return (self.env.robot.root_pos_w[:, :2] - centre).norm(dim=1) < threshold

    def _refresh(self) -> None:
        """Recompute I_1, I_2, p_1, p_2 from the plan row (all environments)."""
        t = self.gait_table
        R = t.num_rows[self.gait]                                   # (N,)
        k1 = torch.remainder(self.row, R)
        k2 = torch.remainder(self.row + 1, R)
        self.indicator.copy_(t.rows[self.gait, k1])
        self.next_indicator.copy_(t.rows[self.gait, k2])
        land1 = self.row[:, None] + t.landing[self.gait, k1]
        land2 = (self.row + 1)[:, None] + t.landing[self.gait, k2]
        # Both goals in one pass: (N, 2E) landing rows against the feet's layout twice.
        E = land1.shape[1]
        both = foothold_positions(torch.cat([land1, land2], dim=1), self.theta0, self.origin, self.heading,
                                  self.yaw_rate, self.stride, R, self.row_time, self.foot_local.repeat(1, 2, 1),
                                  self.height, self.env.terrain_height)
        self.location.copy_(both[:, :E])
        self.next_location.copy_(both[:, E:])

    # ---------------------------------------------------------------------------------------
    # Manager hooks
    # ---------------------------------------------------------------------------------------

    def compute(self, dt: float) -> None:
        p = self.params
        self._measure_step()
        self._update_metrics()
        self.time_left_contact.sub_(dt)
        due = self.time_left_contact <= 0.0
        ok = due.clone()
        if p.advance_requires_contact:
            ok &= self._contacts_match_plan(swing_up=p.advance_swing_up)
        if p.progress_threshold is not None:
            ok &= self.base_over_footholds()
        advance = self._advance(due, ok, dt, p.max_overdue_s)
        self.goal_reached.copy_(ok.float())
        self.metrics["goals_reached"] += self.goal_reached
        self.row += advance.long()
        self._draw_duration(advance, p.command_duration)
        if p.switch_gait:
            self.time_left.sub_(dt)
            expired = self.time_left <= 0.0
            self._draw_time(expired)
            self._sample_gait(expired)
        self._refresh()

    def reset(self, env_mask: torch.Tensor) -> None:
        self._reset_metrics(env_mask)
        if self.params.resample_plan_on_reset:
            self._sample_plan(env_mask)
        robot = self.env.robot
        # The plan starts where the robot stands, oriented with its yaw.
        masked_assign_(self.origin, env_mask[:, None], robot.root_pos_w[:, :2])
        masked_assign_(self.theta0, env_mask, yaw_from_quat(robot.root_quat_w))
        self.row.masked_fill_(env_mask, 0)
        self.overdue.masked_fill_(env_mask, 0.0)
        self._draw_duration(env_mask, self.params.command_duration)
        self._draw_time(env_mask)

    def refresh(self) -> None:
        self._refresh()

    def _resample(self, env_mask: torch.Tensor) -> None:
        self._sample_gait(env_mask)
