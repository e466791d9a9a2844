"""Each manager on small hand-checked cases (a stand-in env: the managers only need its size)."""

from __future__ import annotations

from dataclasses import dataclass
from types import SimpleNamespace

import pytest
import torch

from contact_explicit.managers import (
    CommandManager,
    CommandTerm,
    CommandTermCfg,
    EventManager,
    EventTermCfg,
    NoiseCfg,
    ObservationGroupCfg,
    ObservationManager,
    ObservationTermCfg,
    RewardManager,
    RewardTermCfg,
    TerminationManager,
    TerminationTermCfg,
)
from contact_explicit.utils.config import ConfigError


def fake_env(n=3):
    return SimpleNamespace(num_envs=n, device="cpu", value=torch.zeros(n), flag=torch.zeros(n, dtype=torch.bool),
                           episode_length_buf=torch.zeros(n, dtype=torch.long))


def reward_a(env):
    return env.value


def reward_b(env, k: float):
    return torch.full((env.num_envs,), k)


def test_reward_is_weighted_and_scaled_by_dt():
    env = fake_env()
    env.value = torch.tensor([1.0, 2.0, 3.0])
    rm = RewardManager({"a": RewardTermCfg(func=reward_a, weight=2.0),
                        "b": RewardTermCfg(func=reward_b, weight=-0.5, params={"k": 4.0})}, env)
    r = rm.compute(dt=0.02)
    assert torch.allclose(r, torch.tensor([2 * 1 - 2, 2 * 2 - 2, 2 * 3 - 2]) * 0.02)
    rm.compute(dt=0.02)
    assert torch.allclose(rm.episode_sums["a"], torch.tensor([2.0, 4.0, 6.0]) * 0.02 * 2)
    rm.reset(torch.tensor([True, False, False]))
    assert rm.episode_sums["a"][0] == 0 and rm.episode_sums["a"][1] > 0
    logs = rm.episode_log_values(episode_length_s=2.0)
    assert torch.allclose(logs["Episode_Reward/b"], rm.episode_sums["b"] / 2.0)


def test_unknown_term_parameter_is_rejected():
    with pytest.raises(ConfigError, match=r"unknown parameter 'env.rewards.b.params.kk'.*did you mean 'k'"):
        RewardManager({"b": RewardTermCfg(func=reward_b, weight=1.0, params={"kk": 1.0})}, fake_env())
    with pytest.raises(ConfigError, match=r"missing parameter 'k'"):
        RewardManager({"b": RewardTermCfg(func=reward_b, weight=1.0)}, fake_env())


def fails(env):
    return env.flag


def times_out(env):
    return torch.tensor([True, True, False])


def test_terminated_and_time_outs_are_kept_apart():
    env = fake_env()
    env.flag = torch.tensor([True, False, False])
    tm = TerminationManager({"fall": TerminationTermCfg(func=fails),
                             "time_out": TerminationTermCfg(func=times_out, time_out=True)}, env)
    terminated, time_outs = tm.compute()
    assert terminated.tolist() == [True, False, False]
    # env 0 fell in the step it timed out: a failure, not a truncation
    assert time_outs.tolist() == [False, True, False]
    assert tm.dones.tolist() == [True, True, False]


def counter_obs(env):
    return env.value[:, None].repeat(1, 2)


def test_observation_clip_scale_history_and_noise():
    env = fake_env(2)
    group = ObservationGroupCfg(terms={
        "x": ObservationTermCfg(func=counter_obs, clip=(-1.0, 3.0), scale=10.0, history_length=3),
    })
    om = ObservationManager({"policy": group}, env)
    assert om.group_dims == {"policy": 6}
    for v in (1.0, 2.0, 5.0):
        env.value = torch.full((2,), v)
        out = om.compute()["policy"]
    # oldest first; history was filled with the value at build (0); 5 is clipped to 3, then scaled
    assert out[0].tolist() == [10.0, 10.0, 20.0, 20.0, 30.0, 30.0]
    om.reset(torch.tensor([True, False]))
    assert om.groups["policy"].history["x"][0].flatten().tolist() == [30.0] * 6
    assert om.groups["policy"].history["x"][1, 0].tolist() == [10.0, 10.0]

    noisy = ObservationManager({"policy": ObservationGroupCfg(enable_corruption=True, terms={
        "x": ObservationTermCfg(func=counter_obs, noise=NoiseCfg(type="uniform", low=0.5, high=1.0))})}, fake_env(1000))
    x = noisy.compute()["policy"]
    assert x.min() >= 0.5 and x.max() <= 1.0 and x.std() > 0.05


def mark(env, env_mask, amount: float):
    env.value += amount * env_mask


def test_events_by_mode_and_interval_timers():
    env = fake_env(2)
    em = EventManager({"once": EventTermCfg(func=mark, mode="startup", params={"amount": 100.0}),
                       "tick": EventTermCfg(func=mark, mode="interval", interval_range_s=(0.1, 0.1),
                                            params={"amount": 1.0})}, env)
    em.apply("startup", torch.tensor([True, False]))
    assert env.value.tolist() == [100.0, 0.0]
    for _ in range(10):  # 10 steps of 0.02 s: the 0.1 s interval fires at steps 5 and 10
        em.apply("interval", torch.ones(2, dtype=torch.bool), dt=0.02)
    assert env.value.tolist() == [102.0, 2.0]
    with pytest.raises(ConfigError, match="interval events need interval_range_s"):
        EventManager({"bad": EventTermCfg(func=mark, mode="interval", params={"amount": 1.0})}, env)


class CountingCommand(CommandTerm):
    @dataclass
    class Params:
        start: float = 0.0

    def __init__(self, env, cfg, name=""):
        super().__init__(env, cfg, name)
        self.value = torch.full((self.num_envs,), self.params.start)
        self.resamples = torch.zeros(self.num_envs)

    @property
    def command(self):
        return self.value[:, None]

    def _resample(self, env_mask):
        self.resamples += env_mask.float()


def test_command_resamples_when_its_timer_expires():
    env = fake_env(2)
    cm = CommandManager({"c": CommandTermCfg(func=CountingCommand, resampling_time_range=(0.1, 0.1))}, env)
    cm.reset(torch.ones(2, dtype=torch.bool))
    term = cm.get("c")
    assert term.resamples.tolist() == [1.0, 1.0]
    for _ in range(5):
        cm.compute(dt=0.02)
    assert term.resamples.tolist() == [2.0, 2.0]
    with pytest.raises(KeyError, match="unknown command 'd'; valid: c"):
        cm.get("d")
    with pytest.raises(ConfigError, match=r"unknown config key 'env.commands.c.strt'"):
        CommandManager({"c": CommandTermCfg(func=CountingCommand, params={"strt": 1.0})}, env)


def test_command_find_returns_the_first_term_of_a_class_or_names_what_there_is():
    class OtherCommand(CountingCommand):
        pass

    cm = CommandManager({"a": CommandTermCfg(func=CountingCommand), "b": CommandTermCfg(func=OtherCommand)}, fake_env(2))
    assert cm.find(OtherCommand) is cm.get("b")
    assert cm.find(CountingCommand) is cm.get("a")
    only = CommandManager({"a": CommandTermCfg(func=CountingCommand)}, fake_env(2))
    with pytest.raises(LookupError, match=r"no command term is a OtherCommand; the task's commands: a \(CountingCommand\)"):
        only.find(OtherCommand)


def test_manager_table_lists_terms():
    rm = RewardManager({"a": RewardTermCfg(func=reward_a, weight=2.0)}, fake_env())
    text = str(rm)
    assert "Rewards (1 terms)" in text and "reward_a" in text and "2.0" in text


def test_curriculum_changes_a_reward_weight_after_its_step_count():
    from contact_explicit.managers import CurriculumManager, CurriculumTermCfg
    from contact_explicit.mdp import modify_reward_weight

    env = fake_env()
    env.reward_manager = RewardManager({"a": RewardTermCfg(func=reward_a, weight=2.0)}, env)
    env.common_step_counter = 10
    cm = CurriculumManager({"w": CurriculumTermCfg(func=modify_reward_weight,
                                                   params={"term_name": "a", "weight": 0.5, "num_steps": 20})}, env)
    mask = torch.ones(3, dtype=torch.bool)
    cm.compute(mask)
    assert env.reward_manager.cfgs["a"].weight == 2.0
    env.common_step_counter = 20
    cm.compute(mask)
    assert env.reward_manager.cfgs["a"].weight == 0.5 and cm.log() == {"Curriculum/w": 0.5}


CALLS = {"n": 0}


def counted_obs(env, k: float = 1.0):
    CALLS["n"] += 1
    return torch.full((env.num_envs, 1), k)


def test_groups_share_a_pure_term_computed_once_per_step():
    env = fake_env(2)
    term = lambda **kw: ObservationTermCfg(func=counted_obs, **kw)  # noqa: E731
    om = ObservationManager({
        "policy": ObservationGroupCfg(enable_corruption=True, terms={"a": term(noise=NoiseCfg(low=1.0, high=1.0))}),
        "critic": ObservationGroupCfg(terms={"a": term(), "b": term(params={"k": 2.0})}),
    }, env)
    CALLS["n"] = 0
    out = om.compute()
    assert CALLS["n"] == 2  # (k=1) once for both groups, (k=2) once
    assert out["policy"].tolist() == [[2.0], [2.0]]          # the policy's noise does not leak ...
    assert out["critic"].tolist() == [[1.0, 2.0], [1.0, 2.0]]  # ... into the critic's copy
