"""Deterministic policy evaluation: task metrics averaged over a rollout.

Two kinds of metrics come out of :func:`evaluate`:

* Everything the environment logs in ``extras["log"]``. Episode statistics (keys starting with
  ``Episode`` or ``Metrics/``: ``Episode_Reward/...``, ``Episode_Termination/...``,
  ``Metrics/<command>/<metric>``) are means over the episodes that finished in a log window, so
  they are averaged weighted by the number of episodes of each window; other keys (e.g.
  ``Sim/overflow_worlds``, ``Curriculum/...``) are plain means over log events. New tasks'
  metrics therefore show up without changes here.
* Direct per-step measurements that do not wait for episodes to end: for every
  :class:`~contact_explicit.mdp.commands.velocity.UniformVelocityCommand`, the planar velocity
  error ``velocity_error_xy`` (m/s) and ``yaw_rate_error`` (rad/s); for every
  :class:`~contact_explicit.mdp.commands.ContactGoalBase`, ``hamming_distance`` (desired vs
  actual contact, per foot and step), ``hamming_distance_per_command`` (per foot and contact
  command: a foot deviates in a command when its contact differed from the wanted one for at least
  half of that command's steps, so a late lift-off or an early landing alone does not count; over
  the ``measured_commands``, those begun and ended while measured) and ``contact_location_error``
  (m, feet wanted and touching),
  and for object-pose goals ``object_pos_error`` (m) and ``object_rot_error`` (rad), means over
  every step (goals in progress included), and the errors each goal ends with (a reorient turn
  made or given up, a repose target reached), ``object_{pos,rot}_error_at_goal_end`` with their
  standard errors (``..._se``) over the ``goal_ends``;
  plus ``fall_rate`` (share of finished episodes that ended by a failure, not a time-out),
  ``fall_fraction_started`` (falls per episode started, unfinished ones counted as not fallen)
  and ``episodes``. Contact-goal commands with groups (``eval_groups()``: the gait of each env, or
  the bimanual task) also get these per group, keyed ``<group>/<metric>`` (e.g.
  ``trot/hamming_distance``, ``reorient/object_rot_error``, ``bound/fall_rate``).
* Per-episode statistics of contact-goal commands, over the episodes that ended during the
  rollout (``measured_episodes``), overall and per group: ``<metric>_episode_mean`` and
  ``<metric>_episode_se`` (standard error of the mean over episodes) of each episode's mean
  Hamming distance, contact-location error, object position and rotation error, and of its
  number of goals reached and of its longest streak of goals in a row (``longest_goal_streak``:
  a goal the command gives up, ``goal_missed``, e.g. a reorient turn not made in time, ends a
  streak); ``goals_at_least_<k>_share`` and ``goal_streak_at_least_<k>_share``, the shares of
  episodes that reached at least ``k`` goals, and ``k`` in a row (``goals_at_least``, default 4).

Usage::

    policy = runner.get_inference_policy(device=env.device)
    metrics = evaluate(env, policy, steps=1000)
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import torch
from tensordict import TensorDict

from contact_explicit.mdp.commands.contact_goal import ContactGoalBase
from contact_explicit.mdp.commands.velocity import UniformVelocityCommand

__all__ = ["EPISODE_LOG_PREFIXES", "Evaluator", "count_command_deviations", "evaluate", "is_episode_metric"]

#: ``extras["log"]`` keys with these prefixes are per-episode means (weighted by episode count).
EPISODE_LOG_PREFIXES: tuple[str, ...] = ("Episode", "Metrics/")

Policy = Callable[[TensorDict], torch.Tensor]


def is_episode_metric(key: str) -> bool:
    """Whether :meth:`Evaluator.result`'s ``key`` is taken over finished episodes only (an episode
    mean or share, a fall rate, an episode log), so that a rollout shorter than an episode reports
    it for the episodes cut short, its failures, alone."""
    leaf = key.rsplit("/", 1)[-1]
    return (key.startswith(EPISODE_LOG_PREFIXES) or leaf in ("fall_rate", "episodes", "measured_episodes")
            or leaf.endswith(("_episode_mean", "_episode_se", "_share")))


class Evaluator:
    """Steps ``env`` with ``policy`` and accumulates metrics on the env's device.

    Args:
        env: a :class:`~contact_explicit.envs.manager_based_rl_env.ManagerBasedRlEnv` (or any
            env with the same attributes).
        policy: maps observations to actions deterministically and has ``reset(dones)``
            (an rsl-rl inference policy).
        warmup_steps: direct per-step measurements start after this many steps (lets the
            recurrent state and the initial transient settle).
        min_episode_steps: steps right after a reset (``episode_length_buf`` below this) are left
            out of the direct measurements: the robot is still landing from its reset pose.

    Sets ``env.cfg.log_interval = 1`` so every step's episode statistics can be weighted by that
    step's number of finished episodes; :meth:`close` restores it. Call :meth:`start` (resets env
    and policy), then :meth:`step` repeatedly; :meth:`result` may be called at any time.

    Steps run under ``torch.inference_mode`` (as rsl-rl's rollouts do). Env buffers that are
    reassigned during a step (e.g. a command's ``time_left``) become inference tensors, so step
    the env under inference mode afterwards too.
    """

    #: Rows of the per-group sums: valid env-steps, Hamming sum, contact-location error sum and
    #: count, object position and rotation error sums, finished episodes, falls.
    GROUP_SUMS = ("steps", "hamming", "loc_err", "loc_count", "pos_err", "rot_err", "episodes", "falls")

    #: Per-episode metrics whose mean and standard error over finished episodes are reported.
    EPISODE_METRICS = ("hamming_distance", "contact_location_error", "object_pos_error", "object_rot_error",
                       "goals_reached", "longest_goal_streak")

    def __init__(self, env: Any, policy: Policy, warmup_steps: int = 50, min_episode_steps: int = 25,
                 goals_at_least: int = 4):
        if warmup_steps < 0:
            raise ValueError(f"warmup_steps must be >= 0, got {warmup_steps}")
        self.env = env
        self.policy = policy
        self.warmup_steps = int(warmup_steps)
        self.min_episode_steps = int(min_episode_steps)
        self.steps_done = 0
        self.goals_at_least = int(goals_at_least)
        self._saved_log_interval = env.cfg.log_interval
        device = env.device
        zero = lambda: torch.zeros((), dtype=torch.float64, device=device)  # noqa: E731

        self.velocity_terms: dict[str, UniformVelocityCommand] = {
            name: term for name, term in env.command_manager.terms.items() if isinstance(term, UniformVelocityCommand)
        }
        # Per velocity term: summed xy error, summed yaw error; one shared count of valid samples.
        self._vel_sums = {name: (zero(), zero()) for name in self.velocity_terms}
        self._vel_count = zero()
        self.goal_terms: dict[str, ContactGoalBase] = {
            name: term for name, term in env.command_manager.terms.items() if isinstance(term, ContactGoalBase)
        }
        # Per contact-goal term: summed Hamming distance (per foot and step) over valid env-steps,
        # summed contact-location error and its count (feet wanted and touching).
        self._goal_sums = {name: (zero(), zero(), zero()) for name in self.goal_terms}
        # Object-pose goals (manipulation): summed position and rotation errors over valid env-steps.
        self._pose_sums = {name: (zero(), zero()) for name, t in self.goal_terms.items() if hasattr(t, "pos_error")}
        # ... and at each goal's end (terms with ``goal_ended``): per group and over all (last
        # column), the count, sum and sum of squares of the position and rotation errors, (5, groups + 1).
        self._end_sums: dict[str, torch.Tensor] = {}
        self._goal_steps = zero()
        # Per group (gait or task) of each contact-goal term with groups: a (len(GROUP_SUMS), groups)
        # block of sums, in GROUP_SUMS order.
        self._groups: dict[str, list[str]] = {}
        self._group_sums: dict[str, torch.Tensor] = {}
        for name, term in self.goal_terms.items():
            groups = term.eval_groups()
            if groups is not None and len(groups[1]) > 1:
                self._groups[name] = list(groups[1])
                self._group_sums[name] = torch.zeros(len(self.GROUP_SUMS), len(groups[1]),
                                                     dtype=torch.float64, device=device)
            if hasattr(term, "goal_ended"):
                self._end_sums[name] = torch.zeros(5, len(self._groups.get(name, ())) + 1,
                                                   dtype=torch.float64, device=device)
        # Per contact command in progress, (num_envs, num_ee + 2): steps each end-effector's contact
        # differed from I_1, measured steps, and 1 where the command began while measured; and over
        # the commands closed, per group and over all (last column), (2, groups + 1): deviating
        # end-effector-commands and end-effector-commands.
        self._cmd_run = {name: torch.zeros(env.num_envs, term.indicator.shape[1] + 2, dtype=torch.float64,
                                           device=device) for name, term in self.goal_terms.items()}
        self._cmd_sums = {name: torch.zeros(2, len(self._groups.get(name, ())) + 1, dtype=torch.float64,
                                            device=device) for name in self.goal_terms}
        self._episodes = zero()
        self._falls = zero()
        # Per-episode statistics of each contact-goal term: running sums of the episode in progress,
        # (num_envs, 9) = valid steps, Hamming, location error and count, position and rotation error,
        # goals reached, current and longest streak of goals in a row; and over finished episodes, per
        # metric (EPISODE_METRICS, plus the shares with at least ``goals_at_least`` goals and goals in
        # a row) the count, sum and sum of squares of the episode values, per group and over all
        # (last column): (len(EPISODE_METRICS) + 2, 3, groups + 1).
        N = env.num_envs
        self._ep_run = {name: torch.zeros(N, 9, dtype=torch.float64, device=device) for name in self.goal_terms}
        self._ep_stats = {name: torch.zeros(len(self.EPISODE_METRICS) + 2, 3, len(self._groups.get(name, ())) + 1,
                                            dtype=torch.float64, device=device) for name in self.goal_terms}
        # extras["log"] accumulators: episode keys -> (sum of value * episodes, episodes);
        # other keys -> (sum of values, number of log events).
        self._log_sums: dict[str, tuple[torch.Tensor, torch.Tensor]] = {}
        self._obs: TensorDict | None = None

    # ------------------------------------------------------------------------------------

    def start(self) -> None:
        """Reset the environment and the policy's recurrent state; zero the accumulators' step count."""
        self.env.cfg.log_interval = 1
        self._obs = self.env.reset()
        self.policy.reset()  # type: ignore[attr-defined]  # dones=None: drop the hidden state
        self.steps_done = 0

    @torch.inference_mode()
    def step(self) -> None:
        """One deterministic policy step of every environment, accumulated into the metrics."""
        if self._obs is None:
            self.start()
        env = self.env
        actions = self.policy(self._obs)
        # The command the policy acted on: the env may resample it inside step(), and the
        # commands' own metrics also compare the pre-resampling command with the new velocity.
        commands = {name: term.command.clone() for name, term in self.velocity_terms.items()}
        goals = {name: (t.indicator.clone(), t.location.clone()) for name, t in self.goal_terms.items()}
        # Group of each env for the step it acts in (a reset may draw a new one).
        group_of = {name: self.goal_terms[name].eval_groups()[0].clone() for name in self._groups}
        obs, _, dones, extras = env.step(actions)
        self.policy.reset(dones)  # type: ignore[attr-defined]
        self._obs = obs
        self.steps_done += 1

        done = dones > 0
        n_done = done.sum().to(torch.float64)
        self._episodes += n_done
        # time_outs already excludes failures in the same step; a done env that did not time out fell.
        fell = done & env.termination_manager.terminated & ~extras["time_outs"].bool()
        self._falls += fell.sum()
        measure = self.steps_done > self.warmup_steps

        if measure and self.velocity_terms:
            # Reset envs have episode_length_buf 0 here, so they drop out too.
            valid = (env.episode_length_buf >= self.min_episode_steps).to(torch.float64)
            self._vel_count += valid.sum()
            robot = env.robot
            v_xy, w_z = robot.root_lin_vel_b[:, :2], robot.root_ang_vel_b[:, 2]
            for name, cmd in commands.items():
                xy_sum, yaw_sum = self._vel_sums[name]
                xy_sum += ((cmd[:, :2] - v_xy).norm(dim=1).to(torch.float64) * valid).sum()
                yaw_sum += ((cmd[:, 2] - w_z).abs().to(torch.float64) * valid).sum()

        if self.goal_terms:
            f64 = torch.float64
            valid = (env.episode_length_buf >= self.min_episode_steps) & measure
            self._goal_steps += valid.sum()
            contact, feet = env.robot.ee_contact, env.robot.ee_pos_w
            zeros = torch.zeros(env.num_envs, dtype=f64, device=env.device)
            for name, (wanted, location) in goals.items():
                term = self.goal_terms[name]
                differs = wanted != contact
                ham_e = differs.to(f64).mean(dim=1) * valid
                both = wanted & contact & valid[:, None]
                err_e = ((location - feet).norm(dim=-1).to(f64) * both).sum(dim=1)
                count_e = both.sum(dim=1).to(f64)
                ham, err, count = self._goal_sums[name]
                ham += ham_e.sum()
                err += err_e.sum()
                count += count_e.sum()
                pos_e = rot_e = zeros
                if name in self._pose_sums:
                    pos_e, rot_e = term.pos_error.to(f64) * valid, term.rot_error.to(f64) * valid
                    pos_sum, rot_sum = self._pose_sums[name]
                    pos_sum += pos_e.sum()
                    rot_sum += rot_e.sum()
                step = torch.stack([valid.to(f64), ham_e, err_e, count_e, pos_e, rot_e])  # (6, num_envs)
                # Columns: this env's group (if the term has groups), then "all".
                member = torch.ones(env.num_envs, 1, dtype=f64, device=env.device)
                if name in self._groups:
                    rows = torch.cat([step, done.to(f64)[None], fell.to(f64)[None]])  # GROUP_SUMS order
                    one_hot = torch.nn.functional.one_hot(group_of[name], len(self._groups[name])).to(f64)
                    self._group_sums[name] += rows @ one_hot
                    member = torch.cat([one_hot, member], dim=1)
                if name in self._end_sums:
                    ended = (term.goal_ended & valid).to(f64)
                    end_pos, end_rot = term.goal_end_pos_error.to(f64), term.goal_end_rot_error.to(f64)
                    rows = torch.stack([ended, ended * end_pos, ended * end_pos.square(),
                                        ended * end_rot, ended * end_rot.square()])  # (5, num_envs)
                    self._end_sums[name] += rows @ member
                self._close_commands(name, differs, valid, done, member)
                run = self._ep_run[name]
                reached = term.goal_reached.to(f64)
                run[:, :7] += torch.cat([step, reached[None]]).T
                run[:, 7].add_(reached).mul_(1.0 - term.goal_missed.to(f64))
                run[:, 8].clamp_(min=run[:, 7])
                self._close_episodes(name, done & (run[:, 0] > 0), member)
                run.masked_fill_(done[:, None], 0.0)

        for key, value in (extras.get("log") or {}).items():
            value = torch.as_tensor(value, device=env.device).to(torch.float64).mean()
            weighted = key.startswith(EPISODE_LOG_PREFIXES)
            if weighted:  # NaN when no episode ended this step; it then weighs nothing
                value = torch.nan_to_num(value, nan=0.0)
            acc = self._log_sums.get(key)
            if acc is None:
                acc = self._log_sums[key] = (torch.zeros_like(value), torch.zeros_like(value))
            acc[0].add_(value * n_done if weighted else value)
            acc[1].add_(n_done if weighted else 1.0)

    def _close_commands(self, name: str, differs: torch.Tensor, valid: torch.Tensor, done: torch.Tensor,
                        member: torch.Tensor) -> None:
        """Count this step into term ``name``'s contact commands in progress and add those that
        ended to its per-command sums (see :func:`count_command_deviations`)."""
        deviating, closed = count_command_deviations(self._cmd_run[name], differs, valid,
                                                     self.goal_terms[name].advanced, done)
        self._cmd_sums[name] += torch.stack([deviating, closed * differs.shape[1]]) @ member

    def _close_episodes(self, name: str, closed: torch.Tensor, member: torch.Tensor) -> None:
        """Add the episodes of term ``name`` that ended (``closed``, (num_envs,)) to its statistics;
        ``member`` (num_envs, groups + 1) says which columns each env counts in."""
        run = self._ep_run[name]
        steps = run[:, 0].clamp(min=1.0)
        has_loc = closed & (run[:, 3] > 0)
        k = self.goals_at_least
        values = torch.stack([run[:, 1] / steps, run[:, 2] / run[:, 3].clamp(min=1.0), run[:, 4] / steps,
                              run[:, 5] / steps, run[:, 6], run[:, 8],
                              (run[:, 6] >= k).to(run.dtype), (run[:, 8] >= k).to(run.dtype)])
        counted = torch.stack([closed, has_loc, *[closed] * 6]).to(run.dtype)  # (M, N)
        v = values * counted
        # (M, 3, N) @ (N, G+1): count, sum, sum of squares per metric and column.
        self._ep_stats[name] += torch.stack([counted, v, v * values], dim=1) @ member

    def result(self) -> dict[str, float]:
        """Metrics so far (NaN where nothing was measured yet, e.g. no finished episode)."""

        def ratio(num: torch.Tensor, den: torch.Tensor) -> float:
            d = float(den)
            return float(num) / d if d > 0 else math.nan

        out: dict[str, float] = {}
        single = len(self.velocity_terms) == 1
        for name, (xy_sum, yaw_sum) in self._vel_sums.items():
            suffix = "" if single else f"/{name}"
            out[f"velocity_error_xy{suffix}"] = ratio(xy_sum, self._vel_count)
            out[f"yaw_rate_error{suffix}"] = ratio(yaw_sum, self._vel_count)
        single_goal = len(self.goal_terms) == 1
        for name, (ham, err, count) in self._goal_sums.items():
            suffix = "" if single_goal else f"/{name}"
            out[f"hamming_distance{suffix}"] = ratio(ham, self._goal_steps)
            out[f"contact_location_error{suffix}"] = ratio(err, count)
        for name, sums in self._cmd_sums.items():
            suffix = "" if single_goal else f"/{name}"
            prefix = "" if single_goal else f"{name}/"
            num_ee = self._cmd_run[name].shape[1] - 2
            columns = [*(f"{g}/" for g in self._groups.get(name, ())), ""]
            for c, column in enumerate(columns):
                head, tail = (f"{prefix}{column}", "") if column else ("", suffix)
                out[f"{head}hamming_distance_per_command{tail}"] = ratio(sums[0, c], sums[1, c])
                out[f"{head}measured_commands{tail}"] = float(sums[1, c]) / num_ee
        for name, (pos_sum, rot_sum) in self._pose_sums.items():
            suffix = "" if single_goal else f"/{name}"
            out[f"object_pos_error{suffix}"] = ratio(pos_sum, self._goal_steps)
            out[f"object_rot_error{suffix}"] = ratio(rot_sum, self._goal_steps)
        for name, names in self._groups.items():
            prefix = "" if single_goal else f"{name}/"
            sums = dict(zip(self.GROUP_SUMS, self._group_sums[name].unbind(0)))
            for g, group in enumerate(names):
                out[f"{prefix}{group}/hamming_distance"] = ratio(sums["hamming"][g], sums["steps"][g])
                out[f"{prefix}{group}/contact_location_error"] = ratio(sums["loc_err"][g], sums["loc_count"][g])
                if name in self._pose_sums:
                    out[f"{prefix}{group}/object_pos_error"] = ratio(sums["pos_err"][g], sums["steps"][g])
                    out[f"{prefix}{group}/object_rot_error"] = ratio(sums["rot_err"][g], sums["steps"][g])
                out[f"{prefix}{group}/fall_rate"] = ratio(sums["falls"][g], sums["episodes"][g])
                out[f"{prefix}{group}/episodes"] = float(sums["episodes"][g])
        for name, sums in self._end_sums.items():
            prefix = "" if single_goal else f"{name}/"
            columns = [*(f"{g}/" for g in self._groups.get(name, ())), ""]
            for c, column in enumerate(columns):
                n = float(sums[0, c])
                out[f"{prefix}{column}goal_ends"] = n
                for quantity, row in (("pos", 1), ("rot", 3)):
                    key = f"{prefix}{column}object_{quantity}_error_at_goal_end"
                    out[key], out[f"{key}_se"] = _mean_and_se(n, float(sums[row, c]), float(sums[row + 1, c]))
        k = self.goals_at_least
        names_out = [*self.EPISODE_METRICS, f"goals_at_least_{k}", f"goal_streak_at_least_{k}"]
        for name, stats in self._ep_stats.items():
            prefix = "" if single_goal else f"{name}/"
            columns = [*(f"{g}/" for g in self._groups.get(name, ())), ""]
            has_pose = name in self._pose_sums
            for c, column in enumerate(columns):
                for m, metric in enumerate(names_out):
                    if metric.startswith("object_") and not has_pose:
                        continue
                    n, s1, s2 = (float(x) for x in stats[m, :, c])
                    key = f"{prefix}{column}{metric}"
                    if "_at_least_" in metric:
                        out[f"{key}_share"] = s1 / n if n > 0 else math.nan
                        continue
                    out[f"{key}_episode_mean"], out[f"{key}_episode_se"] = _mean_and_se(n, s1, s2)
                out[f"{prefix}{column}measured_episodes"] = float(stats[0, 0, c])
        out["fall_rate"] = ratio(self._falls, self._episodes)
        # Episodes started = one per env plus one per reset; unfinished ones count as not fallen.
        out["fall_fraction_started"] = ratio(self._falls, self._episodes + self.env.num_envs)
        out["episodes"] = float(self._episodes)
        for key in sorted(self._log_sums):
            total, weight = self._log_sums[key]
            out[key] = ratio(total, weight)
        return out

    def close(self) -> None:
        """Restore the env's log interval."""
        self.env.cfg.log_interval = self._saved_log_interval


def count_command_deviations(run: torch.Tensor, differs: torch.Tensor, valid: torch.Tensor, ended: torch.Tensor,
                             done: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """One step of the per-command contact-plan deviation; updates ``run`` in place.

    Args:
        run: (num_envs, num_ee + 2) of the command in progress: steps each end-effector's contact
            differed from I_1, measured steps, and 1 where the command began while measured.
        differs: (num_envs, num_ee) bool, actual contact != I_1 in this step.
        valid: (num_envs,) bool, this step is measured.
        ended: (num_envs,) bool, the contact command moved on in this step.
        done: (num_envs,) bool, the episode ended in this step (its command is cut short).

    Returns:
        ``deviating`` (num_envs,): per command closed now, the end-effectors whose contact differed
        for at least half of its measured steps; ``closed`` (num_envs,): 1 where a command was
        closed, one that began and ended while measured. Both float64.
    """
    f64 = run.dtype
    num_ee = differs.shape[1]
    run[:, :num_ee] += differs.to(f64) * valid.to(f64)[:, None]
    run[:, num_ee] += valid.to(f64)
    closed = (ended & ~done & (run[:, num_ee + 1] > 0) & (run[:, num_ee] > 0)).to(f64)
    deviating = (2.0 * run[:, :num_ee] >= run[:, num_ee:num_ee + 1]).to(f64).sum(dim=1) * closed
    # The next command starts with the next step; it counts only if measured from then on.
    restart = ended | done
    run.masked_fill_(restart[:, None], 0.0)
    run[:, num_ee + 1] += (restart & valid & ~done).to(f64)
    return deviating, closed


def _mean_and_se(n: float, s1: float, s2: float) -> tuple[float, float]:
    """Mean and standard error of the mean of ``n`` samples from their sum ``s1`` and sum of
    squares ``s2`` (NaN where too few)."""
    mean = s1 / n if n > 0 else math.nan
    var = (s2 - n * mean * mean) / (n - 1) if n > 1 else math.nan
    return mean, (math.sqrt(max(var, 0.0) / n) if n > 1 else math.nan)


def evaluate(
    env: Any,
    policy: Policy,
    steps: int,
    warmup_steps: int = 50,
    callback: Callable[[int, Evaluator], None] | None = None,
    goals_at_least: int = 4,
) -> dict[str, float]:
    """Run ``policy`` deterministically on ``env`` for ``steps`` steps and return averaged metrics.

    The environment and the policy's recurrent state are reset first.

    Args:
        env: the environment (every env is used; no per-env Python loop).
        policy: an rsl-rl inference policy (``policy(obs) -> actions``, ``policy.reset(dones)``).
        steps: number of environment steps.
        warmup_steps: steps before the direct per-step measurements start.
        callback: called as ``callback(step, evaluator)`` after every step (``step`` counts from
            1), e.g. to record video or print progress with ``evaluator.result()``.
        goals_at_least: ``k`` of the shares of episodes with at least ``k`` goals, and ``k`` in a row.

    Returns:
        Metric name -> value; see the module docstring for the keys.
    """
    if steps < 1:
        raise ValueError(f"steps must be >= 1, got {steps}")
    evaluator = Evaluator(env, policy, warmup_steps=warmup_steps, goals_at_least=goals_at_least)
    try:
        evaluator.start()
        for i in range(1, steps + 1):
            evaluator.step()
            if callback is not None:
                callback(i, evaluator)
        return evaluator.result()
    finally:
        evaluator.close()
