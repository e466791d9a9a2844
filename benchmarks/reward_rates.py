"""Which behaviour does a reward prefer? The reward per second, term by term, of evaluations
written by ``play.py --json``, side by side: one column per evaluation, one row per reward term
(``Episode_Reward/<term>``: the episode's weighted sum over the nominal episode length) and their
total. Roll two policies out under the same reward settings and compare: the one the reward pays
more is the one training is pulled towards.

    python play.py --task Humanoid-Bimanual --checkpoint A.pt --steps 1050 --json a.json [overrides]
    python play.py --task Humanoid-Bimanual --checkpoint B.pt --steps 1050 --json b.json [same overrides]
    python benchmarks/reward_rates.py a.json b.json

An evaluation needs finished episodes for these figures (``--steps`` at least the episode length):
without any, play.py writes null and the column shows "-".
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from results_table import load_metrics  # noqa: E402

PREFIX = "Episode_Reward/"


def reward_rates(metrics: dict[str, float | None]) -> dict[str, float | None]:
    """The reward terms of one evaluation's metrics, ``{term: rate per second}``, in their order."""
    return {key[len(PREFIX):]: value for key, value in metrics.items() if key.startswith(PREFIX)}


def total(rates: dict[str, float | None]) -> float | None:
    """Sum of the terms; None when any is missing (no finished episode)."""
    if any(v is None for v in rates.values()):
        return None
    return sum(rates.values())


def table(columns: dict[str, dict[str, float | None]]) -> str:
    """Markdown table, a row per term (the union over columns, first seen first) and the total."""
    terms: list[str] = []
    for rates in columns.values():
        terms += [t for t in rates if t not in terms]

    def fmt(value: float | None) -> str:
        return "-" if value is None else f"{value:.3f}"

    lines = ["| term | " + " | ".join(columns) + " |", "|---|" + "---:|" * len(columns)]
    for term in terms:
        lines.append(f"| {term} | " + " | ".join(fmt(rates.get(term, 0.0)) for rates in columns.values()) + " |")
    lines.append("| **total** | " + " | ".join(fmt(total(rates)) for rates in columns.values()) + " |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("evaluations", nargs="+", help="play.py --json files")
    args = p.parse_args(argv)
    columns = {}
    for path in args.evaluations:
        try:
            metrics = load_metrics(path)
        except ValueError as e:
            print(f"error: {e}", file=sys.stderr)
            return 2
        rates = reward_rates(metrics)
        if not rates:
            print(f"error: '{path}' has no {PREFIX}* metrics: not a play.py evaluation of a task with rewards",
                  file=sys.stderr)
            return 2
        columns[Path(path).stem] = rates
    print(table(columns))
    return 0


if __name__ == "__main__":
    sys.exit(main())
