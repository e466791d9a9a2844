"""PPO with a decaying entropy coefficient (rsl-rl's PPO has no schedule) and, as an option, a
fused optimizer step."""

from __future__ import annotations

from rsl_rl.algorithms import PPO


class EntropyDecayPPO(PPO):
    """PPO whose entropy coefficient decays linearly from ``entropy_coef`` to ``entropy_coef_final``
    over ``entropy_decay_updates`` updates; the update counter is saved with the checkpoint so a
    resumed run continues the schedule where it stopped.

    ``fused_optimizer`` rebuilds rsl-rl's optimizer with ``fused=True``: one kernel per step for
    all parameters instead of a few per parameter tensor (the same update; the PPO update is
    bound by many small kernels, see docs/benchmarks.md)."""

    def __init__(self, *args, entropy_coef_final: float = 0.0, entropy_decay_updates: int = 1000,
                 fused_optimizer: bool = False, **kwargs):
        super().__init__(*args, **kwargs)
        if entropy_decay_updates < 1:
            raise ValueError(f"entropy_decay_updates must be >= 1, got {entropy_decay_updates}")
        if fused_optimizer:
            opt = self.optimizer
            if "fused" not in opt.defaults:
                raise ValueError(f"fused_optimizer: {type(opt).__name__} has no fused implementation; "
                                 "use optimizer adam or adamw, or fused_optimizer false")
            self.optimizer = type(opt)(opt.param_groups[0]["params"], lr=self.learning_rate, fused=True)
        self.entropy_coef_init = self.entropy_coef
        self.entropy_coef_final = entropy_coef_final
        self.entropy_decay_updates = entropy_decay_updates
        self.num_updates = 0

    def entropy_coef_at(self, update: int) -> float:
        """The coefficient used by update number ``update`` (0-based)."""
        frac = min(update / self.entropy_decay_updates, 1.0)
        return self.entropy_coef_init + frac * (self.entropy_coef_final - self.entropy_coef_init)

    def update(self) -> dict:
        self.entropy_coef = self.entropy_coef_at(self.num_updates)
        loss_dict = super().update()
        self.num_updates += 1
        loss_dict["entropy_coef"] = self.entropy_coef
        return loss_dict

    def save(self) -> dict:
        return {**super().save(), "num_updates": self.num_updates}

    def load(self, loaded_dict: dict, load_cfg: dict | None, strict: bool):
        # A new run from another run's networks (load_cfg iteration False) restarts the schedule.
        resumes = load_cfg is None or load_cfg.get("iteration", True)
        self.num_updates = int(loaded_dict.get("num_updates", 0)) if resumes else 0
        self.entropy_coef = self.entropy_coef_at(self.num_updates)
        return super().load(loaded_dict, load_cfg, strict)
