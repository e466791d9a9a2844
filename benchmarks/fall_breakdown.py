"""Where a contact-goal policy falls: its episodes' fall rates split by the plan they followed
(gait, straight or curved, stride length, the narrowest left-right gap between footholds, yaw
rate), and, per fall, the termination term that ended it, the episode time, the time since the
last interval event (a push) and whether the plan was overdue (waiting for its advance rule).

    python benchmarks/fall_breakdown.py --checkpoint checkpoints/Quadruped-MultiGait-detach2.pt \\
        --num_envs 2048 --steps 800 --seed 11 env.commands.contact_goal.params.max_stance_turn=0.5

Policy observations are noise-free and the policy deterministic, as in play.py; each episode
counts once, with the plan it ended under.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

#: Bins of the narrowest left-right foothold gap (m): below 0 the footholds cross.
GAP_EDGES = (-math.inf, 0.0, 0.1, 0.2, math.inf)


def binned_rates(values: torch.Tensor, fell: torch.Tensor, edges) -> list[tuple[float, float, int, int]]:
    """(low, high, falls, episodes) per bin ``[edges[i], edges[i+1])`` of episode ``values`` (episodes,)
    with fall flags ``fell`` (episodes,) bool."""
    out = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        inside = (values >= lo) & (values < hi)
        out.append((float(lo), float(hi), int((inside & fell).sum()), int(inside.sum())))
    return out


class FallRecorder:
    """Per ended episode its plan features and fall flag; per fall its term, time and context."""

    def __init__(self, env, goal):
        self.env, self.goal = env, goal
        self.episodes: dict[str, list[torch.Tensor]] = {k: [] for k in
                                                        ("gait", "yaw_rate", "stride", "gap", "fell")}
        self.falls: dict[str, list[torch.Tensor]] = {k: [] for k in ("term", "age_s", "since_event_s", "overdue_s",
                                                                     "mismatch", "far")}
        n, dev = env.num_envs, env.device
        self.age = torch.zeros(n, device=dev)
        events = env.event_manager.interval_time_left
        self._left = {k: v.clone() for k, v in events.items()}
        self.since_event = torch.full((n,), math.inf, device=dev)
        """Time since an interval event last fired in this episode (s), (num_envs,); inf: none yet."""
        tm = env.termination_manager
        # The terms that end an episode as a failure (a time-out is no fall, even in the same step).
        self.term_names = [k for k, cfg in tm.cfgs.items() if not cfg.time_out]
        # Env steps in all, overdue, and within 1.5 s of an event: the base rates of the fall shares.
        self.steps = torch.zeros(3, dtype=torch.float64, device=dev)

    def features(self) -> dict[str, torch.Tensor]:
        """The plan of each env now, (num_envs,) each; ``gap`` is the narrowest pair's left-right gap."""
        g, p = self.goal, self.goal.params
        # What holds an overdue plan back: the feet's contacts against I_1, or the base's distance
        # from the footholds' centre (the two parts of the advance rule).
        return {"gait": g.gait.clone(), "yaw_rate": g.yaw_rate.clone(), "stride": g.stride.clone(),
                "gap": g.pair_gaps().min(dim=1).values, "overdue": g.overdue.clone(),
                "mismatch": ~g._contacts_match_plan(swing_up=p.advance_swing_up), "far": ~g.base_over_footholds()}

    def update(self, before: dict[str, torch.Tensor], dones: torch.Tensor) -> None:
        """After a step whose pre-step plan ``before`` (``features()``) the ended episodes ran under."""
        env, dt = self.env, self.env.step_dt
        tm = env.termination_manager
        done = dones.bool()
        fell = done & tm.terminated & ~tm.time_outs
        self.age += dt
        self.since_event += dt
        fired = torch.zeros_like(done)
        for name, left in env.event_manager.interval_time_left.items():
            # An interval counts down by dt; one that did not was redrawn: the event fired (or a reset).
            fired |= (left - (self._left[name] - dt)).abs() > 1e-4
            self._left[name] = left.clone()
        for key in ("gait", "yaw_rate", "stride", "gap"):
            self.episodes[key].append(before[key][done])
        self.episodes["fell"].append(fell[done])
        terms = torch.stack([tm.term_dones[k] for k in self.term_names], dim=1)  # (num_envs, num_terms)
        self.falls["term"].append(terms[fell].float().argmax(dim=1))
        self.falls["age_s"].append(self.age[fell])
        self.falls["since_event_s"].append(self.since_event[fell])
        self.falls["overdue_s"].append(before["overdue"][fell])
        self.falls["mismatch"].append(before["mismatch"][fell])
        self.falls["far"].append(before["far"][fell])
        self.steps += torch.stack([torch.ones_like(self.age), (before["overdue"] > 0).float(),
                                   (self.since_event <= 1.5).float()]).sum(dim=1).double()
        self.since_event = torch.where(fired & ~done, torch.zeros_like(self.since_event), self.since_event)
        self.since_event.masked_fill_(done, math.inf)
        self.age.masked_fill_(done, 0.0)

    def result(self, gait_names: list[str], stride_edges) -> dict:
        ep = {k: torch.cat(v).cpu() for k, v in self.episodes.items()}
        fa = {k: torch.cat(v).cpu() for k, v in self.falls.items()}
        fell, curved = ep["fell"], ep["yaw_rate"] != 0

        def rates(rows):
            return [{"bin": [lo, hi], "falls": f, "episodes": n, "fall_rate": f / n if n else None}
                    for lo, hi, f, n in rows]

        by_gait = {}
        for i, name in enumerate(gait_names):
            g = ep["gait"] == i
            by_gait[name] = {k: {"falls": int((m & fell).sum()), "episodes": int(m.sum())}
                             for k, m in (("all", g), ("straight", g & ~curved), ("curved", g & curved))}
        since = fa["since_event_s"]
        return {
            "episodes": int(fell.numel()), "falls": int(fell.sum()),
            "by_gait": by_gait,
            "by_stride": rates(binned_rates(ep["stride"], fell, stride_edges)),
            "by_lateral_gap": rates(binned_rates(ep["gap"], fell, GAP_EDGES)),
            "by_abs_yaw_rate": rates(binned_rates(ep["yaw_rate"].abs(), fell, (0.0, 1e-9, 1.0, 2.0, math.inf))),
            "fall_terms": {name: int((fa["term"] == i).sum()) for i, name in enumerate(self.term_names)},
            "falls_within_1_5_s_of_event": int((since <= 1.5).sum()),
            "falls_while_overdue": int((fa["overdue_s"] > 0).sum()),
            # Of those, held back by the contacts only, by the base's distance only, or by both.
            "overdue_falls_held_by": {k: int(((fa["overdue_s"] > 0) & m).sum()) for k, m in (
                ("contacts", fa["mismatch"] & ~fa["far"]), ("base_distance", fa["far"] & ~fa["mismatch"]),
                ("both", fa["far"] & fa["mismatch"]))},
            "steps_overdue_share": float(self.steps[1] / self.steps[0].clamp(min=1)),
            "steps_within_1_5_s_of_event_share": float(self.steps[2] / self.steps[0].clamp(min=1)),
            "fall_age_s_quartiles": torch.quantile(fa["age_s"], torch.tensor([0.25, 0.5, 0.75])).tolist()
            if fa["age_s"].numel() else [],
            "fall_since_event_s": sorted(round(float(s), 2) for s in since if math.isfinite(s)),
            "fall_overdue_s": sorted(round(float(s), 2) for s in fa["overdue_s"]),
        }


def print_report(r: dict) -> None:
    def pct(f, n):
        return f"{f}/{n} = {100.0 * f / n:.1f}%" if n else f"{f}/0"

    print(f"falls {pct(r['falls'], r['episodes'])} of episodes; terms {r['fall_terms']}")
    for name, rows in r["by_gait"].items():
        print(f"  {name:8s} " + "   ".join(f"{k} {pct(v['falls'], v['episodes'])}" for k, v in rows.items()))
    for key, label in (("by_stride", "stride (m)"), ("by_lateral_gap", "narrowest left-right gap (m)"),
                       ("by_abs_yaw_rate", "|yaw rate| (rad/s)")):
        print(f"  {label}: " + "   ".join(f"[{b['bin'][0]:g}, {b['bin'][1]:g}) {pct(b['falls'], b['episodes'])}"
                                           for b in r[key]))
    n = max(r["falls"], 1)
    print(f"  falls within 1.5 s of an interval event (push): {r['falls_within_1_5_s_of_event']} "
          f"({r['falls_within_1_5_s_of_event'] / n:.0%}; {r['steps_within_1_5_s_of_event_share']:.0%} of env steps are); "
          f"while the plan was overdue: {r['falls_while_overdue']} ({r['falls_while_overdue'] / n:.0%}; "
          f"{r['steps_overdue_share']:.0%} of env steps are; held back by {r['overdue_falls_held_by']}); "
          f"episode time at fall, quartiles (s): "
          f"{', '.join(f'{q:.1f}' for q in r['fall_age_s_quartiles'])}")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--task", default="Quadruped-MultiGait")
    p.add_argument("--checkpoint", required=True)
    p.add_argument("--num_envs", type=int, default=1024)
    p.add_argument("--steps", type=int, default=800)
    p.add_argument("--seed", type=int, default=None, help="random seed (default: the task's)")
    p.add_argument("--device", default="auto")
    p.add_argument("--json", default=None, metavar="FILE", help="also write the breakdown to FILE as JSON")
    p.add_argument("overrides", nargs="*", help="config overrides: key.path=value, or a YAML file of settings (cfg/recipes/)")
    args = p.parse_intermixed_args(argv)

    from contact_explicit.mdp.commands import ContactGoalCommand
    from contact_explicit.rl.runner import load_for_rollout
    from contact_explicit.utils.config import ConfigError
    from contact_explicit.utils.io import write_json

    overrides = [*args.overrides] + ([f"seed={args.seed}"] if args.seed is not None else [])
    try:
        task, env, policy = load_for_rollout(args.task, overrides, args.checkpoint, args.num_envs, args.device,
                                             curricula=False)
        goal = env.command_manager.find(ContactGoalCommand)
    except (ConfigError, LookupError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    obs = env.reset()
    policy.reset()
    rec = FallRecorder(env, goal)   # after the reset, which draws the interval events' first times
    with torch.inference_mode():
        for t in range(1, args.steps + 1):
            before = rec.features()
            obs, _, dones, _ = env.step(policy(obs))
            policy.reset(dones)
            rec.update(before, dones)
            if t % 200 == 0:
                print(f"step {t}/{args.steps}", flush=True)
    lo, hi = goal.params.stride_length
    result = rec.result(goal.gait_table.names, [lo + (hi - lo) * k / 3 for k in range(3)] + [math.inf])
    print_report(result)
    if args.json:
        write_json(args.json, {"task": task.name, "checkpoint": str(args.checkpoint), "num_envs": args.num_envs,
                               "steps": args.steps, "overrides": args.overrides, "seed": task.seed, **result})
        print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
