"""Why does PPO's adaptive learning rate sit at its floor? Train a few iterations and print, per
update, the KL divergence between the rollout's action distribution and the policy's after each
mini-batch step (the figure rsl-rl's adaptive schedule compares with 2 x ``desired_kl`` to divide
the rate by 1.5, and with ``desired_kl`` / 2 to multiply it).

The first mini-batch of an update comes before any optimizer step: its KL is zero when the
rollout's distributions and their recomputation in the update agree (recurrent states, observation
normalisation); the later ones say how far each step at the current rate moves the policy.

    python benchmarks/kl_probe.py --task Humanoid-Bimanual --num_envs 64 --device cpu \\
        --checkpoint checkpoints/Humanoid-Bimanual-crot1-it5742.pt --iterations 3 cfg/recipes/bimanual_lift.yaml

Arguments after the flags are train.py's overrides; the run's logs go to a temporary folder.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--task", required=True)
    p.add_argument("--checkpoint", required=True, help="a PPO checkpoint of the task (resumed)")
    p.add_argument("--iterations", type=int, default=3, help="PPO updates to probe (default 3)")
    p.add_argument("--num_envs", type=int, default=64)
    p.add_argument("--device", default="auto")
    p.add_argument("overrides", nargs="*", help="config overrides, as train.py takes them")
    args = p.parse_intermixed_args(argv)

    from rsl_rl.algorithms import PPO
    from rsl_rl.models.mlp_model import MLPModel

    import train

    kls: list[float] = []
    kl_divergence = MLPModel.get_kl_divergence
    ppo_update = PPO.update

    def recording_kl(self, old, new):
        kl = kl_divergence(self, old, new)
        kls.append(float(kl.mean()))  # a host read per mini-batch: this is a probe, not training
        return kl

    def reporting_update(self):
        kls.clear()
        rate = self.learning_rate
        losses = ppo_update(self)
        steps = " ".join(f"{kl:.2e}" for kl in kls)
        print(f"update at rate {rate:.2e} (ending at {self.learning_rate:.2e}), KL at each mini-batch "
              f"(the first before any step, the k-th after k - 1): {steps}", flush=True)
        return losses

    from contact_explicit.rl.runner import read_checkpoint_file

    iteration = int(read_checkpoint_file(args.checkpoint)["iter"])
    MLPModel.get_kl_divergence = recording_kl
    PPO.update = reporting_update
    try:
        with tempfile.TemporaryDirectory() as logs:
            return train.main(["--task", args.task, "--checkpoint", args.checkpoint, "--num_envs", str(args.num_envs),
                               "--device", args.device, "--log_root", logs,
                               "--max_iterations", str(iteration + 1 + args.iterations), *args.overrides])
    finally:
        MLPModel.get_kl_divergence = kl_divergence
        PPO.update = ppo_update


if __name__ == "__main__":
    sys.exit(main())
