"""benchmarks/results_table.py and reward_rates.py: tables from play.py's JSON metrics."""

from __future__ import annotations

import json

import pytest

import results_table


def test_rows_per_group_then_all(tmp_path, capsys):
    metrics = {"hamming_distance": 0.2, "fall_rate": 0.0, "trot/hamming_distance": 0.1, "trot/fall_rate": 0.0,
               "jump/hamming_distance": 0.3, "jump/fall_rate": None, "Metrics/contact_goal/hamming_distance": 0.5}
    rows = results_table.rows_of(metrics, ["hamming_distance", "fall_rate"])
    # The group mean skips a metric any group lacks (jump's fall rate) rather than average a subset.
    assert rows == [("trot", [0.1, 0.0]), ("jump", [0.3, None]), ("group mean", [pytest.approx(0.2), None]),
                    ("all", [0.2, 0.0])]
    path = tmp_path / "eval.json"
    path.write_text(json.dumps({"metrics": metrics}))
    assert results_table.main([str(path), "--metrics", "hamming_distance,fall_rate"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[2] == "| trot | 0.1000 | 0.0000 |" and out[3] == "| jump | 0.3000 | - |"
    assert out[4] == "| group mean | 0.2000 | - |" and out[5] == "| all | 0.2000 | 0.0000 |"
    # A count has no group mean; a lone group has no group-mean row.
    counted = {"episodes": 30, "trot/episodes": 10, "jump/episodes": 20}
    assert results_table.rows_of(counted, ["episodes"])[2] == ("group mean", [None])
    assert [g for g, _ in results_table.rows_of({"x": 1.0, "trot/x": 1.0}, ["x"])] == ["trot", "all"]
    # The mean's standard error from independent groups' errors 0.3 and 0.4: sqrt(0.09 + 0.16) / 2.
    assert results_table.group_mean("object_rot_error_episode_se", (0.3, 0.4)) == pytest.approx(0.25)
    with pytest.raises(SystemExit):
        results_table.main([str(path), "--metrics", "no_such_metric"])
    assert "metric(s) ['no_such_metric'] not in" in capsys.readouterr().err


def test_default_columns_follow_the_command(tmp_path, capsys):
    quad = {m: 0.1 for m in results_table.DEFAULT_METRICS}
    both = {**quad, **{m: 0.2 for m in results_table.OBJECT_METRICS}, "object_pos_error": 0.2}
    for metrics, expected in ((quad, results_table.DEFAULT_METRICS), (both, results_table.OBJECT_METRICS)):
        path = tmp_path / "eval.json"
        path.write_text(json.dumps({"metrics": metrics}))
        assert results_table.main([str(path)]) == 0
        assert capsys.readouterr().out.splitlines()[0] == f"| group | {' | '.join(expected)} |"


def test_tb_export_merges_resumed_runs_into_a_csv_and_a_table(tmp_path, capsys):
    # Two event files of one run (the second resumed at iteration 2, logging it again): the CSV
    # has one row per iteration, the later file wins, and the table reads back from the CSV.
    import tb_export
    from torch.utils.tensorboard import SummaryWriter

    for name, steps in (("a", range(0, 3)), ("b", range(2, 5))):
        with SummaryWriter(str(tmp_path / name)) as w:
            for it in steps:
                w.add_scalar("Train/mean_reward", 10.0 * it + (0.5 if name == "b" else 0.0), it)
                w.add_scalar("Metrics/object_pose/hamming_distance", 1.0 / (it + 1), it)
                w.add_scalar("Loss/value_function", 99.0, it)            # not among the kept tags
                w.add_scalar("Metrics/x/goals", float("nan") if it == 3 else float(it), it)  # NaN: no episode ended
    events = [str(next((tmp_path / n).iterdir())) for n in ("a", "b")]
    csv_path = tmp_path / "run.csv"
    assert tb_export.main([*events, "--csv", str(csv_path)]) == 0
    assert "5 iterations x 3 scalars" in capsys.readouterr().out
    assert tb_export.main([str(csv_path), "--at", "1,2,4", "--columns", "Train/mean_reward"]) == 0
    rows = [line for line in capsys.readouterr().out.splitlines() if line.startswith("| ") and "iteration" not in line]
    assert rows == ["| 1 | 10.000 |", "| 2 | 20.500 |", "| 4 | 40.500 |"]
    # Window means over the iterations ending at each row, NaN skipped.
    assert tb_export.main([str(csv_path), "--at", "2,4", "--window", "2", "--columns", "Train/mean_reward,Metrics/x/goals"]) == 0
    rows = [line for line in capsys.readouterr().out.splitlines() if line.startswith("| ") and "iteration" not in line]
    assert rows == ["| 1-2 | 15.250 | 1.500 |", "| 3-4 | 35.500 | 4.000 |"]
    with pytest.raises(SystemExit):
        tb_export.main([str(csv_path), "--at", "1", "--columns", "Loss/value_function"])
    assert "unknown column(s) ['Loss/value_function']" in capsys.readouterr().err


def test_reward_rates_side_by_side_with_totals(tmp_path, capsys):
    import reward_rates

    a = {"Episode_Reward/hold": 1.0, "Episode_Reward/pose": 2.5, "Metrics/object_pose/hamming_distance": 0.1}
    b = {"Episode_Reward/hold": 2.0, "Episode_Reward/bonus": -0.25}
    empty = {"Episode_Reward/hold": None}   # no finished episode: play.py writes null
    assert reward_rates.reward_rates(a) == {"hold": 1.0, "pose": 2.5}
    assert reward_rates.total({"hold": 1.0, "pose": 2.5}) == 3.5 and reward_rates.total({"hold": None}) is None
    paths = []
    for name, metrics in (("a", a), ("b", b), ("empty", empty)):
        paths.append(tmp_path / f"{name}.json")
        paths[-1].write_text(json.dumps({"metrics": metrics}))
    assert reward_rates.main([str(p) for p in paths]) == 0
    out = capsys.readouterr().out.splitlines()
    # A term that an evaluation's reward lacks pays it nothing.
    assert out[0] == "| term | a | b | empty |"
    assert out[2:] == ["| hold | 1.000 | 2.000 | - |", "| pose | 2.500 | 0.000 | 0.000 |",
                       "| bonus | 0.000 | -0.250 | 0.000 |", "| **total** | 3.500 | 1.750 | - |"]
    # Not a play.py evaluation: a clear error naming the file.
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"metrics": {"hamming_distance": 0.1}}))
    assert reward_rates.main([str(bad)]) == 2
    assert "bad.json' has no Episode_Reward/* metrics" in capsys.readouterr().err


def test_both_tables_reject_a_file_that_is_not_an_evaluation(tmp_path, capsys):
    import reward_rates

    text = tmp_path / "notes.json"
    text.write_text("not json")
    assert reward_rates.main([str(text)]) == 2
    assert "notes.json' is not JSON" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        results_table.main([str(tmp_path / "missing.json")])
    assert "no such file: '" in capsys.readouterr().err
