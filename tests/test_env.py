"""The manager-based env: VecEnv contract, shapes, auto-reset, events and end-effector contacts."""

from __future__ import annotations

import gymnasium as gym
import pytest
import torch

from contact_explicit.rl.runner import make_env
from contact_explicit.utils.config import ConfigError
from tests.conftest import small_task


def test_observation_and_action_shapes(velocity_env):
    env = velocity_env
    obs = env.get_observations()
    assert set(obs.keys()) == {"policy", "critic"}
    # policy: lin vel 3, ang vel 3, gravity 3, command 3, joint pos 12, joint vel 12, action 12
    assert obs["policy"].shape == (4, 48) and obs["policy"].dtype == torch.float32
    assert obs["critic"].shape == (4, 48 + 1 + 4 + 4)
    assert env.num_actions == 12
    assert isinstance(env.observation_space, gym.spaces.Dict)
    assert env.observation_space["policy"].shape == (48,)
    assert env.action_space.shape == (12,)
    obs, rew, dones, extras = env.step(torch.zeros(4, 12))
    assert rew.shape == (4,) and dones.shape == (4,) and extras["time_outs"].shape == (4,)
    assert torch.isfinite(obs["policy"]).all() and torch.isfinite(rew).all()


def test_robot_stands_and_feet_touch_the_ground(velocity_env):
    env = velocity_env
    env.reset()
    for _ in range(25):
        env.step(torch.zeros(4, 12))
    assert (env.robot.root_pos_w[:, 2] > 0.2).all()
    assert env.robot.ee_contact.all()
    feet_z = env.robot.ee_pos_w[..., 2]
    assert torch.allclose(feet_z, torch.full_like(feet_z, 0.022), atol=0.01)


def test_feet_contact_forces_carry_the_robots_weight_in_the_world_frame(velocity_env):
    # Standing, the feet's net contact forces average to the weight, pointing down (the force a
    # foot exerts on the ground), with little sideways: in a contact frame (normal first) the
    # weight would show in the first component instead. Averaged over 3 s, as the body still sways
    # (over 1 s an env's mean strayed 5% from its weight, depending on the random state).
    env = velocity_env
    env.reset()
    for _ in range(25):
        env.step(torch.zeros(4, 12))
    total = torch.zeros(4, 3)
    for _ in range(150):
        env.step(torch.zeros(4, 12))
        total += env.robot.ee_contact_force.sum(dim=1) / 150     # (num_envs, 3)
    # Each env's own masses: the task randomises the base's at startup.
    weight = env.sim.model_fields["body_mass"].reshape(4, -1).sum(dim=1) * 9.81   # (num_envs,)
    assert torch.allclose(total[:, 2], -weight, rtol=0.03), (total, weight)
    assert (total[:, :2].norm(dim=-1) < 0.1 * weight).all(), total


def test_failed_env_is_reset_and_others_continue(velocity_env):
    env = velocity_env
    env.reset()
    for _ in range(3):
        env.step(torch.zeros(4, 12))
    # Turn env 2 upside down: bad_orientation must end it and the env must reset it at once.
    env.robot.sim.qpos[2, 3:7] = torch.tensor([0.0, 1.0, 0.0, 0.0])
    lengths = env.episode_length_buf.clone()
    obs, rew, dones, extras = env.step(torch.zeros(4, 12))
    assert dones.tolist() == [0.0, 0.0, 1.0, 0.0]
    assert not extras["time_outs"].any()
    assert env.episode_length_buf[2] == 0
    assert (env.episode_length_buf[[0, 1, 3]] == lengths[[0, 1, 3]] + 1).all()
    assert env.robot.projected_gravity_b[2, 2] < -0.9  # upright again after the reset


def test_time_out_is_a_truncation(velocity_env):
    env = velocity_env
    env.reset()
    env.episode_length_buf[:] = env.max_episode_length - 1
    env.episode_length_buf[0] = 0
    _, _, dones, extras = env.step(torch.zeros(4, 12))
    assert dones.tolist() == [0.0, 1.0, 1.0, 1.0]
    assert extras["time_outs"].tolist() == [False, True, True, True]


def test_command_metrics_measure_every_step_the_policy_acted_in(velocity_env):
    env = velocity_env
    cmd = env.command_manager.get("base_velocity")
    torch.manual_seed(2)
    errors = []
    env.reset()
    for step in range(6):
        command = cmd.command[:, :2].clone()                  # what the policy acts on in this step
        if step == 3:
            env.episode_length_buf[0] = env.max_episode_length - 1   # env 0 times out and resets here
        env.step(0.5 * torch.randn(4, 12))
        errors.append((command - env.robot.root_lin_vel_b[:, :2]).norm(dim=1))
    errors = torch.stack(errors)
    metrics = cmd.episode_metrics()
    # The first step after env.reset() is measured; env 0's reset step (its reset state, which no
    # action produced) is not, so its new episode has steps 4 and 5.
    assert cmd._steps.tolist() == [2.0, 6.0, 6.0, 6.0]
    assert metrics["error_vel_xy"][1:].tolist() == pytest.approx(errors[:, 1:].mean(dim=0).tolist(), abs=1e-6)
    assert float(metrics["error_vel_xy"][0]) == pytest.approx(float(errors[4:, 0].mean()), abs=1e-6)


def test_startup_randomisation_gives_each_world_its_own_friction(velocity_env):
    env = velocity_env
    mu = env.sim.model_fields["geom_friction"][:, env.robot.ee_geom_ids, 0]
    assert ((mu >= 0.4) & (mu <= 1.25)).all()
    assert mu.std() > 0.0


def test_joint_offset_reset_moves_only_its_joints_and_holds_the_pose(velocity_env):
    from contact_explicit.mdp.events import reset_joints_by_offset

    env = velocity_env
    env.reset()
    robot, term = env.robot, env.action_manager.terms["joint_pos"]
    before = robot.joint_pos.clone()
    front = robot.find_joints("F._.*")
    hind = robot.find_joints("R._.*")
    mask = torch.tensor([True, True, False, True])
    reset_joints_by_offset(env, mask, position_range=(0.05, 0.1), joints="F._.*", hold_action="joint_pos")
    after = robot.joint_pos
    moved = after[:, front] - robot.default_joint_pos[front]
    assert ((moved[mask] >= 0.05 - 1e-6) & (moved[mask] <= 0.1 + 1e-6)).all()
    assert torch.equal(after[~mask], before[~mask]) and torch.equal(after[:, hind], before[:, hind])
    # The action term's target starts at the new pose (front joints drawn, hind joints as they were).
    assert torch.allclose(term.target[mask], after[mask][:, term.joint_ids])
    with pytest.raises(ConfigError, match="unknown hold_action 'arms'.*joint_pos"):
        reset_joints_by_offset(env, mask, position_range=(0.0, 0.0), hold_action="arms")
    env.reset()


def test_start_at_gives_the_last_action_that_holds_the_target_clipped_to_what_the_policy_can_send(velocity_env):
    env = velocity_env
    env.reset()
    term, manager = env.action_manager.terms["joint_pos"], env.action_manager
    mask = torch.tensor([True, False, True, False])
    scale, offset = term.params.scale, term.offset
    target = offset + scale * torch.linspace(-3.0, 3.0, term.action_dim)      # raw actions -3 .. 3
    try:
        term.params.clip = 2.0
        term.start_at(mask, target)
        assert torch.allclose(term.target[mask], target.expand(2, -1)) and torch.equal(term.target[~mask], offset.expand(2, -1))
        held = manager.action[:, term.action_slice]
        assert torch.allclose(held[mask], torch.linspace(-3.0, 3.0, term.action_dim).clamp(-2.0, 2.0).expand(2, -1), atol=1e-5)
        assert torch.equal(held[~mask], torch.zeros(2, term.action_dim))
        assert torch.equal(manager.prev_action[mask], manager.action[mask])
    finally:
        term.params.clip = None
        env.reset()


def test_episode_statistics_are_logged_each_window(velocity_env):
    env = velocity_env
    env.episode_length_buf[0] = env.max_episode_length - 1    # one episode ends inside the window
    logs = {}
    for _ in range(env.cfg.log_interval):
        _, _, _, extras = env.step(torch.zeros(4, 12))
        logs.update(extras["log"])
    assert "Episode_Reward/track_lin_vel_xy" in logs and "Sim/overflow_worlds" in logs
    assert "Metrics/base_velocity/error_vel_xy" in logs


def test_episode_log_means_finished_episodes_and_marks_empty_windows():
    from contact_explicit.envs.manager_based_rl_env import EpisodeLog

    log = EpisodeLog("cpu")
    values = {"a": torch.tensor([1.0, 2.0, 3.0, 4.0]), "b": torch.tensor([10.0, 0.0, 30.0, 0.0])}
    assert log.flush() == {}                                    # nothing added yet
    log.add(values, torch.zeros(4, dtype=torch.bool))
    out = log.flush()
    assert out["a"].isnan() and out["b"].isnan()                # no episode ended: no measurement, not 0
    log.add(values, torch.tensor([True, False, True, False]))
    log.add(values, torch.tensor([False, False, False, True]))
    out = log.flush()
    assert out["a"].item() == pytest.approx(8 / 3) and out["b"].item() == pytest.approx(40 / 3)
    assert log.flush()["a"].isnan()                             # the window starts afresh


def test_missing_policy_group_and_bad_sizes():
    task = small_task(overrides=("env.observations.critic=null",))  # null removes the group
    assert "critic" not in task.env.observations
    with pytest.raises(ConfigError, match="must define group 'critic'; defined: policy"):
        make_env(task, device="cpu", verbose=False)
    with pytest.raises(ConfigError, match="num_envs must be an integer >= 1, got 0"):
        make_env(small_task(num_envs=0), device="cpu", verbose=False)
    with pytest.raises(ConfigError, match="unknown contact sensor group 'lgs'; valid: end_effectors, base, legs"):
        make_env(small_task(overrides=("env.rewards.leg_contacts.params.sensor=lgs",)), device="cpu", verbose=False)
