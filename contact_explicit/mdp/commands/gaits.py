"""Gait library (``cfg/gaits.yaml``) and the tables the contact-goal command indexes.

A gait is a cyclic sequence of contact-indicator rows: row ``k`` says which end-effectors must
be in contact during the ``k``-th contact command of the cycle. From the rows we derive, for
every row and end-effector, which row its contact location belongs to: the first row of the
stance it is in (in contact) or of the stance it swings towards (in the air). That row fixes
the foothold, so a foot in a long stance keeps one location, and a swinging foot already knows
where it will land.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
import yaml

from contact_explicit.utils.config import ConfigError

#: The bundled gait library.
GAITS_FILE = Path(__file__).resolve().parents[3] / "cfg" / "gaits.yaml"


def load_gaits(path: str | Path = GAITS_FILE) -> dict[str, np.ndarray]:
    """Gait name -> (num_rows, num_ee) int array of 0/1, validated."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"gait library '{path}' does not exist")
    data = yaml.safe_load(path.read_text()) or {}
    gaits = {}
    for name, rows in data.items():
        gaits[name] = validate_gait(name, rows)
    return gaits


def validate_gait(name: str, rows, num_ee: int | None = None) -> np.ndarray:
    """Check one gait's rows: a non-empty list of equal-width rows of 0/1."""
    if not isinstance(rows, list) or not rows or not all(isinstance(r, list) for r in rows):
        raise ConfigError(f"gait '{name}': expected a list of rows (lists of 0/1), got {rows!r}")
    width = len(rows[0]) if num_ee is None else num_ee
    for i, row in enumerate(rows):
        if len(row) != width:
            raise ConfigError(f"gait '{name}': row {i} {row} has {len(row)} entries, expected {width} "
                              f"(one per end-effector)")
        if any(v not in (0, 1) or isinstance(v, bool) for v in row):
            raise ConfigError(f"gait '{name}': row {i} {row} must hold only 0 and 1")
    table = np.array(rows, dtype=np.int64)
    for e in range(width):
        if table[:, e].sum() == 0:
            raise ConfigError(f"gait '{name}': end-effector {e} is never in contact")
        if table[:, e].sum() == len(rows):
            raise ConfigError(f"gait '{name}': end-effector {e} never lifts (a stance-only foot has no footholds to plan)")
    return table


def landing_offsets(rows: np.ndarray) -> np.ndarray:
    """(num_rows, num_ee) int: row offset from row k to the first row of the stance that holds
    (contact) or next receives (air) end-effector e; <= 0 in contact, > 0 in the air."""
    num_rows, num_ee = rows.shape
    out = np.zeros_like(rows)
    for k in range(num_rows):
        for e in range(num_ee):
            if rows[k, e]:
                j = 0
                while not (rows[(k - j) % num_rows, e] and not rows[(k - j - 1) % num_rows, e]):
                    j += 1
                out[k, e] = -j
            else:
                j = 1
                while not rows[(k + j) % num_rows, e]:
                    j += 1
                out[k, e] = j
    return out


def longest_stance(rows: np.ndarray) -> int:
    """The most consecutive rows (cyclic) any end-effector of a gait spends in contact."""
    land = landing_offsets(rows)
    return int((-land[rows.astype(bool)]).max()) + 1


@dataclass
class GaitTable:
    """Padded tensors of the selected gaits, indexed by gait id."""

    names: list[str]
    """Gait names in id order."""
    rows: torch.Tensor
    """(num_gaits, max_rows, num_ee) bool contact indicators (padding repeats nothing: use ``num_rows``)."""
    landing: torch.Tensor
    """(num_gaits, max_rows, num_ee) long landing-row offsets, see :func:`landing_offsets`."""
    num_rows: torch.Tensor
    """(num_gaits,) long rows per cycle."""
    stance_rows: torch.Tensor
    """(num_gaits,) long: each gait's longest stance in rows (:func:`longest_stance`): trot 1, crawl 3."""

    @classmethod
    def build(cls, names: list[str], num_ee: int, device: str, library: dict[str, np.ndarray] | None = None) -> "GaitTable":
        library = load_gaits() if library is None else library
        if not names:
            raise ConfigError(f"no gaits selected; valid: {', '.join(library)}")
        tables, lands = [], []
        for name in names:
            if name not in library:
                raise ConfigError(f"unknown gait '{name}'; valid: {', '.join(library)} (add rows to {GAITS_FILE.name})")
            t = library[name]
            if t.shape[1] != num_ee:
                raise ConfigError(f"gait '{name}' has rows of width {t.shape[1]}, but the robot has {num_ee} end-effectors")
            tables.append(t)
            lands.append(landing_offsets(t))
        max_rows = max(t.shape[0] for t in tables)
        rows = np.zeros((len(names), max_rows, num_ee), dtype=bool)
        landing = np.zeros((len(names), max_rows, num_ee), dtype=np.int64)
        for g, (t, land) in enumerate(zip(tables, lands)):
            rows[g, : t.shape[0]] = t.astype(bool)
            landing[g, : t.shape[0]] = land
        return cls(list(names), torch.tensor(rows, device=device), torch.tensor(landing, device=device),
                   torch.tensor([t.shape[0] for t in tables], device=device),
                   torch.tensor([longest_stance(t) for t in tables], device=device))
