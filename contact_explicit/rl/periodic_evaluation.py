"""Evaluations during training: the policy rolled out deterministically, every few iterations, in
envs of their own (``agent.evaluations``), with the results in the run's log.

A run sees its own rollouts only; what it loses elsewhere, e.g. on an object it never trains on,
shows in none of them (docs/results.md, fiftieth to fifty-second sessions: box-only training lost
the cylinder's turns unseen). An evaluation here is :func:`~contact_explicit.rl.evaluate.evaluate`
on its env with the current actor, whose mode and recurrent state are put back after and whose
forward pass changes nothing (observation normalisers learn in the update only), from a random
stream of its own: a run trains the same with evaluations as without. Every evaluation
starts from the task's seed, so two iterations' results differ by the policy only.
"""

from __future__ import annotations

import contextlib
import difflib
import math
import time
from dataclasses import dataclass
from typing import Any

import torch

from contact_explicit.rl.agent_cfg import EvaluationCfg
from contact_explicit.rl.evaluate import evaluate, is_episode_metric
from contact_explicit.utils.config import ConfigError, to_dict

__all__ = ["PeriodicEvaluation", "build_evaluations", "seeded_rng"]


@contextlib.contextmanager
def seeded_rng(device: str | torch.device, seed: int):
    """Inside the block torch's random generators (the CPU's and ``device``'s) start from ``seed``;
    after it they continue as if the block had never drawn from them."""
    device = torch.device(device)
    with torch.random.fork_rng(devices=[device] if device.type == "cuda" else []):
        torch.manual_seed(seed)
        yield


@dataclass
class PeriodicEvaluation:
    """One of a run's ``agent.evaluations``: its settings, its env and the seed each run starts from."""

    name: str
    """Its key under ``agent.evaluations`` (the log's ``Eval/<name>/``)."""
    cfg: EvaluationCfg
    """How often, how long and what it reports."""
    env: Any
    """Its own env (``cfg.num_envs`` envs, noise-free policy observations, no curricula)."""
    seed: int
    """Random seed every evaluation starts from."""

    def due(self, iteration: int) -> bool:
        """Whether it runs after (0-based) training ``iteration``."""
        return (iteration + 1) % self.cfg.every == 0

    def run(self, actor: torch.nn.Module) -> dict[str, float]:
        """Metrics of rsl-rl model ``actor`` (:mod:`contact_explicit.rl.evaluate`); its mode and
        recurrent state are training's again after."""
        with _borrowed(actor) as policy, seeded_rng(self.env.device, self.seed):
            return evaluate(self.env, policy, self.cfg.steps, warmup_steps=self.cfg.warmup_steps)

    def report_line(self, task_name: str, iteration: int, metrics: dict[str, float], seconds: float) -> str:
        """The progress line of one evaluation: its reported metrics (``?`` for a key the results lack)."""
        shown = "  ".join(f"{key} {_number(metrics.get(key))}" for key in self.cfg.report)
        line = (f"[{task_name}] eval {self.name} at it {iteration + 1}: {self.env.num_envs} envs x "
                f"{self.cfg.steps} steps in {seconds:.1f} s  {shown}").rstrip()
        missing = [key for key in self.cfg.report if key not in metrics]
        if missing:
            close = difflib.get_close_matches(missing[0], metrics, n=1)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            line += (f"\n    note: no metric {', '.join(map(repr, missing))}{hint}; tensorboard's "
                     f"Eval/{self.name}/ has all of them")
        return line

    def __call__(self, actor: torch.nn.Module, iteration: int, writer: Any, task_name: str) -> dict[str, float]:
        """Run it, write every finite metric to ``writer`` (tensorboard's ``add_scalar``) as
        ``Eval/<name>/<metric>`` at ``iteration`` and print its line."""
        start = time.time()
        metrics = self.run(actor)
        for key, value in metrics.items():
            if isinstance(value, (int, float)) and math.isfinite(value):
                writer.add_scalar(f"Eval/{self.name}/{key}", value, iteration)
        print(self.report_line(task_name, iteration, metrics, time.time() - start), flush=True)
        return metrics


@contextlib.contextmanager
def _borrowed(actor: torch.nn.Module):
    """``actor`` in eval mode inside the block, its recurrent state the block's own; its mode and
    training's recurrent state are put back after. (A deep copy is not an option: the model keeps
    the last update's action distribution, whose tensors are not graph leaves.)"""
    hidden, training = actor.get_hidden_state(), actor.training
    actor.eval()
    try:
        yield actor
    finally:
        actor.train(training)
        actor.reset(hidden_state=hidden)  # without ``dones`` rsl-rl's reset sets the state as given


def _number(value: Any) -> str:
    return "?" if value is None else f"{value:.4g}"


def build_evaluations(task: Any, train_env: Any) -> list[PeriodicEvaluation]:
    """The evaluations of ``task.agent.evaluations``, each with its env on ``train_env``'s device:
    the run's config (``task``) with the evaluation's overrides on top. Bad overrides, ones that
    change the observation or action sizes the policy was built for, or a report of episode metrics
    from a rollout shorter than an episode raise :class:`ConfigError` naming the evaluation."""
    from contact_explicit.rl.runner import checkpoint_signature, make_env
    from contact_explicit.tasks import load_task

    evaluations = []
    for name, cfg in task.agent.evaluations.items():
        where = f"agent.evaluations.{name}"
        try:
            eval_task = load_task(task.name, [*cfg.overrides, f"env.num_envs={cfg.num_envs}",
                                              "env.observations.policy.enable_corruption=false"],
                                  env=to_dict(task.env), agent=to_dict(task.agent))
        except ConfigError as err:
            raise ConfigError(f"{where}: {err}") from None
        # Every env's first episode has ended (timed out at the latest) only after a full episode;
        # before that, episode means and shares are those of the episodes cut short, the failures.
        episode = eval_task.env.max_episode_length
        per_episode = [key for key in cfg.report if is_episode_metric(key)]
        if per_episode and cfg.steps < episode:
            raise ConfigError(f"{where}: reports {', '.join(map(repr, per_episode))}, taken over finished episodes, "
                              f"but its {cfg.steps} steps end only the episodes cut short (an episode is "
                              f"{episode} steps): set steps >= {episode} or report "
                              f"per-step metrics (e.g. object_rot_error_at_goal_end, goal_ends)")
        # Curricula steer training's commands; an evaluation samples the full ranges, as play.py does.
        eval_task.env.curriculum = {}
        # Building an env resets it, which draws random numbers: not from training's stream.
        with seeded_rng(train_env.device, task.seed):
            env = make_env(eval_task, device=train_env.device, verbose=False)
        sizes, trained = checkpoint_signature(env), checkpoint_signature(train_env)
        if sizes != trained:
            raise ConfigError(f"{where}: its overrides change the policy's inputs or outputs ({sizes}, "
                              f"training's {trained}); an evaluation can change the world, not the observations")
        evaluations.append(PeriodicEvaluation(name, cfg, env, task.seed))
    return evaluations
