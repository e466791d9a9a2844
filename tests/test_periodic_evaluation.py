"""Evaluations during training (``agent.evaluations``): logged, the same as a fresh evaluation of
the saved checkpoint, and without effect on training."""

from __future__ import annotations

import math

import pytest
import torch

import train
from contact_explicit.rl.evaluate import evaluate
from contact_explicit.rl.periodic_evaluation import build_evaluations, seeded_rng
from contact_explicit.rl.runner import load_policy, make_env
from contact_explicit.tasks import load_task
from contact_explicit.utils.config import ConfigError
from tb_export import read_events
from tests.conftest import small_task

TASK = "Quadruped-Velocity"
SMALL = ["--num_envs", "4", "--device", "cpu", "agent.num_steps_per_env=4", "agent.algorithm.num_mini_batches=2",
         "agent.save_interval=1"]
#: Forward walking only, in an env of 3: not what training samples.
EVAL_OVERRIDES = ["env.commands.base_velocity.params.lin_vel_x=[0.8,0.8]",
                  "env.commands.base_velocity.params.lin_vel_y=[0.0,0.0]"]
RECIPE = f"""
agent:
  evaluations:
    forward:
      every: 1
      num_envs: 3
      steps: 40
      warmup_steps: 2
      overrides: {EVAL_OVERRIDES}
      report: [velocity_error_xy, velcity_error_yaw]
"""


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Two iterations of training without and with an evaluation after each, from one seed."""
    root = tmp_path_factory.mktemp("evals")
    recipe = root / "eval_forward.yaml"
    recipe.write_text(RECIPE)
    out = {}
    for name, extra in (("plain", []), ("evaluated", [str(recipe)])):
        log_root = root / name
        assert train.main(["--task", TASK, "--max_iterations", "2", "--log_root", str(log_root), *SMALL, *extra]) == 0
        (out[name],) = (log_root / TASK).iterdir()
    return out


def test_evaluations_leave_training_as_it_was(runs):
    plain = torch.load(runs["plain"] / "model_1.pt", weights_only=False)
    evaluated = torch.load(runs["evaluated"] / "model_1.pt", weights_only=False)
    for part in ("actor_state_dict", "critic_state_dict"):
        assert plain[part].keys() == evaluated[part].keys()
        assert all(torch.equal(plain[part][k], evaluated[part][k]) for k in plain[part])


def test_evaluations_are_logged_after_each_due_iteration(runs, capsys):
    logged = read_events([str(p) for p in runs["evaluated"].glob("events.out.tfevents*")], ("Eval/",))
    assert sorted(logged) == [0, 1]
    assert {"Eval/forward/velocity_error_xy", "Eval/forward/yaw_rate_error"} <= set(logged[1])
    assert not read_events([str(p) for p in runs["plain"].glob("events.out.tfevents*")], ("Eval/",))


def test_an_evaluation_equals_a_fresh_evaluation_of_the_saved_checkpoint(runs):
    # The second evaluation (after iteration 1) ran on an env already evaluated once: it must still
    # measure the policy alone, as an evaluation of model_1.pt in a new env from the same seed does.
    logged = read_events([str(p) for p in runs["evaluated"].glob("events.out.tfevents*")], ("Eval/forward/",))[1]
    task = load_task(TASK, [*EVAL_OVERRIDES, "env.num_envs=3", "env.observations.policy.enable_corruption=false",
                            "agent.num_steps_per_env=4", "agent.algorithm.num_mini_batches=2"])
    task.env.curriculum = {}
    with seeded_rng("cpu", task.seed):
        env = make_env(task, device="cpu", verbose=False)
    _, policy = load_policy(env, task, runs["evaluated"] / "model_1.pt")
    with seeded_rng("cpu", task.seed):
        fresh = evaluate(env, policy, steps=40, warmup_steps=2)
    for key in ("velocity_error_xy", "yaw_rate_error"):
        assert math.isfinite(fresh[key])
        assert logged[f"Eval/forward/{key}"] == pytest.approx(fresh[key], rel=1e-5, abs=1e-7), key


def test_the_progress_shows_each_evaluation_and_names_an_unknown_metric(tmp_path, capsys):
    recipe = tmp_path / "eval.yaml"
    recipe.write_text(RECIPE)
    assert train.main(["--task", TASK, "--max_iterations", "1", "--log_root", str(tmp_path), *SMALL, str(recipe)]) == 0
    out = capsys.readouterr().out
    assert f"[{TASK}] eval forward at it 1: 3 envs x 40 steps" in out
    assert "velocity_error_xy 0." in out and "velcity_error_yaw ?" in out
    assert "note: no metric 'velcity_error_yaw' (did you mean 'velocity_error_xy'?)" in out


def test_bad_evaluations_are_named(monkeypatch):
    train_env = make_env(small_task(), device="cpu", verbose=False)
    bad_key = small_task(overrides=("agent.evaluations={fwd: {overrides: [env.sim.dtt=0.01]}}",))
    with pytest.raises(ConfigError, match=r"agent\.evaluations\.fwd: unknown config key .*dtt.*did you mean"):
        build_evaluations(bad_key, train_env)
    # An evaluation that changes what the policy sees cannot run the training's policy.
    other_obs = small_task(overrides=("agent.evaluations={fwd: {overrides: [env.observations.policy.terms.actions=null]}}",))
    with pytest.raises(ConfigError, match=r"agent\.evaluations\.fwd: its overrides change the policy's inputs"):
        build_evaluations(other_obs, train_env)
    with pytest.raises(ConfigError, match=r"agent\.evaluations\.fwd.*every must be >= 1, got 0"):
        small_task(overrides=("agent.evaluations={fwd: {every: 0}}",))
    # Episode means from a rollout shorter than an episode are those of the episodes cut short.
    short = small_task(overrides=("agent.evaluations={fwd: {steps: 40, warmup_steps: 2, report: [velocity_error_xy, fall_rate, "
                                  "goals_reached_episode_mean, Episode_Termination/base_contact]}}",))
    with pytest.raises(ConfigError, match=r"agent\.evaluations\.fwd: reports 'fall_rate', 'goals_reached_episode_mean', "
                                          r"'Episode_Termination/base_contact', taken over finished episodes, but its 40 "
                                          r"steps .*\(an episode is 1000 steps\): set steps >= 1000"):
        build_evaluations(short, train_env)
    # ... refused from the config, before any evaluation env is built (a bimanual one takes minutes).
    import contact_explicit.rl.runner as runner

    def no_build(*args, **kwargs):
        raise AssertionError("the evaluation env was built before its config was checked")

    monkeypatch.setattr(runner, "make_env", no_build)
    with pytest.raises(ConfigError, match=r"agent\.evaluations\.fwd: reports 'fall_rate'"):
        build_evaluations(short, train_env)
    with pytest.raises(ConfigError, match=r"warmup_steps must be in \[0, steps=10\), got 10"):
        small_task(overrides=("agent.evaluations={fwd: {steps: 10, warmup_steps: 10}}",))


def test_the_unseen_shapes_recipe_builds_its_evaluations():
    # The recipe's overrides are valid on the bimanual task, under the lifting recipe too (whose
    # held starts a reorient-only env refuses), and leave the policy's sizes alone.
    task = load_task("Humanoid-Bimanual", ["env.num_envs=2", "cfg/recipes/bimanual_lift.yaml",
                                           "cfg/recipes/eval_unseen_shapes.yaml",
                                           "agent.evaluations.cylinder_reorient.num_envs=2",
                                           "agent.evaluations.sphere_reorient.num_envs=2"])
    env = make_env(task, device="cpu", verbose=False)
    evaluations = build_evaluations(task, env)
    assert [e.name for e in evaluations] == ["cylinder_reorient", "sphere_reorient"]
    shapes = [e.env.cfg.scene.objects["object"].shape for e in evaluations]
    assert shapes == ["cylinder", "sphere"]
    assert all(e.env.num_envs == 2 and not e.env.cfg.curriculum for e in evaluations)
