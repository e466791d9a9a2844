"""The command line the bimanual rollout analyses share (repose_error_axes.py, contact_error_axes.py,
repose_profile.py, repose_reachability.py, hand_sag.py): a checkpoint rolled out noise-free on one bimanual task, with the ranges as
configured (no curriculum), as play.py evaluates it."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def rollout_parser(doc: str, num_envs: int, steps: int) -> argparse.ArgumentParser:
    """A parser with --checkpoint, --task, --num_envs, --steps, --device, --json and the overrides;
    ``doc``'s first paragraph (the script's docstring) describes it."""
    p = argparse.ArgumentParser(description=doc.split("\n\n")[0])
    p.add_argument("--checkpoint", required=True, help="a Humanoid-Bimanual checkpoint")
    p.add_argument("--task", default="Humanoid-Bimanual")
    p.add_argument("--num_envs", type=int, default=num_envs, help=f"parallel envs (default {num_envs})")
    p.add_argument("--steps", type=int, default=steps, help=f"env steps to roll out (default {steps})")
    p.add_argument("--device", default="cpu")
    p.add_argument("--warmup_steps", type=int, default=50, help="first steps left out of the figures, as play.py (default 50)")
    p.add_argument("--json", default=None, metavar="FILE", help="also write the figures to FILE")
    p.add_argument("overrides", nargs="*", help="config overrides key=value, or recipe YAML files")
    return p


def parse_rollout_args(p: argparse.ArgumentParser, argv: list[str] | None) -> argparse.Namespace:
    """``p``'s arguments, with a rollout that outlasts its warm-up (else the parser's usage error)."""
    args = p.parse_args(argv)
    if not 0 <= args.warmup_steps < args.steps:
        p.error(f"--warmup_steps must be in [0, --steps={args.steps}), got {args.warmup_steps}")
    return args


def load_rollout(args: argparse.Namespace, bimanual_task: str):
    """``(env, policy)`` of ``args`` with only ``bimanual_task`` ('repose' or 'reorient') sampled, or
    None after printing the configuration error (the caller exits with status 2)."""
    from contact_explicit.rl.runner import load_for_rollout
    from contact_explicit.utils.config import ConfigError

    try:
        _, env, policy = load_for_rollout(args.task, [f"env.commands.object_pose.params.tasks=[{bimanual_task}]",
                                                      *args.overrides],
                                          args.checkpoint, args.num_envs, args.device, curricula=False)
    except ConfigError as err:
        print(f"error: {err}", file=sys.stderr)
        return None
    return env, policy
