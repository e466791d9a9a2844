"""Compile the warp kernels of tasks' simulations ahead of time for the GPU machine, here on the
CPU-only machine: a fresh GPU machine otherwise spends about 150 s compiling them before the
first training iteration, out of a 30-minute device budget.

Builds each task's env on the CPU with a few worlds and steps it, so that every kernel factory
of mujoco-warp has run, then compiles every warp module for ``sm_<arch>`` (as cubin and as PTX:
the GPU's warp takes the cubin or, with an older driver, the PTX) and packs those artifacts with
their metadata as one .tar.xz laid out as warp's kernel cache is. On the GPU machine
``source benchmarks/gpu_kernels.sh`` unpacks it into warp's kernel cache; a module whose hash
differs there (other code, other options) is simply compiled as before.

    python benchmarks/warp_aot.py --task Humanoid-Bimanual --task Quadruped-MultiGait
    # writes .gpu-kernels/kernels.tar.xz (git-ignored); carry ".gpu-kernels" with ".gpu-b"
    python benchmarks/warp_aot.py --task Humanoid-Bimanual \
        --task "Humanoid-Bimanual env.scene.objects.object.shape=cylinder env.scene.objects.object.size=[0.1,0.23]"

A ``--task`` value may carry config overrides after the name: scenes with other geom types
(an evaluation's cylinder or sphere) use other collision kernels.
"""

from __future__ import annotations

import argparse
import os
import shlex
import sys
import tarfile
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

#: Files of a compiled CUDA module that warp's cache lookup needs (sources and CPU objects stay behind).
CUDA_SUFFIXES = (".cubin", ".ptx", ".meta")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--task", action="append", required=True,
                   help="task whose kernels to compile, optionally followed by overrides (repeatable)")
    p.add_argument("--arch", type=int, default=90, help="CUDA architecture of the GPU machine (H100 and H200: 90)")
    p.add_argument("--out", default=str(ROOT / ".gpu-kernels" / "kernels.tar.xz"))
    p.add_argument("--steps", type=int, default=3, help="env steps per task (with a reset before)")
    p.add_argument("--max_modules", type=int, default=None, help="compile at most this many modules (a quick check)")
    p.add_argument("--all_modules", action="store_true",
                   help="also compile the modules that were imported but that no task's steps loaded "
                        "(several times longer; they would compile on the GPU only if some other code path used them)")
    args = p.parse_args(argv)

    import torch
    import warp as wp
    from warp._src.context import user_modules

    from contact_explicit.rl.runner import make_env
    from contact_explicit.tasks import load_task
    from contact_explicit.utils.config import ConfigError

    for spec in args.task:
        name, *overrides = shlex.split(spec)
        try:
            env = make_env(load_task(name, [*overrides, "env.num_envs=2"]), device="cpu", verbose=False)
        except ConfigError as err:
            print(f"error: {err}", file=sys.stderr)
            return 2
        env.reset()
        for _ in range(args.steps):
            env.step(torch.zeros(env.num_envs, env.num_actions))
        print(f"{spec}: {sum(1 for m in user_modules.values() if m.execs)} warp modules loaded so far")

    # One folder per module named as warp's cache names it, holding only the CUDA artifacts.
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    t0, compiled, failed = time.time(), 0, []
    # Only the modules the tasks' steps loaded, unless asked: mujoco-warp imports many more (other
    # geom pairs, solvers, gradients) that these scenes never launch; compiling those as well kept
    # the 2-core machine busy for over 20 minutes.
    modules = [m for m in user_modules.values() if m.kernels and (m.execs or args.all_modules)]
    modules.sort(key=lambda m: not m.execs)   # the ones the tasks loaded first
    with tempfile.TemporaryDirectory(prefix="warp_aot_") as tmpdir:
        staging = Path(tmpdir)
        for module in modules[:args.max_modules]:
            try:
                folder = staging / module.get_module_identifier()
                for use_ptx in (False, True):
                    wp.compile_aot_module(module, arch=args.arch, use_ptx=use_ptx, module_dir=folder)
                compiled += 1
            except Exception as err:  # a module that cannot compile here will compile on the GPU as before
                failed.append(f"{module.name} ({type(err).__name__})")
        tmp = out.with_suffix(out.suffix + ".tmp")
        files = sorted(f for f in staging.rglob("*") if f.is_file() and f.name.endswith(CUDA_SUFFIXES))
        with tarfile.open(tmp, "w:xz") as tar:
            for f in files:
                tar.add(f, arcname=str(f.relative_to(staging)))
        os.replace(tmp, out)   # an interrupted run never leaves a truncated archive behind
    print(f"compiled {compiled} modules for sm_{args.arch} in {time.time() - t0:.0f} s"
          f"{'; not compiled: ' + ', '.join(failed) if failed else ''}")
    print(f"wrote {out}: {len(files)} files, {out.stat().st_size / 1e6:.1f} MB (warp {wp.config.version})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
