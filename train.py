"""Train a task with rsl-rl PPO.

    python train.py --task Quadruped-Velocity
    python train.py --task Quadruped-Velocity --num_envs 8192 --max_iterations 500 env.sim.dt=0.004
    python train.py --task Quadruped-Velocity --resume               # latest run of the task
    python train.py --task Quadruped-Velocity --checkpoint logs/.../model_400.pt
    python train.py --task Humanoid-Bimanual --checkpoint ckpt.pt --as_trained   # under the settings it was trained with
    python train.py --task Humanoid-Bimanual --init_from checkpoints/Humanoid-Bimanual-Reorient.pt
    python train.py --task list

Trailing ``key.path=value`` arguments override any field of the task's YAML; a trailing path to a
YAML file (laid out as a task file) merges a whole set of settings, in order with the others:

    python train.py --task Humanoid-Bimanual --init_from checkpoints/Humanoid-Bimanual-crot1-it5742.pt \
        cfg/recipes/bimanual_lift.yaml env.events.hands_on_object.params.fraction=0.5
"""

from __future__ import annotations

import argparse
import contextlib
import signal
import sys
from datetime import datetime
from pathlib import Path

import yaml

#: Environments used when training on the CPU without an explicit --num_envs.
CPU_NUM_ENVS = 64


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--task", required=True, help="task name (or 'list')")
    p.add_argument("--num_envs", type=int, default=None, help="parallel environments (default: the task's)")
    p.add_argument("--max_iterations", type=int, default=None, help="learning iterations (default: the task's)")
    p.add_argument("--device", default="auto", help="auto, cpu, cuda or cuda:N (default auto)")
    p.add_argument("--seed", type=int, default=None, help="random seed (default: the task's)")
    p.add_argument("--resume", action="store_true", help="continue the latest run of this task")
    p.add_argument("--checkpoint", default=None, help="checkpoint to start from (implies --resume)")
    p.add_argument("--init_from", default=None, metavar="CHECKPOINT",
                   help="start a new run from this checkpoint's networks (any task with the same observation and "
                        "action sizes); optimizer, iteration and curricula start afresh")
    p.add_argument("--as_trained", action="store_true",
                   help="take the env and agent settings from the checkpoint the run starts from (--checkpoint, "
                        "--resume or --init_from: its recipes and overrides), the trailing overrides and flags on top")
    p.add_argument("--log_root", default="logs", help="root folder of run logs (default logs)")
    p.add_argument("--run_name", default="", help="suffix of the run folder name")
    p.add_argument("overrides", nargs="*", help="config overrides: key.path=value, or a YAML file of settings (cfg/recipes/)")
    # Flags and key=value overrides in any order (parse_args stops the overrides at the first flag).
    return p.parse_intermixed_args(argv)


def latest_checkpoint(task_dir: Path) -> Path:
    """The newest ``model_*.pt`` of the newest run folder under ``task_dir``."""
    runs = sorted((d for d in task_dir.glob("*") if d.is_dir() and any(d.glob("model_*.pt"))), key=lambda d: d.name)
    if not runs:
        raise SystemExit(f"error: --resume found no run with a checkpoint under '{task_dir}'")
    ckpts = sorted(runs[-1].glob("model_*.pt"), key=lambda f: int(f.stem.split("_")[1]))
    return ckpts[-1]


def start_checkpoint(args) -> Path | None:
    """The checkpoint a run starts from: --checkpoint, with --resume the latest of the task's runs
    (under the task file's experiment name: the overrides may name keys that only the recorded
    config has), or --init_from; None for a run from scratch."""
    from contact_explicit.tasks import load_task

    if args.checkpoint or args.init_from:
        return Path(args.checkpoint or args.init_from)
    if args.resume:
        task = load_task(args.task)
        return latest_checkpoint(Path(args.log_root) / (task.agent.experiment_name or task.name))
    return None


def main(argv=None) -> int:
    args = parse_args(argv)
    from contact_explicit.sim.simulation import resolve_device
    from contact_explicit.rl.trained_config import read_trained_config
    from contact_explicit.tasks import list_tasks, load_task
    from contact_explicit.utils.config import ConfigError

    if args.task == "list":
        for name, desc in list_tasks().items():
            print(f"{name:32s} {desc}")
        return 0
    try:
        overrides = list(args.overrides)
        if args.num_envs is not None:
            overrides.append(f"env.num_envs={args.num_envs}")
        elif resolve_device(args.device) == "cpu":
            # Thousands of worlds are for the GPU; on warp's CPU device a small batch keeps
            # iterations to seconds so the default run shows progress.
            overrides.append(f"env.num_envs={CPU_NUM_ENVS}")
            print(f"note: no GPU, training {CPU_NUM_ENVS} envs on the CPU (--num_envs to change)")
        if args.init_from and (args.resume or args.checkpoint):
            raise ConfigError("--init_from starts a new run; it cannot be combined with --resume or --checkpoint")
        if args.seed is not None:
            overrides.append(f"seed={args.seed}")
        if args.max_iterations is not None:
            overrides.append(f"agent.max_iterations={args.max_iterations}")
        if args.as_trained:
            source = start_checkpoint(args)
            if args.resume and not args.checkpoint:
                args.checkpoint = str(source)  # the run found here, whatever experiment name it recorded
            if source is None:
                raise ConfigError("--as_trained takes the settings of the checkpoint a run starts from: "
                                  "give --checkpoint, --resume or --init_from")
            task = load_task(args.task, overrides, **read_trained_config(source, ("env", "agent")))
        else:
            task = load_task(args.task, overrides)
        if task.env.num_envs < 1:
            raise ConfigError(f"--num_envs must be >= 1, got {task.env.num_envs}")
        return train(task, args)
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2


def train(task, args) -> int:
    import torch

    from contact_explicit.rl.periodic_evaluation import build_evaluations
    from contact_explicit.rl.runner import Runner, make_env
    from contact_explicit.utils.config import ConfigError, to_dict
    from contact_explicit.rl.distributed import distributed_context

    dist = distributed_context(args.device, task.seed)
    torch.manual_seed(dist.seed)
    task.env.log_interval = task.agent.num_steps_per_env
    resume_from = Path(args.checkpoint) if args.checkpoint else None
    task_dir = Path(args.log_root) / (task.agent.experiment_name or task.name)
    if args.resume and resume_from is None:
        resume_from = latest_checkpoint(task_dir)

    env = make_env(task, device=dist.device, verbose=dist.is_main)
    stamp = datetime.now().strftime("%Y-%m-%d_%H-%M-%S") + (f"_{args.run_name}" if args.run_name else "")
    log_dir = task_dir / stamp if dist.is_main else None
    task_dict = to_dict(task)
    runner = Runner(env, task.agent, task.name, str(log_dir) if log_dir else None, dist.device, task_dict=task_dict)
    if resume_from is not None:
        runner.load(str(resume_from))
        runner.current_learning_iteration += 1
        print(f"resumed from {resume_from} at iteration {runner.current_learning_iteration}")
        for line in resume_config_note(runner.loaded_infos, task, env.robot.cfg):
            print(line)
        if runner.loaded_infos.get("slim"):
            # A distillation keeps its own rate: the recorded one is the PPO run's.
            recorded = runner.loaded_infos.get("learning_rate") == runner.alg.learning_rate
            print(f"note: '{resume_from}' is a slim checkpoint (no optimizer state): the optimizer starts afresh "
                  f"at learning rate {runner.alg.learning_rate:.2e} "
                  f"({'the one it was saved with' if recorded else 'the config value'})")
    elif args.init_from:
        infos = runner.init_from(args.init_from)
        print(f"initialised from {args.init_from} (trained for {infos.get('task', 'an unnamed task')}): "
              "networks only, a new run")
    remaining = task.agent.max_iterations - (runner.current_learning_iteration if resume_from else 0)
    if resume_from is not None and remaining <= 0:
        # agent.max_iterations counts from the run's start: a resume below it would train nothing.
        raise ConfigError(f"agent.max_iterations={task.agent.max_iterations} leaves nothing to train after "
                          f"iteration {runner.current_learning_iteration - 1} of '{resume_from}'; give a larger "
                          f"total, e.g. --max_iterations {runner.current_learning_iteration + task.agent.max_iterations}")
    if dist.is_main:
        # After the checks above, so that a refused run builds no evaluation envs; before the log
        # folder, so that a bad evaluation leaves no empty run behind.
        runner.evaluations = build_evaluations(task, env)
    if log_dir is not None:
        log_dir.mkdir(parents=True, exist_ok=True)
        (log_dir / "task.yaml").write_text(yaml.safe_dump(task_dict, sort_keys=False))
        (log_dir / "robot.yaml").write_text(yaml.safe_dump(runner.robot_cfg_record, sort_keys=False))
        print(f"logging to {log_dir}")
    try:
        with _signals_interrupt():
            # A resume too: its envs are new, and without random lengths every one of them would reset
            # at once, episode after episode (the curriculum leaves those cut-short episodes unjudged).
            runner.learn(num_learning_iterations=remaining, init_at_random_ep_len=task.agent.init_at_random_ep_len)
    except KeyboardInterrupt:
        # Ctrl-C, SIGINT or SIGTERM keeps the work since the last periodic checkpoint.
        if log_dir is None:
            return 130
        path = log_dir / f"model_{runner.current_learning_iteration}.pt"
        with _signals_ignored():
            # A second signal (Ctrl-C pressed twice, or one from a wrapper too) must not cut the save short.
            if not path.exists():
                runner.save(str(path))
        runner.logger.stop_logging_writer()
        print(f"interrupted: saved {path}")
        return 130
    overflow = env.sim.overflow_report()
    if overflow:
        print(f"warning: {overflow}", file=sys.stderr)
    return 0


#: Env settings a resumed run sets itself (``--num_envs``; the log window, tied to the rollout length).
RESUME_SETTINGS = ("env.num_envs", "env.log_interval")


def resume_config_note(infos: dict, task, robot, most: int = 12) -> list[str]:
    """Lines naming the env and robot settings in which a resumed run differs from its
    checkpoint's training config (a recipe or override not passed again, or the task or robot
    changed since), so that a run does not go on under other settings unannounced; none when
    they agree."""
    from contact_explicit.rl.trained_config import change_note, config_differences

    changes = config_differences(infos, task, robot, skip=RESUME_SETTINGS)
    if not changes:
        return []
    return change_note(f"[{task.name}] note: resuming under {len(changes)} setting(s) that differ from the checkpoint's "
                       "training config (pass the run's recipes and overrides again to go on as before):",
                       [(None, changes)], most)


@contextlib.contextmanager
def _stop_signals(handler):
    """Handle SIGINT and SIGTERM with ``handler`` inside the block (the previous handlers restored after)."""
    previous = {sig: signal.signal(sig, handler) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for sig, old in previous.items():
            signal.signal(sig, old)


def _signals_ignored():
    """Ignore SIGINT and SIGTERM inside the block."""
    return _stop_signals(signal.SIG_IGN)


def _signals_interrupt():
    """Make SIGINT and SIGTERM raise KeyboardInterrupt while training, so that both end the run
    with a checkpoint: a shell starts background jobs (`python train.py ... &`) with SIGINT
    ignored, and schedulers and `timeout` stop a job with SIGTERM."""
    def interrupt(signum, frame):
        raise KeyboardInterrupt(signal.Signals(signum).name)

    return _stop_signals(interrupt)


if __name__ == "__main__":
    from contact_explicit.rl.distributed import set_nccl_defaults

    set_nccl_defaults()
    sys.exit(main())
