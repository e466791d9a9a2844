"""Training scalars of one or more tensorboard event files (one run, possibly resumed across
calls) as a CSV that is small enough to commit, and a markdown table at chosen iterations.

    python benchmarks/tb_export.py run1/events.* run2/events.* --csv docs/data/run.csv
    python benchmarks/tb_export.py docs/data/run.csv --at 86,172,258 \\
        --columns Train/mean_reward,Metrics/object_pose/object_pos_error
    python benchmarks/tb_export.py docs/data/run.csv --at 100,200 --window 100   # means of its 1-100, 101-200

Inputs are event files or a CSV this script wrote. Later files win where iterations repeat (a
resumed run logs its first iteration again).
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
from pathlib import Path

#: Scalars kept by default (substrings of tensorboard tags).
DEFAULT_TAGS = ("Train/mean_reward", "Train/mean_episode_length", "Policy/mean_std", "Metrics/", "Episode/",
                "Episode_Reward/", "Episode_Termination/", "Curriculum/", "Perf/total_fps",
                "Loss/behavior",  # a distillation's loss
                "Eval/")  # agent.evaluations


def read_events(paths: list[str], tags: tuple[str, ...]) -> dict[int, dict[str, float]]:
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    rows: dict[int, dict[str, float]] = {}
    for path in paths:
        acc = EventAccumulator(path, size_guidance={"scalars": 0})
        acc.Reload()
        for tag in acc.Tags()["scalars"]:
            if tag.endswith("/time") or not any(t in tag for t in tags):
                continue
            for event in acc.Scalars(tag):
                rows.setdefault(int(event.step), {})[tag] = float(event.value)
    return rows


def read_csv(path: str) -> dict[int, dict[str, float]]:
    with open(path, newline="") as f:
        return {int(r.pop("iteration")): {k: float(v) for k, v in r.items() if v != ""} for r in csv.DictReader(f)}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("inputs", nargs="+", help="event files, or one CSV written by --csv")
    p.add_argument("--tags", default=",".join(DEFAULT_TAGS), help="comma-separated tag substrings to keep")
    p.add_argument("--csv", help="write the scalars to this CSV (one row per iteration)")
    p.add_argument("--at", help="comma-separated iterations for a markdown table")
    p.add_argument("--columns", help="comma-separated tags for the table (default: every kept tag)")
    p.add_argument("--window", type=int, default=1,
                   help="table rows are means over this many iterations ending at each --at (missing and NaN values skipped)")
    args = p.parse_args(argv)

    missing = [x for x in args.inputs if not Path(x).is_file()]
    if missing:
        p.error(f"no such file: {', '.join(missing)}")
    if len(args.inputs) == 1 and args.inputs[0].endswith(".csv"):
        rows = read_csv(args.inputs[0])
    else:
        rows = read_events(args.inputs, tuple(t for t in args.tags.split(",") if t))
    if not rows:
        p.error("no scalars matched --tags in the inputs")
    tags = sorted({t for r in rows.values() for t in r})
    if args.csv:
        with open(args.csv, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["iteration", *tags])
            for it in sorted(rows):
                w.writerow([it, *(f"{rows[it][t]:.6g}" if t in rows[it] else "" for t in tags)])
        print(f"wrote {args.csv}: {len(rows)} iterations x {len(tags)} scalars")
    if args.at:
        columns = args.columns.split(",") if args.columns else tags
        unknown = [c for c in columns if c not in tags]
        if unknown:
            p.error(f"unknown column(s) {unknown}; valid: {', '.join(tags)}")
        if args.window < 1:
            p.error(f"--window must be >= 1, got {args.window}")
        label = "iteration" if args.window == 1 else f"iterations (mean of {args.window})"
        print(f"| {label} | " + " | ".join(columns) + " |")
        print("|---:|" + "---:|" * len(columns))
        for it in (int(x) for x in args.at.split(",")):
            if it not in rows:
                p.error(f"iteration {it} not in the inputs ({min(rows)}..{max(rows)})")
            span = [rows[i] for i in range(it - args.window + 1, it + 1) if i in rows]
            cells = []
            for c in columns:
                values = [r[c] for r in span if c in r and not math.isnan(r[c])]
                cells.append(f"{sum(values) / len(values):.3f}" if values else "-")
            first = max(min(rows), it - args.window + 1)
            print(f"| {it if args.window == 1 else f'{first}-{it}'} | " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
