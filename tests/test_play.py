"""play.py on a freshly trained checkpoint: metrics, TorchScript/ONNX export, video, errors."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from ctypes.util import find_library
from pathlib import Path

import pytest

import play
import train

ROOT = Path(__file__).resolve().parents[1]
SMALL = ["agent.num_steps_per_env=4", "agent.algorithm.num_mini_batches=2"]


@pytest.fixture(scope="module")
def checkpoint(tmp_path_factory):
    root = tmp_path_factory.mktemp("logs")
    assert train.main(["--task", "Quadruped-Velocity", "--num_envs", "4", "--max_iterations", "1", "--device", "cpu",
                       "--log_root", str(root), *SMALL]) == 0
    (run,) = (root / "Quadruped-Velocity").iterdir()
    return run / "model_0.pt"


def test_play_reports_metrics_and_exports(checkpoint, tmp_path):
    out = tmp_path / "metrics.json"
    export = tmp_path / "exported"
    code = play.main(["--task", "Quadruped-Velocity", "--checkpoint", str(checkpoint), "--num_envs", "2",
                      "--steps", "40", "--warmup_steps", "5", "--device", "cpu", "--json", str(out),
                      "--export", str(export)])
    assert code == 0
    metrics = json.loads(out.read_text())["metrics"]
    assert metrics["velocity_error_xy"] is not None and metrics["velocity_error_xy"] >= 0.0
    assert (export / "policy.pt").is_file() and (export / "policy.onnx").is_file()


def test_play_errors(checkpoint, capsys):
    assert play.main(["--task", "Quadruped-Velocity", "--checkpoint", "/no/such.pt", "--device", "cpu"]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert play.main(["--task", "Quadruped-Velocity-Forward", "--checkpoint", str(checkpoint), "--num_envs", "2",
                      "--device", "cpu"]) == 2
    assert "trained for task 'Quadruped-Velocity'" in capsys.readouterr().err
    # Named explicitly, a policy plays on another task with the same sizes; sizes are still checked.
    assert play.main(["--task", "Quadruped-Velocity-Forward", "--from_task", "Quadruped-Velocity", "--checkpoint",
                      str(checkpoint), "--num_envs", "2", "--steps", "3", "--device", "cpu"]) == 0
    assert play.main(["--task", "Quadruped-Trot", "--from_task", "Quadruped-Velocity", "--checkpoint",
                      str(checkpoint), "--num_envs", "2", "--steps", "3", "--device", "cpu"]) == 2
    assert "has obs_dims=" in capsys.readouterr().err


def test_play_names_settings_that_differ_from_training(checkpoint, capsys):
    run = ["--task", "Quadruped-Velocity", "--checkpoint", str(checkpoint), "--num_envs", "2", "--steps", "2",
           "--device", "cpu"]
    assert play.main(run) == 0
    assert "differ from the checkpoint's training config" not in capsys.readouterr().out
    assert play.main([*run, "env.observations.policy.enable_corruption=false",
                      "env.rewards.track_lin_vel_xy.weight=2.5"]) == 0
    out = capsys.readouterr().out
    assert "2 setting(s) differ from the checkpoint's training config" in out
    assert "env.observations.policy.enable_corruption: trained True, now False" in out
    assert "env.rewards.track_lin_vel_xy.weight: trained 1.5, now 2.5" in out


def test_play_names_robot_changes_since_training(checkpoint, tmp_path, capsys):
    # The robot's YAML is not part of the task config: a spawn height or gain edited after training shows.
    from contact_explicit.robots.robot_cfg import ROBOT_CFG_DIR, ROBOTS_DIR

    text = (ROBOT_CFG_DIR / "go2.yaml").read_text()
    edits = {"mjcf: go2/go2.xml": f"mjcf: {ROBOTS_DIR / 'go2/go2.xml'}",
             "init_pos: [0.0, 0.0, 0.35]": "init_pos: [0.0, 0.0, 0.4]", "kp: 30.0": "kp: 31.0"}
    for old, new in edits.items():
        assert text.count(old) == 1, old
        text = text.replace(old, new)
    (tmp_path / "go2.yaml").write_text(text)
    assert play.main(["--task", "Quadruped-Velocity", "--checkpoint", str(checkpoint), "--num_envs", "2",
                      "--steps", "2", "--device", "cpu", f"env.scene.robot={tmp_path / 'go2.yaml'}"]) == 0
    out = capsys.readouterr().out
    assert "env.scene.robot: trained 'go2'" in out
    assert "robot.init_pos: trained [0.0, 0.0, 0.35], now [0.0, 0.0, 0.4]" in out
    assert "robot.joint_gains.kp (FL_hip_joint, FL_thigh_joint and 10 more): trained 30.0, now 31.0" in out
    assert "robot.mjcf_sha256" not in out  # the same MJCF file, named by another path


def test_play_as_trained_takes_the_env_settings_from_the_checkpoint(checkpoint, tmp_path, capsys):
    import torch

    # A checkpoint trained under a setting the task file does not have (as a recipe would leave it).
    data = torch.load(checkpoint, weights_only=False)
    data["infos"]["task_cfg"]["env"]["rewards"]["track_lin_vel_xy"]["weight"] = 2.5
    data["infos"]["task_cfg"]["env"]["observations"]["policy"]["enable_corruption"] = False
    edited = tmp_path / "edited.pt"
    torch.save(data, edited)
    run = ["--task", "Quadruped-Velocity", "--checkpoint", str(edited), "--num_envs", "2", "--steps", "2",
           "--device", "cpu"]
    assert play.main(run) == 0
    assert "2 setting(s) differ" in capsys.readouterr().out
    assert play.main([*run, "--as_trained"]) == 0
    assert "differ from the checkpoint's training config" not in capsys.readouterr().out
    # Overrides still apply on top of the trained settings, and the note names only them.
    assert play.main([*run, "--as_trained", "env.observations.policy.enable_corruption=true"]) == 0
    out = capsys.readouterr().out
    assert "1 setting(s) differ" in out and "enable_corruption: trained False, now True" in out

    assert play.main(["--task", "Quadruped-Velocity", "--random", "--as_trained", "--device", "cpu"]) == 2
    assert "--as_trained needs a checkpoint" in capsys.readouterr().err
    del data["infos"]["task_cfg"]
    torch.save(data, edited)
    assert play.main([*run, "--as_trained"]) == 2
    assert "holds no training config" in capsys.readouterr().err


@pytest.mark.skipif(find_library("EGL") is None, reason="EGL libraries missing (apt-get install libegl1 libgl1-mesa-dri)")
def test_play_records_video(checkpoint, tmp_path):
    # As the README runs it: no MUJOCO_GL and no display; play.py selects EGL before mujoco loads.
    video = tmp_path / "play.mp4"
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "DISPLAY")}
    res = subprocess.run([sys.executable, str(ROOT / "play.py"), "--task", "Quadruped-Velocity", "--checkpoint",
                          str(checkpoint), "--num_envs", "1", "--steps", "10", "--video", str(video),
                          "--video_steps", "10", "--device", "cpu"], env=env, capture_output=True, text=True, cwd=ROOT)
    assert res.returncode == 0, res.stderr
    assert video.is_file() and video.stat().st_size > 1000


def _play_committed(tmp_path, task: str, num_envs: int, steps: int, warmup_steps: int) -> dict:
    """Metrics of play.py on the task's committed checkpoint, noise-free observations."""
    out = tmp_path / "m.json"
    assert play.main(["--task", task, "--num_envs", str(num_envs), "--steps", str(steps), "--warmup_steps",
                      str(warmup_steps), "--device", "cpu", "--json", str(out),
                      "env.observations.policy.enable_corruption=false"]) == 0
    return json.loads(out.read_text())["metrics"]


def test_committed_checkpoint_plays_out_of_the_box(tmp_path):
    metrics = _play_committed(tmp_path, "Quadruped-Velocity", num_envs=2, steps=60, warmup_steps=10)
    # the trained policy tracks its commands; an untrained one is off by ~0.5 m/s
    assert metrics["velocity_error_xy"] < 0.3


def test_committed_multigait_checkpoint_follows_contact_plans(tmp_path):
    metrics = _play_committed(tmp_path, "Quadruped-MultiGait", num_envs=6, steps=90, warmup_steps=26)
    # the early checkpoint (docs/results.md: 0.22 over 1024 envs) against ~0.42 for an untrained policy
    assert metrics["hamming_distance"] < 0.3


def test_velocity_grid_on_the_committed_checkpoint(tmp_path):
    import importlib.util

    spec = importlib.util.spec_from_file_location("velocity_grid", ROOT / "benchmarks" / "velocity_grid.py")
    grid = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(grid)
    out = tmp_path / "grid.json"
    assert grid.main(["--task", "Quadruped-Velocity", "--checkpoint", str(ROOT / "checkpoints" / "Quadruped-Velocity.pt"),
                      "--vx", "0.0", "0.5", "--vy", "0.0", "--envs_per_cell", "1", "--steps", "80",
                      "--warmup_steps", "30", "--device", "cpu", "--json", str(out)]) == 0
    cells = json.loads(out.read_text())["grid"]
    assert set(cells) == {"+0.00,+0.00", "+0.50,+0.00"}
    assert all(0.0 <= e < 0.2 for e in cells.values())  # trained policy: well under the 0.5 m/s of standing still


def test_a_rollout_from_load_for_rollout_repeats():
    # Scripts that roll a policy out (plan_tracking, velocity_grid, reorient_turns) get the same
    # randomised env and the same states on every run: the setup seeds torch with the task's seed.
    import torch

    from contact_explicit.rl.runner import load_for_rollout

    def rollout():
        _, env, policy = load_for_rollout("Quadruped-Velocity", [], ROOT / "checkpoints" / "Quadruped-Velocity.pt",
                                          num_envs=2, device="cpu")
        obs = env.reset()
        with torch.inference_mode():
            for _ in range(5):
                obs, _, _, _ = env.step(policy(obs))
        return env.sim.qpos.clone(), env.command_manager.get("base_velocity").command.clone()

    (q1, c1), (q2, c2) = rollout(), rollout()
    assert torch.equal(c1, c2) and torch.equal(q1, q2)
    assert not torch.equal(c1[0], c1[1])  # the two envs drew different commands


def test_warp_kernels_compile_ahead_of_time_for_the_gpu(tmp_path):
    # One module is enough to check the packing: each compiled module brings its cubin, its PTX
    # and its metadata, under the module's cache folder, as warp's cache lookup expects.
    import subprocess
    import tarfile

    out = tmp_path / "kernels.tar.xz"
    root = Path(__file__).resolve().parents[1]
    run = subprocess.run([sys.executable, str(root / "benchmarks" / "warp_aot.py"), "--task", "Quadruped-Velocity",
                          "--max_modules", "1", "--steps", "1", "--out", str(out)], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr[-2000:]
    assert "compiled 1 modules for sm_90" in run.stdout
    names = tarfile.open(out).getnames()
    folders = {n.split("/")[0] for n in names}
    assert len(folders) == 1
    (folder,) = folders
    assert {f"{folder}/{folder}.sm90.cubin", f"{folder}/{folder}.sm90.ptx"} <= set(names)
    assert any(n.endswith(".meta") for n in names)


def test_settings_added_since_training_at_their_none_default_are_not_noted():
    from contact_explicit.tasks import load_task
    from contact_explicit.utils.config import to_dict

    task = load_task("Quadruped-Velocity")
    trained = to_dict(task)
    del trained["env"]["sim"]["integrator"]        # a checkpoint from before the key existed
    assert task.env.sim.integrator is None         # "the robot's", as it was
    assert play.training_config_note({"task_cfg": trained}, task, robot=None) == []
    del trained["env"]["sim"]["cone"]              # absent, but now set to a value: noted
    (head, line) = play.training_config_note({"task_cfg": trained}, task, robot=None)
    assert "1 setting(s) differ" in head and "env.sim.cone: trained '(absent)', now 'pyramidal'" in line


def test_reward_settings_are_noted_after_those_that_change_what_the_policy_does():
    from contact_explicit.tasks import load_task
    from contact_explicit.utils.config import to_dict

    task = load_task("Quadruped-Velocity")
    trained = to_dict(task)
    trained["env"]["rewards"]["track_lin_vel_xy"]["weight"] = 9.0   # "rewards" sorts before "sim"
    trained["env"]["sim"]["cone"] = "elliptic"
    head, acting, sub, reward = play.training_config_note({"task_cfg": trained}, task, robot=None)
    assert "2 setting(s) differ" in head
    assert acting.startswith("    env.sim.cone: trained 'elliptic'")
    assert "rewards only" in sub and reward.startswith("    env.rewards.track_lin_vel_xy.weight: trained 9.0")
    # A cap keeps the settings that change behaviour and counts what it leaves out.
    assert play.training_config_note({"task_cfg": trained}, task, robot=None, most=1)[1:] == [
        acting, "    ... and 1 more"]


def test_yaw_rate_sweep_tables_one_row_per_gait_and_band(tmp_path):
    env = {**os.environ, "STEPS": "60", "EXTRA": "--warmup_steps 5",
           "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"}
    res = subprocess.run(["bash", "benchmarks/yaw_rate_sweep.sh", "checkpoints/Quadruped-MultiGait.pt", str(tmp_path),
                          "2", "crawl", "0.0,0.5 2.0,3.0"], cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr
    rows = [line for line in res.stdout.splitlines() if line.startswith("| crawl |")]
    assert [r.split(" | ")[1] for r in rows] == ["0.0 - 0.5", "2.0 - 3.0"]
    for band in ("0.0-0.5", "2.0-3.0"):
        result = json.loads((tmp_path / f"crawl_yaw_{band}.json").read_text())
        # The band is the plans' own yaw rate: the task's per-gait scaling is off.
        assert "env.commands.contact_goal.params.max_stance_turn=null" in result["overrides"], result["overrides"]
        metrics = result["metrics"]
        assert 0.0 <= metrics["hamming_distance"] <= 1.0
        assert f"{metrics['hamming_distance']:.4f}" in rows[band == "2.0-3.0"]
