"""Markdown table of an evaluation written by ``play.py --json``: one row per group (gait or
bimanual task, from the ``<group>/<metric>`` keys), the unweighted mean of the groups (when there are
several: unlike the row over all environments it does not depend on how many episodes the evaluation
happened to draw of each group) and one row over all environments.

    python benchmarks/results_table.py docs/data/quadruped_multigait_eval_h100.json
    python benchmarks/results_table.py eval.json --metrics object_pos_error,object_rot_error,fall_rate
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

DEFAULT_METRICS = ("hamming_distance", "hamming_distance_per_command", "contact_location_error", "fall_rate", "episodes")
#: The default for an evaluation with an object-pose command (it has ``object_pos_error``).
OBJECT_METRICS = ("object_pos_error_episode_mean", "object_pos_error_episode_se", "object_rot_error_episode_mean",
                  "object_rot_error_episode_se", "object_rot_error_at_goal_end", "object_rot_error_at_goal_end_se",
                  "goal_ends", "hamming_distance", "contact_location_error",
                  "goals_reached_episode_mean", "goals_at_least_4_share", "longest_goal_streak_episode_mean",
                  "goal_streak_at_least_4_share", "fall_rate", "measured_episodes")
#: Counts, not rates: their mean over groups means nothing, so the group-mean row leaves them out.
COUNT_METRICS = ("episodes", "measured_episodes", "measured_commands", "goal_ends")


def rows_of(metrics: dict[str, float | None], names: list[str]) -> list[tuple[str, list[float | None]]]:
    """(group, values) per group found in ``metrics``, then ("group mean", values) when there are
    several groups (see ``group_mean``), then ("all", values)."""
    groups: list[str] = []
    for key in metrics:
        group, sep, metric = key.rpartition("/")
        if sep and metric in names and "/" not in group and group not in groups and not key.startswith(
                ("Episode", "Metrics/", "Sim/", "Curriculum/")):
            groups.append(group)
    rows = [(g, [metrics.get(f"{g}/{m}") for m in names]) for g in groups]
    if len(rows) > 1:
        columns = zip(*(values for _, values in rows))
        rows.append(("group mean", [group_mean(m, col) for m, col in zip(names, columns)]))
    rows.append(("all", [metrics.get(m) for m in names]))
    return rows


def group_mean(name: str, values: tuple[float | None, ...]) -> float | None:
    """The unweighted mean of one metric over groups; for a standard error (``*_se``) the standard
    error of that mean, the groups being independent samples. None for a count or a missing value."""
    if name in COUNT_METRICS or any(v is None for v in values):
        return None
    if name.endswith("_se"):
        return math.sqrt(sum(v * v for v in values)) / len(values)
    return sum(values) / len(values)


def fmt(value: float | None) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "-"
    return f"{value:.0f}" if float(value).is_integer() and abs(value) >= 1 else f"{value:.4f}"


def load_metrics(path: str | Path) -> dict:
    """The ``metrics`` mapping of a ``play.py --json`` file; ValueError naming the file otherwise."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"no such file: '{path}'")
    try:
        data = json.loads(path.read_text())
    except ValueError as e:
        raise ValueError(f"'{path}' is not JSON ({e})") from None
    metrics = data.get("metrics") if isinstance(data, dict) else None
    if not isinstance(metrics, dict):
        raise ValueError(f"'{path}' has no 'metrics' mapping: is it a play.py --json file?")
    return metrics


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("json", type=Path)
    p.add_argument("--metrics", default=None,
                   help="comma-separated metric names (default: contact-goal metrics, and object-pose errors "
                        "when the evaluation has them)")
    args = p.parse_args(argv)
    try:
        metrics = load_metrics(args.json)
    except ValueError as e:
        p.error(str(e))
    default = OBJECT_METRICS if "object_pos_error" in metrics else DEFAULT_METRICS
    # The defaults leave out what an older evaluation lacks (e.g. the goal streak metrics).
    names = [m for m in args.metrics.split(",") if m] if args.metrics else [m for m in default if m in metrics]
    missing = [m for m in names if m not in metrics]
    if missing:
        valid = sorted(k for k in metrics if "/" not in k)
        p.error(f"metric(s) {missing} not in '{args.json}'; valid: {', '.join(valid)}")
    print(f"| group | {' | '.join(names)} |")
    print("|---|" + "---:|" * len(names))
    for group, values in rows_of(metrics, names):
        print(f"| {group} | {' | '.join(fmt(v) for v in values)} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
