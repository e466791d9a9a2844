"""Result files: JSON that stays valid (non-finite numbers become null) and is never half-written;
file digests that name what produced a result."""

from __future__ import annotations

import hashlib
import json
import math
import os
from pathlib import Path
from typing import Any


def finite_or_none(data: Any) -> Any:
    """``data`` with every NaN or infinite float, at any depth of dicts and lists, replaced by None.

    Strict JSON has no NaN: a metric with nothing measured (NaN) is written as null.
    """
    if isinstance(data, float):
        return data if math.isfinite(data) else None
    if isinstance(data, dict):
        return {key: finite_or_none(value) for key, value in data.items()}
    if isinstance(data, (list, tuple)):
        return [finite_or_none(value) for value in data]
    return data


def write_json(path: str | Path, data: Any) -> Path:
    """Write ``data`` as indented JSON to ``path`` (parents created), atomically; returns the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    text = json.dumps(finite_or_none(data), indent=2, allow_nan=False) + "\n"
    tmp = path.with_name(f"{path.name}.tmp{os.getpid()}")
    tmp.write_text(text)
    os.replace(tmp, path)  # a reader never sees a truncated file
    return path


def file_sha256(path: str | Path) -> str:
    """SHA-256 of a file's bytes, hex (as ``sha256sum`` prints it)."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()
