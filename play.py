"""Run a trained policy deterministically, report task metrics, record video, export the policy.

    python play.py --task Quadruped-Velocity                         # checkpoints/Quadruped-Velocity.pt
    python play.py --task Quadruped-Velocity --checkpoint logs/.../model_1499.pt --steps 2000
    python play.py --task Quadruped-Velocity --video out.mp4 --video_steps 500
    python play.py --task Quadruped-Velocity --export exported/      # policy.pt + policy.onnx, verified
    python play.py --task Humanoid-Bimanual --checkpoint ckpt.pt --as_trained   # the settings it was trained under
    python play.py --task Quadruped-Velocity --random --num_envs 4   # untrained policy (smoke test)
    python play.py --task list

Trailing ``key.path=value`` arguments (e.g. ``env.observations.policy.enable_corruption=false``)
and YAML files of settings (``cfg/recipes/``) override the task's YAML, as in train.py. Exit
code 2 means a configuration error (unknown task, missing or mismatched checkpoint, bad override).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

REPO_ROOT = Path(__file__).resolve().parent
#: Committed checkpoints, one per task: checkpoints/<task name>.pt.
CHECKPOINT_DIR = REPO_ROOT / "checkpoints"
#: Largest |jit - live| action difference accepted by --export's check.
EXPORT_TOLERANCE = 1e-4
PROGRESS_EVERY = 200


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--task", required=True, help="task name (or 'list')")
    src = p.add_mutually_exclusive_group()
    src.add_argument("--checkpoint", default=None,
                     help="checkpoint to play (default: the committed checkpoints/<task>.pt if it exists)")
    src.add_argument("--random", action="store_true", help="play the untrained (randomly initialised) policy")
    p.add_argument("--from_task", default=None, metavar="TASK",
                   help="the task the checkpoint was trained for, to play it on --task when both have the same "
                        "observation and action sizes (e.g. a Humanoid-Bimanual policy on Humanoid-Bimanual-Reorient)")
    p.add_argument("--as_trained", action="store_true",
                   help="play under the env settings the checkpoint was trained with (its recipes and overrides, "
                        "training's start states and observation noise included; curricula stay off), with the "
                        "trailing overrides applied on top")
    p.add_argument("--num_envs", type=int, default=16, help="parallel environments (default 16)")
    p.add_argument("--steps", type=int, default=1000, help="environment steps to evaluate (default 1000)")
    p.add_argument("--warmup_steps", type=int, default=50,
                   help="steps before the per-step velocity errors are measured (default 50)")
    p.add_argument("--device", default="auto", help="auto, cpu, cuda or cuda:N (default auto)")
    p.add_argument("--seed", type=int, default=None, help="random seed (default: the task's)")
    p.add_argument("--video", default=None, metavar="FILE", help="record environment 0 to FILE (.mp4 or .gif)")
    p.add_argument("--video_steps", type=int, default=500, help="steps to record with --video (default 500)")
    p.add_argument("--export", default=None, metavar="DIR",
                   help="write DIR/policy.pt (TorchScript) and DIR/policy.onnx and check them")
    p.add_argument("--json", default=None, metavar="FILE", help="also write the metrics to FILE as JSON")
    p.add_argument("--save_slim", default=None, metavar="FILE",
                   help="write the checkpoint to FILE without optimizer state, on the CPU (the form to commit)")
    p.add_argument("overrides", nargs="*", help="config overrides: key.path=value, or a YAML file of settings (cfg/recipes/)")
    # Flags and key=value overrides in any order (parse_args stops the overrides at the first flag).
    return p.parse_intermixed_args(argv)


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    if args.video:
        # MuJoCo binds its OpenGL backend at first import: choose EGL before anything imports it.
        from contact_explicit.viz.video import ensure_headless_gl

        ensure_headless_gl()
    from contact_explicit.tasks import list_tasks, load_task
    from contact_explicit.rl.trained_config import read_trained_config
    from contact_explicit.tasks.registry import load_task_dict
    from contact_explicit.utils.config import ConfigError

    if args.task == "list":
        for name, desc in list_tasks().items():
            print(f"{name:32s} {desc}")
        return 0
    try:
        for flag in ("num_envs", "steps", "video_steps"):
            if getattr(args, flag) < 1:
                raise ConfigError(f"--{flag} must be >= 1, got {getattr(args, flag)}")
        if args.warmup_steps < 0:
            raise ConfigError(f"--warmup_steps must be >= 0, got {args.warmup_steps}")
        overrides = [*args.overrides, f"env.num_envs={args.num_envs}"]
        if args.seed is not None:
            overrides.append(f"seed={args.seed}")
        if args.as_trained and args.random:
            raise ConfigError("--as_trained needs a checkpoint to take the settings from; it cannot go with --random")
        # The task's name, not args.task, which may be a path to a task file.
        checkpoint = resolve_checkpoint(args, load_task_dict(args.task).get("name") or args.task)
        trained = read_trained_config(checkpoint) if args.as_trained else {}
        task = load_task(args.task, overrides, **trained)
        return play(task, args, checkpoint)
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2


def resolve_checkpoint(args: argparse.Namespace, task_name: str) -> Path | None:
    """The checkpoint to load: --checkpoint, else checkpoints/<task>.pt; None with --random."""
    from contact_explicit.utils.config import ConfigError

    if args.random:
        return None
    if args.checkpoint:
        path = Path(args.checkpoint)
        if not path.is_file():  # fail before the (slow) environment build; Runner.load checks the rest
            raise ConfigError(f"checkpoint '{path}' does not exist")
        return path
    committed = CHECKPOINT_DIR / f"{task_name}.pt"
    if committed.is_file():
        return committed
    raise ConfigError(f"no --checkpoint given and there is no committed checkpoint '{committed}'; "
                      "pass --checkpoint PATH (or --random for an untrained policy)")


def play(task: Any, args: argparse.Namespace, checkpoint: Path | None) -> int:
    import torch

    from contact_explicit.rl.evaluate import Evaluator, evaluate
    from contact_explicit.rl.runner import load_policy, make_env

    torch.manual_seed(task.seed)
    # Curricula schedule training (e.g. shrunk target ranges at the start); evaluation runs the task as defined.
    if task.env.curriculum:
        print(f"[{task.name}] curricula off for evaluation: {', '.join(task.env.curriculum)}")
        task.env.curriculum = {}
    env = make_env(task, device=args.device, verbose=False)
    # Checks the checkpoint against the task it was trained for and this env's sizes (ConfigError).
    runner, policy = load_policy(env, task, checkpoint, trained_for=args.from_task)
    source = checkpoint if checkpoint is not None else "untrained policy (--random)"
    print(f"[{task.name}] {env.num_envs} envs on {env.device}, policy: {source}")
    if checkpoint is not None:
        for line in training_config_note(runner.loaded_infos, task, env.robot.cfg):
            print(line)

    if args.save_slim and checkpoint is not None:
        from contact_explicit.rl.runner import save_slim_checkpoint

        print(f"wrote slim checkpoint {save_slim_checkpoint(checkpoint, args.save_slim)}")
    if args.export:
        if not export_policy(runner, policy, env, Path(args.export)):
            return 1

    recorder = open_recorder(env, args.video) if args.video else None
    start = time.time()

    def on_step(step: int, evaluator: Evaluator) -> None:
        nonlocal recorder
        if recorder is not None:
            recorder.add_frame(env.sim.qpos[0].cpu().numpy(), markers=goal_markers(env, 0))
            if step >= args.video_steps:
                print(f"wrote {recorder.frames_written} frames to {recorder.close()}")
                recorder = None
        if step % PROGRESS_EVERY == 0 or step == args.steps:
            print(progress_line(task.name, step, args.steps, evaluator.result(), time.time() - start,
                                env.num_envs), flush=True)

    try:
        metrics = evaluate(env, policy, args.steps, warmup_steps=args.warmup_steps, callback=on_step)
    finally:
        if recorder is not None:  # fewer steps than --video_steps
            print(f"wrote {recorder.frames_written} frames to {recorder.close()}")

    print(format_table(metrics))
    if args.json:
        write_metrics(Path(args.json), metrics, task.name, checkpoint, args,
                      iteration=runner.current_learning_iteration if checkpoint is not None else None)
        print(f"wrote {args.json}")
    overflow = env.sim.overflow_report()
    if overflow:
        print(f"warning: {overflow}", file=sys.stderr)
    return 0


#: Env settings that train.py and play.py set themselves (``--num_envs``; the log window, which
#: training ties to the rollout length; curricula, off in play), left out of the note below.
PLAY_SETTINGS = ("env.num_envs", "env.log_interval", "env.curriculum")
#: Settings that only change the rewards (noted last).
REWARD_SETTINGS = ("env.rewards",)


def training_config_note(infos: dict, task: Any, robot: Any, most: int = 12) -> list[str]:
    """Lines naming the env and robot settings in which this run differs from the checkpoint's
    training config (the user's overrides, or the task or robot changed since the checkpoint was
    trained), so that a policy played under other settings than it learnt under says so; none
    when they agree."""
    from contact_explicit.rl.trained_config import change_note, config_differences

    changes = config_differences(infos, task, robot, skip=PLAY_SETTINGS)
    if not changes:
        return []
    # Reward terms change the figures play reports, not what a policy does: listed after the rest,
    # so that a recipe's training-only terms do not crowd out the settings that change behaviour.
    rewards = [c for c in changes if c[0].startswith(REWARD_SETTINGS)]
    acting = [c for c in changes if not c[0].startswith(REWARD_SETTINGS)]
    return change_note(f"[{task.name}] note: {len(changes)} setting(s) differ from the checkpoint's training config:",
                       [(None, acting), ("  rewards only (they change the rewards reported, not the actions):", rewards)],
                       most)


# Video -------------------------------------------------------------------------------------

def goal_markers(env: Any, env_id: int) -> list:
    """Markers for the goals of every command term that draws them (contact targets by phase,
    object target poses)."""
    markers = []
    for term in env.command_manager.terms.values():
        draw = getattr(term, "debug_markers", None)
        if draw is not None:
            markers += draw(env_id)
    return markers


def open_recorder(env: Any, path: str) -> Any:
    """A VideoRecorder of env 0 that follows the robot's base, at the env's control rate."""
    from contact_explicit.utils.config import ConfigError
    from contact_explicit.viz.video import VideoRecorder

    try:
        return VideoRecorder(env.sim.mj_model, path, fps=1.0 / env.step_dt, track_body=env.robot.cfg.base_body)
    except (RuntimeError, ValueError) as err:  # no OpenGL context, missing imageio, odd path
        raise ConfigError(f"--video: {err}") from None


# Export ------------------------------------------------------------------------------------

def export_policy(runner: Any, policy: Any, env: Any, out_dir: Path, steps: int = 3) -> bool:
    """Write ``policy.pt`` and ``policy.onnx`` to ``out_dir`` and check them against ``policy``.

    The TorchScript module must reproduce the live policy's actions over ``steps`` recurrent
    steps of a batch-1 observation (the exports are batch-1 only) to within EXPORT_TOLERANCE;
    the ONNX file must pass ``onnx.checker`` (and match too when onnxruntime is installed).
    Leaves the live policy's recurrent state cleared. Returns False when a check fails.
    """
    import torch

    runner.export_policy_to_jit(str(out_dir), filename="policy.pt")
    runner.export_policy_to_onnx(str(out_dir), filename="policy.onnx")
    jit_path, onnx_path = out_dir / "policy.pt", out_dir / "policy.onnx"
    inline_onnx_weights(onnx_path)
    print(f"exported {jit_path} and {onnx_path}")

    # Distinct observations per step, so the check also covers the carried recurrent state.
    base = env.get_observations()[:1]
    gen = torch.Generator(device="cpu").manual_seed(0)
    inputs = [base.apply(lambda x: x + 0.1 * k * torch.randn(x.shape, generator=gen).to(x.device)) for k in range(steps)]
    flat = [torch.cat([obs[g] for g in policy.obs_groups], dim=-1).cpu() for obs in inputs]

    jit = torch.jit.load(str(jit_path), map_location="cpu")
    jit.eval()
    jit.reset()
    policy.reset()
    with torch.inference_mode():
        live = [policy(obs).cpu() for obs in inputs]
        scripted = [jit(x) for x in flat]
    policy.reset()  # drop the batch-1 hidden state before the evaluation rollout
    ok = True
    diff = max(float((a - b).abs().max()) for a, b in zip(live, scripted))
    status = "ok" if diff < EXPORT_TOLERANCE else "FAILED"
    print(f"export check: TorchScript vs live policy over {steps} steps: max |diff| {diff:.2e} ({status})")
    ok &= diff < EXPORT_TOLERANCE

    import onnx

    try:
        onnx.checker.check_model(onnx.load(str(onnx_path)))
        print("export check: onnx.checker ok")
    except Exception as err:  # onnx raises ValidationError and friends
        print(f"export check: onnx.checker FAILED: {err}", file=sys.stderr)
        return False
    onnx_diff = _onnxruntime_diff(onnx_path, flat, live)
    if onnx_diff is not None:
        status = "ok" if onnx_diff < EXPORT_TOLERANCE else "FAILED"
        print(f"export check: onnxruntime vs live policy over {steps} steps: max |diff| {onnx_diff:.2e} ({status})")
        ok &= onnx_diff < EXPORT_TOLERANCE
    if not ok:
        print(f"error: exported policy differs from the live policy by more than {EXPORT_TOLERANCE}", file=sys.stderr)
    return ok


def inline_onnx_weights(path: Path) -> None:
    """Rewrite ``path`` with its weights inside, deleting the side files torch's exporter wrote.

    torch's ONNX exporter stores weights in ``<name>.data`` next to the model; a single file is
    what deployment tools expect, and the policies are far below protobuf's 2 GB limit.
    """
    import onnx
    from onnx import external_data_helper

    header = onnx.load(str(path), load_external_data=False)
    side_files = {entry.value for tensor in header.graph.initializer
                  if external_data_helper.uses_external_data(tensor)
                  for entry in tensor.external_data if entry.key == "location"}
    if not side_files:
        return
    model = onnx.load(str(path))  # reads the side files' data into the tensors
    # Clear any "external" marks left (older onnx keeps them), or save_model writes the side file again.
    external_data_helper.convert_model_from_external_data(model)
    onnx.save_model(model, str(path), save_as_external_data=False)
    for name in side_files:
        (path.parent / name).unlink(missing_ok=True)


def _onnxruntime_diff(path: Path, flat: list[Any], live: list[Any]) -> float | None:
    """Max |onnx - live| action difference over the steps, feeding the recurrent state back; None
    when onnxruntime is not installed."""
    try:
        import onnxruntime as ort
    except ImportError:
        return None
    import numpy as np

    session = ort.InferenceSession(str(path), providers=["CPUExecutionProvider"])
    # Recurrent exports take h_in (and c_in) and return h_out (and c_out): start from zeros.
    state = {i.name: np.zeros(i.shape, dtype=np.float32) for i in session.get_inputs() if i.name != "obs"}
    out_names = [o.name for o in session.get_outputs()]
    diff = 0.0
    for x, want in zip(flat, live):
        outs = dict(zip(out_names, session.run(None, {"obs": x.numpy(), **state})))
        state = {name: outs[name.replace("_in", "_out")] for name in state}
        diff = max(diff, float(np.abs(outs["actions"] - want.numpy()).max()))
    return diff


# Reporting ---------------------------------------------------------------------------------

def progress_line(task_name: str, step: int, total: int, metrics: dict[str, float], elapsed: float,
                  num_envs: int) -> str:
    """One line of running metrics."""
    parts = [f"[{task_name}] step {step}/{total}", f"{step * num_envs / max(elapsed, 1e-9):.0f} env steps/s",
             f"episodes {metrics['episodes']:.0f}", f"fall rate {metrics['fall_rate']:.2f}"]
    if "velocity_error_xy" in metrics:
        parts.append(f"vel err {metrics['velocity_error_xy']:.3f} m/s")
        parts.append(f"yaw err {metrics['yaw_rate_error']:.3f} rad/s")
    return "  ".join(parts)


def format_table(metrics: dict[str, float]) -> str:
    """The metrics as an aligned two-column table."""
    width = max(len(k) for k in metrics)
    lines = [f"{'metric':<{width}}  value", f"{'-' * width}  {'-' * 10}"]
    for key, value in metrics.items():
        text = f"{value:.0f}" if key == "episodes" else f"{value:.4f}"
        lines.append(f"{key:<{width}}  {text:>10}")
    return "\n".join(lines)


def write_metrics(path: Path, metrics: dict[str, float], task_name: str, checkpoint: Path | None,
                  args: argparse.Namespace, iteration: int | None = None) -> None:
    """Write the metrics plus what produced them as JSON; NaN (nothing measured) becomes null."""
    from contact_explicit.utils.io import file_sha256, write_json

    data = {
        "task": task_name,
        "checkpoint": str(checkpoint) if checkpoint is not None else None,
        # The file's content, which outlives its path (evaluations on the GPU machine read copies in /tmp).
        "checkpoint_sha256": file_sha256(checkpoint) if checkpoint is not None else None,
        "checkpoint_iteration": iteration,
        "num_envs": args.num_envs,
        "steps": args.steps,
        "warmup_steps": args.warmup_steps,
        "overrides": list(args.overrides),
        "metrics": metrics,
    }
    write_json(path, data)


if __name__ == "__main__":
    from contact_explicit.rl.distributed import set_nccl_defaults

    set_nccl_defaults()
    sys.exit(main())
