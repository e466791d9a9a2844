"""Configuration of a manager-based RL environment."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from contact_explicit.managers.term_cfg import (
    ActionTermCfg,
    CommandTermCfg,
    CurriculumTermCfg,
    EventTermCfg,
    ObservationGroupCfg,
    RewardTermCfg,
    TerminationTermCfg,
)
from contact_explicit.sim.scene import SceneCfg
from contact_explicit.sim.simulation import SimCfg


@dataclass
class EnvCfg:
    """Scene, physics and the terms of every manager."""

    num_envs: int = 4096
    """Number of parallel environments (one mujoco-warp world each)."""
    episode_length_s: float = 20.0
    """Episode length (s); the ``time_out`` termination term ends episodes at this length."""
    scene: SceneCfg = field(default_factory=SceneCfg)
    """Robot, terrain and sensors."""
    sim: SimCfg = field(default_factory=SimCfg)
    """Physics settings."""
    observations: dict[str, ObservationGroupCfg] = field(default_factory=dict)
    """Observation groups; ``policy`` and ``critic`` are what the agent reads."""
    actions: dict[str, ActionTermCfg] = field(default_factory=dict)
    """Action terms, in the order their slices appear in the action vector."""
    commands: dict[str, CommandTermCfg] = field(default_factory=dict)
    """Command generators."""
    rewards: dict[str, RewardTermCfg] = field(default_factory=dict)
    """Reward terms."""
    terminations: dict[str, TerminationTermCfg] = field(default_factory=dict)
    """Termination terms."""
    events: dict[str, EventTermCfg] = field(default_factory=dict)
    """Start-up, reset and interval events."""
    curriculum: dict[str, CurriculumTermCfg] = field(default_factory=dict)
    """Curriculum rules."""
    log_interval: int = 24
    """Environment steps between episode-statistic reports in ``extras['log']`` (set to the rollout length)."""

    @property
    def max_episode_length(self) -> int:
        """Environment steps of a full episode: ``episode_length_s`` over ``sim.dt * sim.decimation``, rounded up."""
        return int(math.ceil(self.episode_length_s / (self.sim.dt * self.sim.decimation)))
