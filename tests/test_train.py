"""Training smoke run, checkpoints (atomic, resumable, checked on load), entropy schedule."""

from __future__ import annotations


import signal

import pytest
import torch

import train
from contact_explicit.rl.runner import Runner, check_checkpoint, make_env
from contact_explicit.utils.config import ConfigError
from tests.conftest import small_task

SMALL = ["--num_envs", "4", "--device", "cpu", "agent.num_steps_per_env=4", "agent.algorithm.num_mini_batches=2",
         "agent.save_interval=1", "agent.algorithm.entropy_decay_updates=4"]


@pytest.fixture(scope="module")
def trained_run(tmp_path_factory):
    root = tmp_path_factory.mktemp("logs")
    assert train.main(["--task", "Quadruped-Velocity", "--max_iterations", "2", "--log_root", str(root), *SMALL]) == 0
    (run,) = (root / "Quadruped-Velocity").iterdir()
    return root, run


def test_smoke_run_writes_checkpoints_config_and_logs(trained_run):
    _, run = trained_run
    names = {p.name for p in run.iterdir()}
    assert {"model_0.pt", "model_1.pt", "task.yaml"} <= names
    assert any(n.startswith("events.out.tfevents") for n in names)
    assert not any(".tmp" in n for n in names)  # atomic writes leave no partial files
    ckpt = torch.load(run / "model_1.pt", weights_only=False)
    assert ckpt["infos"]["task"] == "Quadruped-Velocity"
    assert ckpt["infos"]["obs_dims"] == {"policy": 48, "critic": 57}
    assert ckpt["num_updates"] == 2  # entropy schedule position travels with the checkpoint
    assert "agent" in (run / "task.yaml").read_text()


def test_resume_continues_iterations_and_entropy_schedule(trained_run, capsys):
    root, _ = trained_run
    assert train.main(["--task", "Quadruped-Velocity", "--max_iterations", "4", "--log_root", str(root),
                       "--resume", *SMALL]) == 0
    out = capsys.readouterr().out
    assert "resumed from" in out and "model_1.pt" in out
    assert "differ from the checkpoint's training config" not in out  # same settings, other --max_iterations
    newest = sorted((root / "Quadruped-Velocity").iterdir())[-1]
    ckpt = torch.load(newest / "model_3.pt", weights_only=False)
    assert ckpt["iter"] == 3 and ckpt["num_updates"] == 4


def test_resume_under_other_settings_names_them(trained_run, tmp_path, capsys):
    root, run = trained_run
    assert train.main(["--task", "Quadruped-Velocity", "--max_iterations", "3", "--log_root", str(tmp_path),
                       "--checkpoint", str(run / "model_1.pt"), *SMALL, "env.rewards.track_lin_vel_xy.weight=2.5"]) == 0
    out = capsys.readouterr().out
    assert "resuming under 1 setting(s) that differ from the checkpoint's training config" in out
    assert "env.rewards.track_lin_vel_xy.weight: trained 1.5, now 2.5" in out


def test_as_trained_resumes_under_the_checkpoints_settings(trained_run, tmp_path, capsys):
    root, run = trained_run
    # Neither SMALL's agent settings nor the edited reward are passed again: the checkpoint has them.
    data = torch.load(run / "model_1.pt", weights_only=False)
    data["infos"]["task_cfg"]["env"]["rewards"]["track_lin_vel_xy"]["weight"] = 2.5
    torch.save(data, tmp_path / "edited.pt")
    assert train.main(["--task", "Quadruped-Velocity", "--max_iterations", "3", "--log_root", str(tmp_path / "logs"),
                       "--checkpoint", str(tmp_path / "edited.pt"), "--as_trained", "--num_envs", "4",
                       "--device", "cpu"]) == 0
    assert "differ from the checkpoint's training config" not in capsys.readouterr().out
    (resumed,) = (tmp_path / "logs" / "Quadruped-Velocity").iterdir()
    cfg = torch.load(resumed / "model_2.pt", weights_only=False)["infos"]["task_cfg"]
    assert cfg["agent"]["num_steps_per_env"] == 4 and cfg["agent"]["max_iterations"] == 3
    assert cfg["env"]["rewards"]["track_lin_vel_xy"]["weight"] == 2.5

    assert train.main(["--task", "Quadruped-Velocity", "--as_trained", "--device", "cpu"]) == 2
    assert "give --checkpoint, --resume or --init_from" in capsys.readouterr().err


def test_entropy_coefficient_decays_linearly():
    task = small_task(overrides=("agent.algorithm.entropy_coef=0.01", "agent.algorithm.entropy_coef_final=0.002",
                                 "agent.algorithm.entropy_decay_updates=4"))
    runner = Runner(make_env(task, device="cpu", verbose=False), task.agent, task.name, None, "cpu")
    alg = runner.alg
    assert [round(alg.entropy_coef_at(u), 6) for u in (0, 2, 4, 10)] == [0.01, 0.006, 0.002, 0.002]


def test_checkpoint_errors(trained_run, tmp_path):
    _, run = trained_run
    with pytest.raises(ConfigError, match="checkpoint '.*nope.pt' does not exist"):
        check_checkpoint(tmp_path / "nope.pt", "Quadruped-Velocity", None)
    other = make_env(small_task("Quadruped-Velocity-Forward"), device="cpu", verbose=False)
    with pytest.raises(ConfigError, match="trained for task 'Quadruped-Velocity', not 'Quadruped-Velocity-Forward'"):
        check_checkpoint(run / "model_1.pt", "Quadruped-Velocity-Forward", other)
    bigger = make_env(small_task(overrides=("env.observations.policy.terms.height={func: base_height}",)),
                      device="cpu", verbose=False)
    with pytest.raises(ConfigError, match=r"has obs_dims=\{'policy': 48, 'critic': 57\} but task 'Quadruped-Velocity' "
                                          r"has \{'policy': 49, 'critic': 57\}"):
        check_checkpoint(run / "model_1.pt", "Quadruped-Velocity", bigger)
    garbage = tmp_path / "garbage.pt"
    garbage.write_text("not a checkpoint")
    with pytest.raises(ConfigError, match="cannot be read"):
        check_checkpoint(garbage, "Quadruped-Velocity", bigger)


def test_init_from_starts_a_new_run_of_another_task_from_the_networks(trained_run, tmp_path, capsys):
    root, run = trained_run
    ckpt = torch.load(run / "model_1.pt", weights_only=False)
    task = small_task("Quadruped-Velocity-Forward")
    runner = Runner(make_env(task, device="cpu", verbose=False), task.agent, task.name, None, "cpu")
    assert runner.init_from(str(run / "model_1.pt"))["task"] == "Quadruped-Velocity"
    assert runner.current_learning_iteration == 0
    assert ckpt["num_updates"] > 0 and runner.alg.num_updates == 0   # the entropy schedule restarts
    actor = runner.alg.actor.state_dict()
    assert actor.keys() == ckpt["actor_state_dict"].keys()
    assert all(torch.equal(actor[k], ckpt["actor_state_dict"][k]) for k in actor)
    # The CLI: a new run folder of the other task, counting from iteration 0.
    logs = tmp_path / "logs"
    assert train.main(["--task", "Quadruped-Velocity-Forward", "--max_iterations", "1", "--log_root", str(logs),
                       "--init_from", str(run / "model_1.pt"), *SMALL]) == 0
    assert "initialised from" in capsys.readouterr().out
    (new_run,) = (logs / "Quadruped-Velocity-Forward").iterdir()
    assert sorted(p.name for p in new_run.glob("model_*.pt")) == ["model_0.pt"]   # resumed, it would be model_3
    assert train.main(["--task", "Quadruped-Velocity", "--init_from", str(run / "model_1.pt"), "--resume",
                       *SMALL]) == 2
    assert "cannot be combined with --resume or --checkpoint" in capsys.readouterr().err
    # Sizes still have to match.
    assert train.main(["--task", "Quadruped-Velocity", "--init_from", str(run / "model_1.pt"), "--log_root",
                       str(logs), *SMALL, "env.observations.policy.terms.height={func: base_height}"]) == 2
    assert "but this task has" in capsys.readouterr().err


def test_cli_errors_exit_with_a_message(capsys):
    assert train.main(["--task", "Quadruped-Velocty", "--device", "cpu"]) == 2
    assert "unknown task 'Quadruped-Velocty'" in capsys.readouterr().err
    assert train.main(["--task", "Quadruped-Velocity", "--num_envs", "0", "--device", "cpu"]) == 2
    assert "num_envs must be >= 1, got 0" in capsys.readouterr().err
    assert train.main(["--task", "Quadruped-Velocity", "--device", "tpu"]) == 2
    assert "unknown device 'tpu'" in capsys.readouterr().err
    assert train.main(["--task", "Quadruped-Velocity", "--device", "cpu", "--checkpoint", "/no/such.pt",
                       "--num_envs", "2"]) == 2
    assert "checkpoint '/no/such.pt' does not exist" in capsys.readouterr().err


def test_task_list(capsys):
    assert train.main(["--task", "list"]) == 0
    assert "Quadruped-Velocity-Forward" in capsys.readouterr().out


def test_progress_line_reports_finished_episodes(tmp_path, capsys):
    assert train.main(["--task", "Quadruped-Velocity", "--max_iterations", "2", "--log_root", str(tmp_path), *SMALL,
                       "env.episode_length_s=0.1"]) == 0
    lines = [l for l in capsys.readouterr().out.splitlines() if l.startswith("[Quadruped-Velocity] it 2/2")]
    assert lines and "ep len 5 " in lines[0]  # 0.1 s episodes are 5 steps of 20 ms


def nan_reward(env):
    return torch.full((env.num_envs,), float("nan"))


def test_nan_from_the_env_stops_training_with_the_culprit(tmp_path):
    with pytest.raises(ValueError, match="NaN in reward"):
        train.main(["--task", "Quadruped-Velocity", "--max_iterations", "1", "--log_root", str(tmp_path), *SMALL,
                    "env.rewards.broken={func: 'tests.test_train:nan_reward', weight: 1.0}"])


def test_slim_checkpoint_plays_and_resumes(trained_run, tmp_path, capsys):
    from contact_explicit.rl.runner import save_slim_checkpoint

    _, run = trained_run
    # The run's adaptive schedule had moved the rate to 3.7e-4 (the config starts at 1e-3).
    full = torch.load(run / "model_1.pt", weights_only=False)
    for group in full["optimizer_state_dict"]["param_groups"]:
        group["lr"] = 3.7e-4
    torch.save(full, tmp_path / "full.pt")
    slim = save_slim_checkpoint(tmp_path / "full.pt", tmp_path / "slim.pt")
    data = torch.load(slim, weights_only=False)
    assert "optimizer_state_dict" not in data and data["infos"]["slim"] and data["infos"]["task"] == "Quadruped-Velocity"
    assert data["infos"]["learning_rate"] == pytest.approx(3.7e-4)
    assert slim.stat().st_size < (run / "model_1.pt").stat().st_size / 2
    # Fixed schedule: the first iteration after the resume runs at the recorded rate, not 1e-3.
    assert train.main(["--task", "Quadruped-Velocity", "--max_iterations", "3", "--log_root", str(tmp_path / "logs"),
                       "--checkpoint", str(slim), *SMALL, "agent.algorithm.schedule=fixed"]) == 0
    out = capsys.readouterr().out
    assert "slim checkpoint" in out and "resumed from" in out and "learning rate 3.70e-04 (the one it was saved with)" in out
    (resumed,) = (tmp_path / "logs" / "Quadruped-Velocity").iterdir()
    after = torch.load(resumed / "model_2.pt", weights_only=False)
    assert after["optimizer_state_dict"]["param_groups"][0]["lr"] == pytest.approx(3.7e-4)


def test_runner_applies_the_agents_matmul_precision():
    import contextlib
    import io

    task = small_task("Quadruped-Velocity", 2, ("agent.float32_matmul_precision=high",))
    env = make_env(task, device="cpu", verbose=False)
    try:
        with contextlib.redirect_stdout(io.StringIO()):
            Runner(env, task.agent, task.name, log_dir=None, device="cpu")
        assert torch.get_float32_matmul_precision() == "high"
    finally:
        torch.set_float32_matmul_precision("highest")


_reward_calls = [0]


def interrupt_on_call(env, n: int = 10):
    """A reward term that raises KeyboardInterrupt (Ctrl-C) on its n-th call."""
    _reward_calls[0] += 1
    if _reward_calls[0] == n:
        raise KeyboardInterrupt
    return torch.zeros(env.num_envs)


def test_interrupt_saves_the_last_finished_iteration(tmp_path, capsys):
    # 4 steps per iteration: the 10th step is inside iteration 2, after iterations 0 and 1 finished.
    _reward_calls[0] = 0
    rc = train.main(["--task", "Quadruped-Velocity", "--max_iterations", "50", "--log_root", str(tmp_path), *SMALL,
                     "agent.save_interval=100",
                     "env.rewards.ctrl_c={func: 'tests.test_train:interrupt_on_call', weight: 1.0}"])
    assert rc == 130
    (run,) = (tmp_path / "Quadruped-Velocity").iterdir()
    assert sorted(p.name for p in run.glob("model_*.pt")) == ["model_0.pt", "model_1.pt"]
    assert torch.load(run / "model_1.pt", weights_only=False)["iter"] == 1
    assert "interrupted: saved" in capsys.readouterr().out


def test_a_second_interrupt_during_the_final_save_does_not_cut_it_short(tmp_path, monkeypatch):
    # Ctrl-C pressed twice, or a wrapper that forwards the signal it got: the save still completes.
    import os

    from contact_explicit.rl.runner import Runner

    original = Runner.save

    def save_signalled(self, path, infos=None):
        if not path.endswith("model_0.pt"):  # the save after the interrupt, not rsl-rl's first one
            os.kill(os.getpid(), signal.SIGINT)
        original(self, path, infos)

    monkeypatch.setattr(Runner, "save", save_signalled)
    before = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        rc = train.main(["--task", "Quadruped-Velocity", "--max_iterations", "50", "--log_root", str(tmp_path), *SMALL,
                         "agent.save_interval=100",
                         f"env.rewards.sig={{func: 'tests.test_train:signal_on_step', weight: 1.0, params: {{signum: {int(signal.SIGINT)}}}}}"])
    finally:
        signal.signal(signal.SIGINT, before)
    assert rc == 130
    (run,) = (tmp_path / "Quadruped-Velocity").iterdir()
    assert torch.load(run / "model_1.pt", weights_only=False)["iter"] == 1


def signal_on_step(env, signum: int, n: int = 10):
    """A reward term that sends this process signal ``signum`` at env step n (a count kept by the
    env, not by this module: pytest may import this file twice, under two names)."""
    import os

    if env.common_step_counter == n:
        os.kill(os.getpid(), signum)
    return torch.zeros(env.num_envs)


@pytest.mark.parametrize("signum,ignored_before", [(signal.SIGTERM, False), (signal.SIGINT, True)])
def test_sigterm_and_an_ignored_sigint_also_save_the_last_finished_iteration(tmp_path, signum, ignored_before):
    # SIGTERM is what schedulers send; a background job (`train.py ... &`) starts with SIGINT ignored.
    before = signal.signal(signal.SIGINT, signal.SIG_IGN if ignored_before else signal.default_int_handler)
    try:
        rc = train.main(["--task", "Quadruped-Velocity", "--max_iterations", "50", "--log_root", str(tmp_path), *SMALL,
                         "agent.save_interval=100",
                         f"env.rewards.sig={{func: 'tests.test_train:signal_on_step', weight: 1.0, params: {{signum: {int(signum)}}}}}"])
        assert signal.getsignal(signal.SIGINT) == (signal.SIG_IGN if ignored_before else signal.default_int_handler)
        assert signal.getsignal(signal.SIGTERM) == signal.SIG_DFL   # restored after training
    finally:
        signal.signal(signal.SIGINT, before)
    assert rc == 130
    (run,) = (tmp_path / "Quadruped-Velocity").iterdir()
    assert sorted(p.name for p in run.glob("model_*.pt")) == ["model_0.pt", "model_1.pt"]


def test_fused_optimizer_steps_every_parameter_as_the_unfused_one():
    task = small_task(overrides=("agent.algorithm.fused_optimizer=true",))
    alg = Runner(make_env(task, device="cpu", verbose=False), task.agent, task.name, None, "cpu").alg
    params = [*alg.actor.parameters(), *alg.critic.parameters()]
    assert alg.optimizer.defaults["fused"] is True
    assert {id(p) for p in alg.optimizer.param_groups[0]["params"]} == {id(p) for p in params}
    assert alg.optimizer.param_groups[0]["lr"] == alg.learning_rate
    # One step from the same gradients moves the parameters as rsl-rl's own (unfused) Adam would.
    copies = [p.detach().clone().requires_grad_(True) for p in params]
    reference = torch.optim.Adam(copies, lr=alg.learning_rate)
    for p, c in zip(params, copies):
        p.grad = torch.randn_like(p)
        c.grad = p.grad.clone()
    alg.optimizer.step()
    reference.step()
    assert all(torch.allclose(p, c, atol=1e-6) for p, c in zip(params, copies))


@pytest.mark.parametrize("steps,num_envs,p_done", [(24, 64, 0.05), (5, 3, 0.5), (6, 4, 0.0), (4, 5, 1.0)])
def test_vectorised_trajectory_split_equals_rsl_rls(steps, num_envs, p_done):
    from rsl_rl.utils import split_and_pad_trajectories as rsl_rl_split
    from tensordict import TensorDict

    from contact_explicit.rl.storage import split_and_pad_trajectories

    torch.manual_seed(steps * num_envs)
    dones = (torch.rand(steps, num_envs, 1) < p_done).float()
    obs = TensorDict({"policy": torch.randn(steps, num_envs, 7), "critic": torch.randn(steps, num_envs, 2, 3)},
                     batch_size=[steps, num_envs])
    want, want_masks = rsl_rl_split(obs, dones)
    got, masks = split_and_pad_trajectories(obs, dones)
    assert got.batch_size == want.batch_size and torch.equal(masks, want_masks)
    assert all(torch.equal(got[k], want[k]) for k in ("policy", "critic"))
    plain = torch.randn(steps, num_envs, 4)
    assert torch.equal(split_and_pad_trajectories(plain, dones)[0], rsl_rl_split(plain, dones)[0])


@pytest.mark.parametrize("steps,num_envs,mini_batches,p_done", [(24, 64, 4, 0.05), (5, 7, 2, 0.5), (6, 4, 4, 0.0),
                                                               (4, 6, 3, 1.0)])
def test_mini_batch_generator_yields_rsl_rls_batches(steps, num_envs, mini_batches, p_done):
    from rsl_rl.storage import rollout_storage
    from tensordict import TensorDict

    from contact_explicit.rl import storage

    torch.manual_seed(steps * num_envs)
    obs = TensorDict({"policy": torch.randn(num_envs, 5), "critic": torch.randn(num_envs, 3)}, batch_size=[num_envs])
    rollout = rollout_storage.RolloutStorage("rl", num_envs, steps, obs, (2,))
    rollout.observations.update({k: torch.randn(steps, num_envs, *v.shape[1:]) for k, v in obs.items()})
    rollout.dones[:] = (torch.rand(steps, num_envs, 1) < p_done).byte()
    for name in ("actions", "values", "advantages", "returns", "actions_log_prob"):
        getattr(rollout, name).normal_()
    rollout.distribution_params = (torch.randn(steps, num_envs, 2), torch.rand(steps, num_envs, 2))
    rollout.saved_hidden_state_a = [torch.randn(steps, 1, num_envs, 8)]                      # a GRU's state
    rollout.saved_hidden_state_c = [torch.randn(steps, 2, num_envs, 8), torch.randn(steps, 2, num_envs, 8)]  # an LSTM's

    want = list(storage._RSL_RL_GENERATOR(rollout, mini_batches, 2))
    got = list(storage.recurrent_mini_batch_generator(rollout, mini_batches, 2))
    assert len(got) == len(want) == 2 * mini_batches
    for g, w in zip(got, want):
        assert g.observations.batch_size == w.observations.batch_size
        assert all(torch.equal(g.observations[k], w.observations[k]) for k in ("policy", "critic"))
        for name in ("actions", "values", "advantages", "returns", "old_actions_log_prob", "masks"):
            assert torch.equal(getattr(g, name), getattr(w, name)), name
        assert all(torch.equal(a, b) for a, b in zip(g.old_distribution_params, w.old_distribution_params))
        assert torch.equal(g.hidden_states[0], w.hidden_states[0])
        assert all(torch.equal(a, b) for a, b in zip(g.hidden_states[1], w.hidden_states[1]))


def test_runner_selects_the_trajectory_split():
    from rsl_rl.storage import rollout_storage

    from contact_explicit.rl import storage

    for vectorised, split, generator in ((False, storage._RSL_RL_SPLIT, storage._RSL_RL_GENERATOR),
                                         (True, storage.split_and_pad_trajectories,
                                          storage.recurrent_mini_batch_generator)):
        task = small_task(overrides=(f"agent.vectorised_trajectory_split={str(vectorised).lower()}",))
        Runner(make_env(task, device="cpu", verbose=False), task.agent, task.name, None, "cpu")
        assert rollout_storage.split_and_pad_trajectories is split
        assert rollout_storage.RolloutStorage.recurrent_mini_batch_generator is generator


def test_split_benchmark_reports_identical_outputs(capsys):
    import trajectory_split

    assert trajectory_split.main(["--num_envs", "64", "--steps", "8", "--episode_steps", "3", "--reps", "1",
                                  "--device", "cpu"]) == 0
    out = capsys.readouterr().out
    assert "outputs identical: True" in out and "ms per call" in out
    with pytest.raises(SystemExit):
        trajectory_split.main(["--obs_dims", "48,x", "--device", "cpu"])
    assert "--obs_dims must be comma-separated integers, got '48,x'" in capsys.readouterr().err


def test_training_with_the_vectorised_split_matches_rsl_rls_exactly():
    # Same seed, same rollouts: the two splits feed identical mini-batches to the update, so the
    # trained networks agree bit for bit (episodes end within the rollout: 8 steps of 0.1 s episodes).
    def trained(vectorised: bool) -> list[torch.Tensor]:
        torch.manual_seed(0)
        task = small_task(overrides=(f"agent.vectorised_trajectory_split={str(vectorised).lower()}",
                                     "agent.num_steps_per_env=8", "env.episode_length_s=0.1"))
        runner = Runner(make_env(task, device="cpu", verbose=False), task.agent, task.name, None, "cpu")
        runner.learn(2)
        return [p.detach().clone() for p in [*runner.alg.actor.parameters(), *runner.alg.critic.parameters()]]

    ours, theirs = trained(True), trained(False)
    assert all(torch.equal(a, b) for a, b in zip(ours, theirs))


def test_overrides_and_flags_mix_in_any_order():
    # With parse_args, an override after a flag that follows other overrides was rejected
    # ("unrecognized arguments").
    args = train.parse_args(["--task", "Quadruped-Velocity", "env.sim.iterations=5", "--num_envs", "8",
                             "agent.save_interval=50", "--device", "cpu"])
    assert args.overrides == ["env.sim.iterations=5", "agent.save_interval=50"]
    assert (args.num_envs, args.device) == (8, "cpu")
    import play

    args = play.parse_args(["--task", "Quadruped-Velocity", "a.b=1", "--steps", "3", "c.d=2", "--random"])
    assert args.overrides == ["a.b=1", "c.d=2"] and args.steps == 3 and args.random
    with pytest.raises(SystemExit):
        play.parse_args(["--task", "Quadruped-Velocity", "--random", "--checkpoint", "x.pt"])


def test_kl_probe_finds_the_rollout_and_its_recomputation_in_agreement(capsys):
    # Before an update's first step the policy is the rollout's: its recomputed distributions
    # (GRU replayed from the saved states over the cut trajectories) must give KL 0.
    import kl_probe

    assert kl_probe.main(["--task", "Humanoid-Bimanual", "--checkpoint", "checkpoints/Humanoid-Bimanual-crot1-it5742.pt",
                          "--iterations", "1", "--num_envs", "4", "--device", "cpu", "agent.num_steps_per_env=8",
                          "agent.algorithm.num_mini_batches=2", "cfg/recipes/bimanual_lift.yaml"]) == 0
    line = next(x for x in capsys.readouterr().out.splitlines() if x.startswith("update at rate"))
    kls = [float(v) for v in line.split(": ")[1].split()]
    assert len(kls) == 5 * 2                     # epochs x mini-batches
    assert kls[0] < 1e-6 and max(kls[1:]) > 1e-6


def test_a_resume_with_nothing_left_to_train_is_refused(trained_run, tmp_path, capsys):
    # agent.max_iterations counts from the run's start; the checkpoint is iteration 1 of a run of 2.
    _, run = trained_run
    assert train.main(["--task", "Quadruped-Velocity", "--max_iterations", "2", "--log_root", str(tmp_path),
                       "--checkpoint", str(run / "model_1.pt"), *SMALL]) == 2
    assert "agent.max_iterations=2 leaves nothing to train after iteration 1 of" in capsys.readouterr().err
    assert not (tmp_path / "Quadruped-Velocity").exists()        # no empty run folder left behind


@pytest.mark.parametrize("random_lengths", [True, False])
def test_a_resume_starts_its_envs_at_random_episode_lengths(trained_run, tmp_path, monkeypatch, random_lengths):
    # A resumed call builds new envs: without random lengths all of them would reset together.
    _, run = trained_run
    seen = []
    original = Runner.learn

    def learn(self, *args, **kwargs):
        original(self, *args, **kwargs)
        seen.append(self.env.episode_length_buf.clone())

    monkeypatch.setattr(Runner, "learn", learn)
    assert train.main(["--task", "Quadruped-Velocity", "--max_iterations", "3", "--log_root", str(tmp_path),
                       "--checkpoint", str(run / "model_1.pt"), *SMALL,
                       f"agent.init_at_random_ep_len={str(random_lengths).lower()}"]) == 0
    (lengths,) = seen
    if random_lengths:
        assert len(set(lengths.tolist())) > 1                   # spread over the episode
    else:
        assert lengths.tolist() == [4] * 4                      # one iteration of 4 steps, all from 0
