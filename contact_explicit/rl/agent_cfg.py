"""Agent (rsl-rl runner) configuration."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal


@dataclass
class EvaluationCfg:
    """A deterministic evaluation every few iterations of training, in an env of its own built from
    the run's config with ``overrides`` on top (e.g. an object never trained on), so a run shows what
    its own rollouts cannot; logged under ``Eval/<name>/`` (``Eval/<name>/hamming_distance``...)."""

    every: int = 100
    """Iterations between evaluations, counted from iteration 0 (a resumed run keeps the spacing)."""
    num_envs: int = 256
    """Environments of the evaluation's env."""
    steps: int = 500
    """Env steps per evaluation."""
    warmup_steps: int = 50
    """Steps before the per-step measurements start (as play.py's ``--warmup_steps``)."""
    overrides: list[str] = field(default_factory=list)
    """Settings of the evaluation on top of the run's: ``key.path=value`` or a recipe YAML's path."""
    report: list[str] = field(default_factory=list)
    """Metrics printed in the evaluation's line (``goals_reached_episode_mean``...); all are logged."""

    def __post_init__(self):
        for name in ("every", "num_envs", "steps"):
            if getattr(self, name) < 1:
                raise ValueError(f"{name} must be >= 1, got {getattr(self, name)}")
        if not 0 <= self.warmup_steps < self.steps:
            raise ValueError(f"warmup_steps must be in [0, steps={self.steps}), got {self.warmup_steps}")


@dataclass
class AgentCfg:
    """rsl-rl OnPolicyRunner settings; ``algorithm``, ``actor`` and ``critic`` are rsl-rl's own kwargs."""

    num_steps_per_env: int = 24
    """Rollout length per environment and iteration."""
    max_iterations: int = 1500
    """Learning iterations of a run (``--max_iterations`` overrides)."""
    save_interval: int = 100
    """Iterations between checkpoints."""
    experiment_name: str = ""
    """Log folder name under ``logs/``; empty uses the task name."""
    obs_groups: dict[str, list[str]] = field(default_factory=lambda: {"actor": ["policy"], "critic": ["critic"]})
    """Which observation groups the actor and the critic read."""
    algorithm: dict[str, Any] = field(default_factory=dict)
    """PPO kwargs with ``class_name`` (default EntropyDecayPPO)."""
    actor: dict[str, Any] = field(default_factory=dict)
    """Actor model kwargs with ``class_name`` (e.g. RNNModel with rnn_type gru)."""
    critic: dict[str, Any] = field(default_factory=dict)
    """Critic model kwargs with ``class_name``."""
    teacher: dict[str, Any] = field(default_factory=dict)
    """Teacher model kwargs with ``class_name``, for distillation (``algorithm.class_name``
    contact_explicit.rl.distillation:PolicyDistillation, whose student is ``actor``); empty for PPO."""
    logger: str = "tensorboard"
    """rsl-rl log writer: tensorboard, wandb or neptune."""
    init_at_random_ep_len: bool = True
    """Start training (a fresh run or a resume) with random episode lengths to decorrelate resets."""
    float32_matmul_precision: Literal["highest", "high", "medium"] = "highest"
    """``torch.set_float32_matmul_precision`` while this agent trains or plays: "high" lets float32
    matrix products use TF32 tensor cores on GPUs that have them (a process-wide setting)."""
    vectorised_trajectory_split: bool = True
    """Cut recurrent mini-batches into trajectories with contact_explicit.rl.storage's vectorised
    split and sync-free mini-batch generator (identical batches) instead of rsl-rl's
    per-trajectory loop and per-mini-batch host reads (a process-wide setting)."""
    evaluations: dict[str, EvaluationCfg] = field(default_factory=dict)
    """Evaluations run during training, by name (none by default; ``cfg/recipes/eval_*.yaml``)."""
    torch_compile_mode: Literal["default", "max-autotune-no-cudagraphs"] | None = None
    """``torch.compile`` mode of actor and critic (rsl-rl's option; its CUDA-graph modes do not work
    with PPO's several forward passes); None is off."""
