"""Result files: strict JSON, written whole."""

import json
import math

from contact_explicit.utils.io import write_json


def test_non_finite_numbers_become_null_at_any_depth(tmp_path):
    path = write_json(tmp_path / "sub" / "r.json",
                      {"a": math.nan, "b": [1.5, math.inf, {"c": -math.inf}], "d": (2, "x"), "e": 3})
    # json.loads accepts NaN; parse_constant rejects it, so this fails on any NaN/Infinity left.
    data = json.loads(path.read_text(), parse_constant=lambda name: (_ for _ in ()).throw(ValueError(name)))
    assert data == {"a": None, "b": [1.5, None, {"c": None}], "d": [2, "x"], "e": 3}


def test_rewriting_replaces_the_file_and_leaves_no_temporary(tmp_path):
    path = tmp_path / "r.json"
    write_json(path, {"v": 1})
    write_json(path, {"v": 2})
    assert json.loads(path.read_text()) == {"v": 2}
    assert [p.name for p in tmp_path.iterdir()] == ["r.json"]
