"""Where a repose policy's mean pose error comes from: the error split by goal and by time.

Rolls a Humanoid-Bimanual policy out on repose only (noise-free, the ranges as configured, play.py's
evaluator and its choice of measured steps) and splits its object position and rotation errors
over the measured env steps five ways: by the goal the env is on (0 = its episode's first target,
1 after one goal reached, ...), by the seconds since that goal was set (at the episode's start or
when the previous one was reached), by the seconds since the episode began, and two ways by the
whole episode, known when it ends: by its first lift (the bin of the seconds from its start to the
first step with the object in the air, or one of two last bins, episodes that ended without a lift
and episodes not lifted yet when the rollout ended) and by the goals it reached in all (the last
goal bin open, then one bin for episodes still running when the rollout ended); these two count
their episodes. Per bin: its share of the steps, its mean errors, the share of its steps with the
object in the air, the shares within the goal's position threshold and within its rotation
threshold (which of the two holds a goal back), the hands' mean distance from their contact points
on the object (how well the grip sits), and what it adds to the overall mean (share times mean
error), so the bins' contributions sum to play.py's ``object_pos_error`` and ``object_rot_error``. A
goal that is never reached keeps its steps in one goal bin and in the late time-since-goal bins;
slow first lifts show in the early episode bins, episodes that never lift the object in the last
first-lift bins, and episodes that never reach their first target in episode-goal bin 0.

    python benchmarks/repose_profile.py --checkpoint CKPT --num_envs 64 --steps 1050 \
        cfg/recipes/g1_damped_arms.yaml env.commands.object_pose.params.repose_grip=hanging
"""

from __future__ import annotations

import torch

from bimanual_rollout import load_rollout, parse_rollout_args, rollout_parser

#: Goal bins: 0 .. MAX_GOAL_BIN - 1, the last one holding every later goal too.
MAX_GOAL_BIN = 6


#: Per-episode splits, binned when an episode ends (or the rollout does).
EPISODE_SPLITS = ("first_lift", "episode_goals")

#: Columns summed per bin: steps, position error, rotation error, object in the air, within the
#: position threshold, within the rotation threshold, hands' mean distance from their contact points.
COLUMNS = 7


class ReposeProfile:
    """Sums of the :data:`COLUMNS` per bin, accumulated by :meth:`__call__` as an
    :func:`~contact_explicit.rl.evaluate.evaluate` callback; call :meth:`finish` after the rollout
    to count the episodes still running into the per-episode splits."""

    def __init__(self, env, term_name: str, object_name: str, seconds_bins: int):
        self.env, self.term, self.object = env, env.command_manager.terms[term_name], env.objects[object_name]
        self.steps_per_s = round(1.0 / env.step_dt)
        n, dev = env.num_envs, env.device
        self.goal = torch.zeros(n, dtype=torch.long, device=dev)          # goals reached this episode
        self.goal_age = torch.zeros(n, dtype=torch.long, device=dev)      # env steps under the current goal
        self.seconds_bins = seconds_bins
        # The per-episode splits are known only once an episode has ended, so each env sums its
        # episode's rows until then. First-lift bins: seconds to the first lift (the last open),
        # then "ended without a lift", then "not lifted when the rollout ended". Episode-goal bins:
        # goals reached (the last open), then "still running when the rollout ended".
        self.first_lift = torch.full((n,), -1, dtype=torch.long, device=dev)   # env steps to it; -1: not yet
        self.episode_sums = torch.zeros(n, COLUMNS, dtype=torch.float64, device=dev)
        bins = {"goal": MAX_GOAL_BIN, "since_goal": seconds_bins, "since_start": seconds_bins,
                "first_lift": seconds_bins + 2, "episode_goals": MAX_GOAL_BIN + 1}
        self.sums = {key: torch.zeros(b, COLUMNS, dtype=torch.float64, device=dev) for key, b in bins.items()}
        self.episodes = {key: torch.zeros(bins[key], dtype=torch.float64, device=dev) for key in EPISODE_SPLITS}

    def _flush(self, envs: torch.Tensor, ended: bool) -> None:
        """Move the summed episodes of ``envs`` (num_envs,) bool into their per-episode bins;
        ``ended``: they are over (else the rollout is)."""
        unlifted = self.seconds_bins if ended else self.seconds_bins + 1
        lift = torch.where(self.first_lift >= 0, (self.first_lift // self.steps_per_s).clamp(max=self.seconds_bins - 1),
                           unlifted)
        goals = self.goal.clamp(max=MAX_GOAL_BIN - 1) if ended else torch.full_like(self.goal, MAX_GOAL_BIN)
        rows = self.episode_sums * envs[:, None]
        measured = (rows[:, 0] > 0).to(torch.float64)                   # episodes with measured steps
        for key, index in (("first_lift", lift), ("episode_goals", goals)):
            self.sums[key].index_add_(0, index, rows)
            self.episodes[key].index_add_(0, index, measured)
        self.episode_sums.masked_fill_(envs[:, None], 0.0)

    def finish(self) -> None:
        """Count the episodes still running at the rollout's end into the per-episode splits."""
        self._flush(torch.ones_like(self.first_lift, dtype=torch.bool), ended=False)

    def __call__(self, step: int, evaluator) -> None:
        env, term = self.env, self.term
        # This step's env state: a reset env starts afresh, a reached goal moves the env to the next.
        started = env.episode_length_buf == 0
        self._flush(started, ended=True)   # the episodes that ended at the previous step
        self.first_lift.masked_fill_(started, -1)
        lifts = (self.first_lift < 0) & ~self.object.supported
        self.first_lift.copy_(torch.where(lifts, env.episode_length_buf.long(), self.first_lift))
        self.goal.masked_fill_(started, 0)
        self.goal_age.add_(1).masked_fill_(started, 0)
        reached = term.goal_reached > 0
        self.goal.add_(reached.long())
        self.goal_age.masked_fill_(reached, 0)
        if step <= evaluator.warmup_steps:
            return
        valid = (env.episode_length_buf >= evaluator.min_episode_steps).to(torch.float64)
        pos, rot, f64 = term.pos_error, term.rot_error, torch.float64
        p = term.params
        grip = (env.robot.ee_pos_w - term.location).norm(dim=-1).mean(dim=1)           # (num_envs,)
        row = torch.stack([valid, pos.to(f64) * valid, rot.to(f64) * valid, (~self.object.supported).to(f64) * valid,
                           (pos < p.pos_threshold).to(f64) * valid, (rot < p.rot_threshold).to(f64) * valid,
                           grip.to(f64) * valid], dim=1)                                # (num_envs, COLUMNS)
        last = self.seconds_bins - 1
        for key, index in (("goal", self.goal.clamp(max=MAX_GOAL_BIN - 1)),
                           ("since_goal", (self.goal_age // self.steps_per_s).clamp(max=last)),
                           ("since_start", (env.episode_length_buf.long() // self.steps_per_s).clamp(max=last))):
            self.sums[key].index_add_(0, index, row)
        self.episode_sums.add_(row)

    def table(self, key: str) -> list[dict]:
        """Per bin of ``key``: share of the measured steps, mean errors, shares in the air and within
        each threshold, the hands' mean distance from their contact points, and the contributions to
        the overall mean errors (the per-episode splits' rows also count their episodes)."""
        s = self.sums[key].cpu()
        total = float(s[:, 0].sum())
        rows = []
        for i, (n, pos, rot, air, pos_ok, rot_ok, grip) in enumerate(s.tolist()):
            if n == 0:
                continue
            rows.append({"bin": i, "share": n / total, "pos_error": pos / n, "rot_error": rot / n, "in_air": air / n,
                         "within_pos_threshold": pos_ok / n, "within_rot_threshold": rot_ok / n,
                         "hand_to_contact": grip / n, "pos_contribution": pos / total, "rot_contribution": rot / total})
            if key in EPISODE_SPLITS:
                rows[-1]["episodes"] = int(self.episodes[key][i])
        return rows


def main(argv: list[str] | None = None) -> int:
    p = rollout_parser(__doc__, num_envs=64, steps=1050)
    p.add_argument("--seconds_bins", type=int, default=12, help="1 s bins of the time splits, the last open (default 12)")
    args = parse_rollout_args(p, argv)
    if args.seconds_bins < 1:
        p.error(f"--seconds_bins must be at least 1, got {args.seconds_bins}")

    from contact_explicit.rl.evaluate import evaluate
    from contact_explicit.utils.io import write_json

    loaded = load_rollout(args, "repose")
    if loaded is None:
        return 2
    env, policy = loaded
    profile = ReposeProfile(env, "object_pose", "object", args.seconds_bins)
    metrics = evaluate(env, policy, args.steps, warmup_steps=args.warmup_steps, callback=profile)
    profile.finish()
    tables = {key: profile.table(key) for key in profile.sums}
    titles = {"goal": "goal (0 = the episode's first target; the last bin holds the later ones)",
              "since_goal": "seconds since the goal was set", "since_start": "seconds since the episode began",
              "first_lift": (f"seconds from the episode's start to its first lift (bin {args.seconds_bins}: "
                             f"ended without one, {args.seconds_bins + 1}: not lifted when the rollout ended)"),
              "episode_goals": (f"goals the episode reached (bin {MAX_GOAL_BIN - 1}: that many or more, "
                                f"{MAX_GOAL_BIN}: still running when the rollout ended)")}
    for key, rows in tables.items():
        per_episode = key in EPISODE_SPLITS
        print(f"by {titles[key]}:")
        print("  bin   share  pos (m)  rot (rad)  in air  pos ok  rot ok  hand-contact (m)  adds pos / rot"
              + ("  episodes" if per_episode else ""))
        for r in rows:
            print(f"  {r['bin']:3d}  {r['share']:6.3f}  {r['pos_error']:7.3f}  {r['rot_error']:9.3f}  {r['in_air']:6.2f}"
                  f"  {r['within_pos_threshold']:6.2f}  {r['within_rot_threshold']:6.2f}  {r['hand_to_contact']:16.3f}"
                  f"  {r['pos_contribution']:.4f} / {r['rot_contribution']:.4f}"
                  + (f"  {r['episodes']:8d}" if per_episode else ""))
    print(f"all measured steps: {metrics['object_pos_error']:.4f} m, {metrics['object_rot_error']:.4f} rad "
          f"(per-episode means {metrics['object_pos_error_episode_mean']:.4f} m, "
          f"{metrics['object_rot_error_episode_mean']:.4f} rad over {metrics['episodes']:.0f} episodes)")
    if args.json:
        write_json(args.json, {"checkpoint": str(args.checkpoint), "num_envs": args.num_envs, "steps": args.steps,
                               "overrides": args.overrides, "object_pos_error": metrics["object_pos_error"],
                               "object_rot_error": metrics["object_rot_error"], **tables})
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
