"""Torch operations launched per environment step, per manager: a device-independent proxy for
the launch overhead of the step path (each non-view op is one kernel on the GPU).

    python benchmarks/count_ops.py --task Quadruped-MultiGait

Counts top-level aten calls (nested calls inside an op are not counted) and leaves out pure
view/metadata ops (slicing, reshapes, expands), which launch no kernel.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import torch
from torch.profiler import ProfilerActivity, profile

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

VIEW_OPS = {
    "aten::as_strided", "aten::slice", "aten::view", "aten::expand", "aten::select", "aten::unbind",
    "aten::empty", "aten::empty_strided", "aten::empty_like", "aten::t", "aten::transpose", "aten::unsqueeze",
    "aten::squeeze", "aten::alias", "aten::_reshape_alias", "aten::reshape", "aten::flatten", "aten::detach",
    "aten::lift_fresh", "aten::resolve_conj", "aten::resolve_neg", "aten::permute", "aten::split", "aten::chunk",
    "aten::narrow", "aten::expand_as", "aten::view_as", "aten::contiguous", "aten::to", "aten::_unsafe_view",
    "aten::result_type",
}


def count_ops(fn, reps: int = 1) -> float:
    with profile(activities=[ProfilerActivity.CPU]) as prof:
        for _ in range(reps):
            fn()
    top = [e for e in prof.events() if e.name.startswith("aten::")
           and (e.cpu_parent is None or not e.cpu_parent.name.startswith("aten::"))]
    return sum(e.name not in VIEW_OPS for e in top) / reps


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--task", required=True)
    p.add_argument("--num_envs", type=int, default=4)
    args = p.parse_args(argv)
    from contact_explicit.rl.runner import make_env
    from contact_explicit.tasks import load_task

    env = make_env(load_task(args.task, [f"env.num_envs={args.num_envs}"]), device="cpu", verbose=False)
    actions = torch.zeros(env.num_envs, env.num_actions)
    for _ in range(3):
        env.step(actions)
    dt, none = env.step_dt, torch.zeros(env.num_envs, dtype=torch.bool)
    parts = {
        "actions": lambda: (env.action_manager.process(actions), env.action_manager.apply()),
        "terminations": env.termination_manager.compute,
        "rewards": lambda: env.reward_manager.compute(dt),
        "masked reset": lambda: env._reset_envs(none),
        "commands": lambda: env.command_manager.compute(dt),
        "interval events": lambda: env.event_manager.apply("interval", env._all, dt=dt),
        "observations": env.observation_manager.compute,
    }
    print(f"{args.task}: kernel-launching torch ops per env step")
    for name, fn in parts.items():
        print(f"  {name:16s} {count_ops(fn):6.0f}")
    print(f"  {'whole step':16s} {count_ops(lambda: env.step(actions), reps=10):6.0f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
