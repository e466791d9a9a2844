"""The manager-based RL environment: rsl-rl's VecEnv over a batched mujoco-warp simulation.

One ``step`` is: actions -> physics (captured graph) -> terminations -> rewards -> masked reset
of finished environments -> commands -> interval events -> observations. Resets act on a
``(num_envs,)`` mask every step, so the step never waits for the host to learn which
environments finished.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import torch
from rsl_rl.env import VecEnv
from tensordict import TensorDict

from contact_explicit.envs.env_cfg import EnvCfg
from contact_explicit.managers import (
    ActionManager,
    CommandManager,
    CurriculumManager,
    EventManager,
    ObservationManager,
    RewardManager,
    TerminationManager,
)
from contact_explicit.sim import Articulation, Simulation, build_scene
from contact_explicit.sim.objects import RigidObject
from contact_explicit.sim.scene import TerrainHeight
from contact_explicit.utils.config import ConfigError


class EpisodeLog:
    """Sums of per-episode statistics over finished episodes, reported as exact means per window.

    The statistics of one reset are reduced together (one matrix-vector product), and the
    set of keys is fixed by the first call.
    """

    def __init__(self, device: str):
        self.device = device
        self.keys: list[str] | None = None
        self.sums: torch.Tensor | None = None
        self.count = torch.zeros((), device=device)

    def add(self, values: dict[str, torch.Tensor], done: torch.Tensor) -> None:
        """Add the per-env values (num_envs,) of the environments in ``done`` (num_envs,) bool."""
        if self.keys is None:
            self.keys = list(values)
            self.sums = torch.zeros(len(self.keys), device=self.device)
        stacked = torch.stack([values[k] for k in self.keys], dim=0)   # (num_keys, num_envs)
        done_f = done.float()
        self.sums += stacked @ done_f
        self.count += done_f.sum()

    def flush(self) -> dict[str, torch.Tensor]:
        """Means over the episodes finished since the last flush; NaN where none finished (a
        window without episodes is no measurement, not a zero: tensorboard leaves a gap). Deciding
        that on the device keeps the step free of host syncs; train.py flushes once per rollout."""
        if self.keys is None:
            return {}
        means = self.sums / self.count   # 0 / 0 = NaN for an empty window
        out = dict(zip(self.keys, means.unbind(0)))
        # Zeroed in place: buffers created under torch.inference_mode (rollouts) must not be
        # replaced by tensors that later in-place updates outside it cannot touch.
        self.sums.zero_()
        self.count.zero_()
        return out


class ManagerBasedRlEnv(VecEnv):
    """A batch of ``cfg.num_envs`` environments built from manager term configs."""

    def __init__(self, cfg: EnvCfg, device: str = "auto", verbose: bool = True):
        if not isinstance(cfg.num_envs, int) or isinstance(cfg.num_envs, bool) or cfg.num_envs < 1:
            raise ConfigError(f"num_envs must be an integer >= 1, got {cfg.num_envs!r}")
        self.cfg = cfg
        self.scene = build_scene(cfg.scene)
        self.sim = Simulation(self.scene.model, cfg.sim, cfg.num_envs, device)
        self.robot = Articulation(self.scene, self.sim)
        # Actuators no action term drives (e.g. a humanoid's legs during manipulation) hold the
        # default pose through their PD.
        self.sim.ctrl_target[:, self.robot.actuator_ids] = self.robot.default_joint_pos[self.robot.actuated_joints]
        self.objects = {name: RigidObject(name, obj, self.sim) for name, obj in cfg.scene.objects.items()}
        """Free objects by name."""
        self.terrain_height = TerrainHeight(cfg.scene.terrain, self.sim.device)
        """Callable: terrain height (m) under world xy points (..., 2)."""
        self.num_envs = cfg.num_envs
        self.device = self.sim.device
        self.step_dt = self.sim.step_dt
        self.max_episode_length = cfg.max_episode_length
        self.episode_length_buf = torch.zeros(self.num_envs, dtype=torch.long, device=self.device)
        self.common_step_counter = 0
        self._all = torch.ones(self.num_envs, dtype=torch.bool, device=self.device)
        self._zeros3 = torch.zeros(self.num_envs, 3, device=self.device)
        self._zeros_joints = torch.zeros(self.num_envs, self.robot.num_joints, device=self.device)
        self._log = EpisodeLog(self.device)
        self._sensor_found = {name: torch.tensor(g.found_adr, device=self.device) for name, g in self.scene.sensors.items()}
        self.extras: dict = {"log": {}}

        # Build order follows the data flow: observation terms may read commands and actions.
        self.event_manager = EventManager(cfg.events, self)
        self.command_manager = CommandManager(cfg.commands, self)
        self.action_manager = ActionManager(cfg.actions, self)
        self.num_actions = self.action_manager.total_dim
        self.event_manager.apply("startup", self._all)
        # Rewards may read this step's terminations (e.g. a termination penalty).
        self.termination_manager = TerminationManager(cfg.terminations, self)
        self.reward_manager = RewardManager(cfg.rewards, self)
        self.curriculum_manager = CurriculumManager(cfg.curriculum, self)
        self._reset_envs(self._all, log=False)
        self.command_manager.refresh()
        self.observation_manager = ObservationManager(cfg.observations, self)
        for group in ("policy", "critic"):
            if group not in self.observation_manager.groups:
                raise ConfigError(f"env.observations must define group '{group}'; "
                                  f"defined: {', '.join(self.observation_manager.groups) or '(none)'}")
        self._obs = self.observation_manager.compute()
        self._nan_names = [*self._obs.keys(), "reward"]
        self._nan_seen = torch.zeros(len(self._nan_names), dtype=torch.bool, device=self.device)
        if verbose:
            print(self.describe())

    # ------------------------------------------------------------------------------------
    # VecEnv contract
    # ------------------------------------------------------------------------------------

    @property
    def unwrapped(self) -> "ManagerBasedRlEnv":
        return self

    @property
    def observation_space(self) -> gym.spaces.Dict:
        return gym.spaces.Dict({name: gym.spaces.Box(-np.inf, np.inf, (dim,), np.float32)
                                for name, dim in self.observation_manager.group_dims.items()})

    @property
    def action_space(self) -> gym.spaces.Box:
        return gym.spaces.Box(-np.inf, np.inf, (self.num_actions,), np.float32)

    def get_observations(self) -> TensorDict:
        return TensorDict({k: v.clone() for k, v in self._obs.items()}, batch_size=[self.num_envs], device=self.device)

    def step(self, actions: torch.Tensor) -> tuple[TensorDict, torch.Tensor, torch.Tensor, dict]:
        self.action_manager.process(actions.to(self.device))
        self.action_manager.apply()
        self.sim.step()
        self.sim.forward()
        self.episode_length_buf += 1
        self.common_step_counter += 1

        terminated, time_outs = self.termination_manager.compute()
        reward = self.reward_manager.compute(self.step_dt).clone()
        dones = terminated | time_outs
        time_outs = time_outs.clone()
        self._reset_envs(dones)
        self.command_manager.compute(self.step_dt)
        self.event_manager.apply("interval", self._all, dt=self.step_dt)
        self._obs = self.observation_manager.compute()
        # NaN check without a host sync: flags are read once per iteration (nan_report).
        self._nan_seen |= torch.stack([*(torch.isnan(v).any() for v in self._obs.values()), torch.isnan(reward).any()])

        self.extras = {"time_outs": time_outs, "log": {}}
        if self.common_step_counter % self.cfg.log_interval == 0:
            self.extras["log"] = {**self._log.flush(), **self.curriculum_manager.log(),
                                  "Sim/overflow_worlds": self.sim.overflowed_worlds().float().mean()}
        return self.get_observations(), reward, dones.float(), self.extras

    def reset(self) -> TensorDict:
        """Reset every environment (rsl-rl does not call this; play and tests do)."""
        self._reset_envs(self._all, log=False)
        self.command_manager.refresh()
        self._obs = self.observation_manager.compute()
        return self.get_observations()

    def nan_report(self) -> str | None:
        """Which outputs contained NaN since the last call (one host sync), or None."""
        seen = self._nan_seen.tolist()
        self._nan_seen.zero_()
        bad = [name for name, flag in zip(self._nan_names, seen) if flag]
        if not bad:
            return None
        return (f"NaN in {', '.join(bad)}: check the terms of those groups (and physics overflow: "
                f"{self.sim.overflow_report() or 'none'})")

    def contact_found(self, sensor: str) -> torch.Tensor:
        """Contact state of each member of contact-sensor group ``sensor``, (num_envs, members) bool."""
        adr = self._sensor_found.get(sensor)
        if adr is None:
            raise ConfigError(f"unknown contact sensor group '{sensor}'; valid: {', '.join(self._sensor_found)} "
                              "(declare groups under env.scene.contact_sensors)")
        return self.sim.sensordata[:, adr] > 0

    # ------------------------------------------------------------------------------------
    # Reset
    # ------------------------------------------------------------------------------------

    def _reset_envs(self, env_mask: torch.Tensor, log: bool = True) -> None:
        """Reset the environments in ``env_mask`` (num_envs,) bool; the others are untouched."""
        if log:
            stats = {**self.reward_manager.episode_log_values(self.max_episode_length * self.step_dt),
                     **{f"Episode_Termination/{k}": v.float() for k, v in self.termination_manager.term_dones.items()},
                     **self.command_manager.episode_metrics(),
                     "Episode/length_s": self.episode_length_buf.float() * self.step_dt}
            self._log.add(stats, env_mask)
            self.curriculum_manager.compute(env_mask)
        self.sim.reset_mask.copy_(env_mask)
        self.sim.reset()
        robot = self.robot
        n = self.num_envs
        zero3, zero_joints = self._zeros3, self._zeros_joints
        robot.write_root_state(env_mask, robot.default_root_pos.expand(n, 3), robot.default_root_quat.expand(n, 4),
                               zero3, zero3)
        robot.write_joint_state(env_mask, robot.default_joint_pos.expand(n, -1), zero_joints)
        for obj in self.objects.values():
            obj.write_state(env_mask, obj.default_pos.expand(n, 3), obj.default_quat.expand(n, 4))
        # Actions reset first: a reset event may start an action term elsewhere (e.g. a held pose).
        self.action_manager.reset(env_mask)
        self.event_manager.apply("reset", env_mask)
        self.sim.forward()
        self.command_manager.reset(env_mask)
        self.reward_manager.reset(env_mask)
        self.event_manager.reset(env_mask)
        if hasattr(self, "observation_manager"):
            self.observation_manager.reset(env_mask)
        self.episode_length_buf.masked_fill_(env_mask, 0)

    # ------------------------------------------------------------------------------------

    def describe(self) -> str:
        """The tables of every manager's terms."""
        parts = [
            f"ManagerBasedRlEnv: {self.num_envs} envs on {self.device}, robot '{self.robot.cfg.name}', "
            f"step {self.step_dt * 1000:.1f} ms (physics {self.sim.dt * 1000:.1f} ms x {self.sim.cfg.decimation}), "
            f"episode {self.max_episode_length} steps, nconmax {self.sim.nconmax}, njmax {self.sim.njmax}",
            str(self.observation_manager), str(self.action_manager), str(self.command_manager),
            str(self.reward_manager), str(self.termination_manager), str(self.event_manager),
        ]
        if self.curriculum_manager.terms:
            parts.append(str(self.curriculum_manager))
        return "\n".join(parts)
