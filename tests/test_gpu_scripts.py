"""benchmarks/gpu_jobs.sh, the script every GPU result goes through: what it returns, and that a
second call resumes each job from the first's checkpoint (same machine) or from carried ones."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tarfile
from pathlib import Path

import torch

ROOT = Path(__file__).resolve().parents[1]
SMALL = ("--device cpu agent.num_steps_per_env=4 agent.algorithm.num_mini_batches=2 "
         "agent.algorithm.entropy_decay_updates=4")


def gpu_jobs(tmp: Path, out: str, *jobs: str, init: Path | None = None) -> str:
    env = {**os.environ, "OUT": str(tmp / out), "STATE": str(tmp / "state"), "INIT": str(init or ""),
           "GPU_KERNELS": str(tmp / "no_kernels.tar.xz"),
           # the scripts call `python`: this interpreter, with the project installed
           "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}"}
    res = subprocess.run(["bash", "benchmarks/gpu_jobs.sh", "300", *jobs], cwd=ROOT, env=env, capture_output=True,
                         text=True, timeout=600)
    assert res.returncode == 0, res.stdout + res.stderr
    return res.stdout


def iteration(path: Path) -> int:
    return torch.load(path, weights_only=False, map_location="cpu")["iter"]


def test_gpu_jobs_returns_checkpoints_and_resumes_each_job(tmp_path):
    first = gpu_jobs(tmp_path, "out1", f"Quadruped-Velocity.a 4 --max_iterations 2 {SMALL}")
    assert "job Quadruped-Velocity.a: 4 --max_iterations 2" in first and "resume=none" in first
    out1 = tmp_path / "out1"
    assert sorted(p.name for p in out1.iterdir()) == ["Quadruped-Velocity.a.pt", "Quadruped-Velocity.a.slim.pt",
                                                     "logs.tar.gz"]
    assert iteration(out1 / "Quadruped-Velocity.a.pt") == 1   # rsl-rl numbers iterations from 0
    slim = torch.load(out1 / "Quadruped-Velocity.a.slim.pt", weights_only=False, map_location="cpu")
    assert "optimizer_state_dict" not in slim and slim["infos"]["slim"]
    with tarfile.open(out1 / "logs.tar.gz") as tar:
        names = tar.getnames()
    assert "job_Quadruped-Velocity.a.txt" in names and any("events.out.tfevents" in n for n in names)

    # Second call: job a resumes from the state the first left on this machine; job b, a variant
    # new to this machine, starts from the task's carried checkpoint (INIT/TASK.pt).
    carried = tmp_path / "carried"
    carried.mkdir()
    shutil.copy(out1 / "Quadruped-Velocity.a.slim.pt", carried / "Quadruped-Velocity.pt")
    second = gpu_jobs(tmp_path, "out2", f"Quadruped-Velocity.a 4 --max_iterations 4 {SMALL}",
                      f"Quadruped-Velocity.b 4 --max_iterations 3 {SMALL}", init=carried)
    state = tmp_path / "state"
    assert f"resume={state / 'Quadruped-Velocity.a.pt'}" in second
    assert f"resume={carried / 'Quadruped-Velocity.pt'}" in second
    # --max_iterations counts from the first run's start: each job trains only what is left.
    logs = {n: (state / f"run_Quadruped-Velocity.{n}" / "train_Quadruped-Velocity.log").read_text() for n in "ab"}
    assert f"resumed from {state / 'Quadruped-Velocity.a.pt'}" in logs["a"]
    assert f"resumed from {carried / 'Quadruped-Velocity.pt'}" in logs["b"]
    its = {n: [line.split()[2] for line in log.splitlines() if line.startswith("[Quadruped-Velocity] it ")]
           for n, log in logs.items()}
    assert its == {"a": ["3/4", "4/4"], "b": ["3/3"]}, its
    out2 = tmp_path / "out2"
    assert iteration(out2 / "Quadruped-Velocity.a.pt") == 3 and iteration(out2 / "Quadruped-Velocity.b.pt") == 2
