"""Throughput of one task on one device, measured in one run:

1. raw mujoco-warp physics steps/s on the task's compiled model (captured-graph replay),
2. env steps/s through every manager with random actions,
3. training steps/s of rsl-rl PPO (collection + learning),
4. the ratio env steps/s / (raw physics steps/s / decimation): 1.0 means the managers are free.

    python benchmarks/throughput.py --task Quadruped-Velocity --num_envs 8192

``--train_variant NAME:key=value,...`` (repeatable) also times training with those agent
settings on the same env, e.g. ``bf16:agent.algorithm.use_mixed_precision=true``, so that the
figures of all variants come from one run on one device.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import sys
import time
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def _sync(device: str) -> None:
    if device.startswith("cuda"):
        torch.cuda.synchronize(device)


def _timed(fn, reps: int, device: str) -> float:
    _sync(device)
    t0 = time.perf_counter()
    for _ in range(reps):
        fn()
    _sync(device)
    return time.perf_counter() - t0


def _time_calls(obj, method: str, device: str) -> list[float]:
    """Wrap ``obj.method`` so that each call's wall time (device synced around it) is appended to
    the returned list: the benchmark's split of a training iteration into collection and update."""
    inner, times = getattr(obj, method), []

    def timed(*args, **kwargs):
        _sync(device)
        t0 = time.perf_counter()
        out = inner(*args, **kwargs)
        _sync(device)
        times.append(time.perf_counter() - t0)
        return out

    setattr(obj, method, timed)
    return times


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--task", required=True)
    p.add_argument("--num_envs", type=int, default=4096)
    p.add_argument("--device", default="auto")
    p.add_argument("--physics_reps", type=int, default=200, help="env-steps worth of physics replays")
    p.add_argument("--env_steps", type=int, default=200)
    p.add_argument("--train_iterations", type=int, default=5)
    p.add_argument("--train_variant", action="append", default=[], metavar="NAME:key=value,...",
                   help="also time training with these agent.* overrides (repeatable)")
    p.add_argument("--json", default=None, help="also write the figures to this JSON file")
    p.add_argument("overrides", nargs="*")
    args = p.parse_args(argv)

    from contact_explicit.rl.runner import Runner, make_env
    from contact_explicit.tasks import load_task
    from contact_explicit.utils.io import write_json

    task = load_task(args.task, [*args.overrides, f"env.num_envs={args.num_envs}"])
    env = make_env(task, device=args.device, verbose=False)
    device, n, dec = env.device, env.num_envs, env.sim.cfg.decimation
    gpu = torch.cuda.get_device_name(device) if device.startswith("cuda") else "cpu"

    # 1. Raw physics: the same captured graph the env replays (decimation substeps per replay).
    env.sim.step()
    t = _timed(env.sim.step, args.physics_reps, device)
    raw_sps = n * dec * args.physics_reps / t

    # 2. Full env step with random actions.
    actions = torch.empty(n, env.num_actions, device=device)

    def env_step():
        actions.uniform_(-1.0, 1.0)
        env.step(actions)

    for _ in range(10):
        env_step()
    sync_note = ""
    if device.startswith("cuda"):
        # Prove the step path never waits for the GPU: torch raises on any synchronising call.
        torch.cuda.set_sync_debug_mode("error")
        try:
            for _ in range(env.cfg.log_interval + 1):  # covers a log flush too
                env_step()
            sync_note = f"  (no host sync in {env.cfg.log_interval + 1} steps: torch sync debug mode 'error')"
        except RuntimeError as err:  # report, do not lose the rest of the measurement
            sync_note = f"  (HOST SYNC in the step path: {str(err).splitlines()[0]})"
        finally:
            torch.cuda.set_sync_debug_mode(0)
    t = _timed(env_step, args.env_steps, device)
    env_sps = n * args.env_steps / t

    # 3. Training: rsl-rl collection + PPO update (no logging).
    env.cfg.log_interval = task.agent.num_steps_per_env
    variants = {"default": task.agent}
    for spec in args.train_variant:
        vname, _, keys = spec.partition(":")
        keys = [k for k in keys.split(",") if k]
        if not vname or not keys or any(not k.startswith("agent.") or "=" not in k for k in keys):
            p.error(f"--train_variant '{spec}': expected NAME:agent.key=value[,agent.key=value...]")
        variants[vname] = load_task(args.task, [*args.overrides, *keys]).agent
    train_sps_of: dict[str, float] = {}
    update_share_of: dict[str, float] = {}
    for vname, agent in variants.items():
        with contextlib.redirect_stdout(io.StringIO()):  # rsl-rl prints the model summaries
            runner = Runner(env, agent, task.name, log_dir=None, device=device)
        runner.learn(1)  # warm-up: allocations, cuDNN autotune
        update_s = _time_calls(runner.alg, "update", device)
        _sync(device)
        t0 = time.perf_counter()
        runner.learn(args.train_iterations)
        _sync(device)
        elapsed = time.perf_counter() - t0
        train_sps_of[vname] = n * agent.num_steps_per_env * args.train_iterations / elapsed
        update_share_of[vname] = sum(update_s) / elapsed
        # Each variant as soon as it is measured: a later one (a compile, say) may not finish.
        print(f"  measured training, {vname}: {train_sps_of[vname] / 1e6:.3f} M steps/s", flush=True)
        del runner
    train_sps = train_sps_of["default"]

    ratio = env_sps / (raw_sps / dec)
    figures = {
        "task": task.name, "device": gpu, "num_envs": n, "decimation": dec,
        "physics_steps_per_s": raw_sps, "env_steps_per_s": env_sps, "train_steps_per_s": train_sps,
        "env_to_physics_ratio": ratio,
        "train_steps_per_s_variants": {k: v for k, v in train_sps_of.items() if k != "default"},
        "ppo_update_share": update_share_of,
        "train_variants": {spec.partition(":")[0]: spec.partition(":")[2] for spec in args.train_variant},
    }
    print(f"\n{task.name} on {gpu}, {n} envs, decimation {dec}")
    print(f"  raw physics (graph replay) : {raw_sps / 1e6:8.2f} M physics steps/s  "
          f"(= {raw_sps / dec / 1e6:.2f} M env steps/s at decimation {dec})")
    print(f"  env step, all managers     : {env_sps / 1e6:8.3f} M env steps/s{sync_note}")
    print(f"  training (rsl-rl PPO)      : {train_sps / 1e6:8.3f} M steps/s  "
          f"(PPO update {update_share_of['default']:.0%} of the time)")
    for vname, sps in train_sps_of.items():
        if vname != "default":
            print(f"  training, variant {vname:9s}: {sps / 1e6:8.3f} M steps/s  ({sps / train_sps:.2f} x default; "
                  f"update {update_share_of[vname]:.0%})")
    print(f"  ratio env / (raw / dec)    : {ratio:8.3f}")
    overflow = env.sim.overflow_report()
    if overflow:
        print(f"  warning: {overflow}")
    if args.json:
        write_json(args.json, figures)
    return 0


if __name__ == "__main__":
    sys.exit(main())
