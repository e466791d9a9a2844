"""Distilling task specialists into one policy: the routed teacher, the rollout-to-rollout teacher
state, and checkpoints that play and resume as PPO's do."""

from __future__ import annotations

import contextlib
import io

import pytest
import torch
from tensordict import TensorDict

import train
from contact_explicit.rl.runner import Runner, load_policy, make_env
from contact_explicit.tasks import load_task
from contact_explicit.utils.config import ConfigError

REPOSE = "checkpoints/Humanoid-Bimanual-crot1-it5742.pt"
REORIENT = "checkpoints/Humanoid-Bimanual-rsi-it1359.pt"
RECIPES = ["cfg/recipes/bimanual_lift.yaml", "cfg/recipes/bimanual_distill.yaml"]
ONEHOT_RECIPES = ["cfg/recipes/bimanual_lift.yaml", "cfg/recipes/bimanual_onehot_distill.yaml"]
CONTACT_EXPLICIT = "checkpoints/Humanoid-Bimanual-distill-gpu-it6712.pt"
SMALL = ["env.num_envs=4", "agent.num_steps_per_env=4", "agent.algorithm.gradient_length=4"]


def _distill_runner(*overrides: str):
    task = load_task("Humanoid-Bimanual", [*RECIPES, *SMALL, *overrides])
    env = make_env(task, device="cpu", verbose=False)
    with contextlib.redirect_stdout(io.StringIO()):  # rsl-rl prints the model summaries
        runner = Runner(env, task.agent, task.name, None, "cpu")
    return task, env, runner


@pytest.fixture(scope="module")
def distill():
    torch.manual_seed(0)
    return _distill_runner()


def test_teacher_answers_each_env_with_its_tasks_policy(distill):
    task, env, runner = distill
    obs = env.get_observations()
    route = obs["task"]
    assert set(route.sum(1).tolist()) == {1.0}
    is_repose = route[:, 0] > 0.5
    assert 0 < int(is_repose.sum()) < env.num_envs            # both tasks among the 4 envs (seeded draw)
    plain = load_task("Humanoid-Bimanual", ["cfg/recipes/g1_damped_arms.yaml", "env.num_envs=4"])
    expected = {}
    for name, path in (("repose", REPOSE), ("reorient", REORIENT)):
        _, policy = load_policy(env, plain, path)
        policy.reset()
        with torch.no_grad():
            expected[name] = policy(obs)
    teacher = runner.alg.teacher
    teacher.reset()
    with torch.no_grad():
        got = teacher(obs)
    assert torch.equal(got[is_repose], expected["repose"][is_repose])
    assert torch.equal(got[~is_repose], expected["reorient"][~is_repose])
    assert not torch.allclose(expected["repose"], expected["reorient"])   # the route matters


def test_the_teachers_recurrent_state_carries_on_across_an_update(distill):
    # rsl-rl's update would leave the teacher at the state it kept from the last update (None).
    _, env, runner = distill
    alg = runner.alg
    alg.teacher.reset()
    obs = env.get_observations()
    with torch.inference_mode():
        for _ in range(runner.cfg["num_steps_per_env"]):
            obs, rewards, dones, extras = env.step(alg.act(obs))
            alg.process_env_step(obs, rewards, dones, extras)
    before = [h.clone() for h in alg.teacher.get_hidden_state()]
    loss = alg.update()
    assert loss["behavior"] > 0.0
    after = alg.teacher.get_hidden_state()
    assert all(a is not None and torch.equal(a, b) for a, b in zip(after, before))


def test_distillation_checkpoint_plays_and_resumes_ppo(tmp_path, capsys):
    root = tmp_path / "logs"
    assert train.main(["--task", "Humanoid-Bimanual", "--device", "cpu", "--max_iterations", "2", "--log_root", str(root),
                       "--init_from", REPOSE, *RECIPES, *SMALL, "agent.save_interval=1"]) == 0
    assert "behavior loss" in capsys.readouterr().out
    (run,) = (root / "Humanoid-Bimanual").iterdir()
    data = torch.load(run / "model_1.pt", weights_only=False)
    assert set(data) >= {"actor_state_dict", "critic_state_dict"} and "optimizer_state_dict" not in data
    assert data["infos"]["slim"]
    assert data["infos"]["obs_dims"] == {"policy": 92, "critic": 95}     # not the teacher's route
    start = torch.load(REPOSE, weights_only=False)
    assert data["num_updates"] == start["num_updates"]     # PPO's entropy schedule goes on from there
    assert torch.equal(data["critic_state_dict"]["mlp.0.weight"], start["critic_state_dict"]["mlp.0.weight"])
    assert not torch.equal(data["actor_state_dict"]["mlp.0.weight"], start["actor_state_dict"]["mlp.0.weight"])
    # PPO, without the distillation recipe (and so without the route group), resumes from it.
    assert train.main(["--task", "Humanoid-Bimanual", "--device", "cpu", "--max_iterations", "3",
                       "--log_root", str(tmp_path / "ppo"), "--checkpoint", str(run / "model_1.pt"),
                       "cfg/recipes/bimanual_lift.yaml", "env.num_envs=4", "agent.num_steps_per_env=4",
                       "agent.algorithm.num_mini_batches=2"]) == 0
    out = capsys.readouterr().out
    assert "resumed from" in out and "ent coef 0.0010" in out   # the schedule's end, where it5742 stood


def test_bad_teacher_configs_are_rejected():
    with pytest.raises(ConfigError, match=r"teacher checkpoints: 3 given, but observation group 'task' has 2 columns"):
        _distill_runner(f"agent.teacher.checkpoints=[{REPOSE},{REPOSE},{REORIENT}]")
    with pytest.raises(ConfigError, match=r"teacher checkpoints: none given"):
        _distill_runner("agent.teacher.checkpoints=[]")
    with pytest.raises(ConfigError, match="checkpoint 'nope.pt' does not exist"):
        _distill_runner("agent.algorithm.critic_from=nope.pt")
    with pytest.raises(ConfigError, match=r"teacher route_group 'tasks' is not an observation group of the env"):
        _distill_runner("agent.teacher.route_group=tasks")
    with pytest.raises(ConfigError, match="checkpoint 'nope.pt' does not exist"):
        _distill_runner(f"agent.teacher.checkpoints=[nope.pt,{REORIENT}]")
    with pytest.raises(ConfigError, match="does not fit the teacher's observations"):
        _distill_runner("env.observations.policy.terms.base_height={func: base_height}")


def test_a_distillation_resumed_from_a_ppo_checkpoint_keeps_its_curriculum_and_its_own_rate(tmp_path, capsys):
    # The PPO run's recorded rate (1e-5) is not the distillation's; iteration and curriculum go on.
    assert train.main(["--task", "Humanoid-Bimanual", "--device", "cpu", "--max_iterations", "5744",
                       "--log_root", str(tmp_path), "--checkpoint", REPOSE, *RECIPES, *SMALL]) == 0
    out = capsys.readouterr().out
    assert f"resumed from {REPOSE} at iteration 5743" in out
    assert "learning rate 5.00e-04 (the config value)" in out
    (run,) = (tmp_path / "Humanoid-Bimanual").iterdir()
    data = torch.load(run / "model_5743.pt", weights_only=False)
    start = torch.load(REPOSE, weights_only=False)["infos"]["curriculum"]["terms"]["repose_ranges"]["range_scale"]
    assert data["infos"]["curriculum"]["terms"]["repose_ranges"]["range_scale"] == pytest.approx(start, abs=0.3)
    assert start > 0.5
    assert data["infos"]["learning_rate"] == pytest.approx(1e-5)    # for the PPO run that follows



def test_the_one_hot_student_is_taught_from_the_contact_explicit_observations():
    # The student sees the one-hot task id and the object's size; its teacher, the contact-explicit
    # policy, sees the contact goals through a group of its own, noise-free, and labels each env
    # exactly as that policy acts on its own task's observations.
    torch.manual_seed(0)
    task = load_task("Humanoid-Bimanual-OneHot", [*ONEHOT_RECIPES, *SMALL])
    ce = load_task("Humanoid-Bimanual", ["cfg/recipes/g1_damped_arms.yaml", "env.num_envs=4"])
    taught = task.env.observations["teacher"]
    policy_terms = ce.env.observations["policy"].terms
    assert not taught.enable_corruption and list(taught.terms) == list(policy_terms)
    for name, term in policy_terms.items():       # the same terms in the same order, the noise left out
        assert (taught.terms[name].func, taught.terms[name].params, taught.terms[name].scale) == \
            (term.func, term.params, term.scale), name
    assert "contact_locations" not in task.env.observations["policy"].terms
    env = make_env(task, device="cpu", verbose=False)
    with contextlib.redirect_stdout(io.StringIO()):
        runner = Runner(env, task.agent, task.name, None, "cpu")
    obs = env.get_observations()
    assert obs["teacher"].shape[-1] == 92 and obs["policy"].shape[-1] != 92
    ce_env = make_env(ce, device="cpu", verbose=False)
    _, policy = load_policy(ce_env, ce, CONTACT_EXPLICIT)
    policy.reset()
    runner.alg.teacher.reset()
    with torch.no_grad():
        expected = policy(TensorDict({"policy": obs["teacher"]}, batch_size=[env.num_envs]))
        got = runner.alg.teacher(obs)
    assert torch.equal(got, expected)
    # The critic starts as the teacher's (the student's actor cannot take its weights), for PPO after.
    saved = torch.load(CONTACT_EXPLICIT, weights_only=False)["critic_state_dict"]
    assert all(torch.equal(v, saved[k]) for k, v in runner.alg.critic.state_dict().items())
    # ... and the student is fresh, exploring at the recipe's 0.2.
    assert torch.allclose(runner.alg.student.distribution.std_param, torch.full((env.num_actions,), 0.2))
    # The curriculum starts where the teacher's stood.
    assert float(env.command_manager.get("object_pose").range_scale.min()) == pytest.approx(0.75)
