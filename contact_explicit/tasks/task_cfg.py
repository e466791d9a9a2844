"""A task: environment and agent settings under one name, loaded from ``cfg/tasks/*.yaml``."""

from __future__ import annotations

from dataclasses import dataclass, field

from contact_explicit.envs.env_cfg import EnvCfg
from contact_explicit.rl.agent_cfg import AgentCfg


@dataclass
class TaskCfg:
    """Everything a training run needs, as saved with the run."""

    name: str
    """Registered task name (``--task``)."""
    description: str = ""
    """One line shown by ``--task list``."""
    env_class: str = "contact_explicit.envs:ManagerBasedRlEnv"
    """Environment class (``module:Class``), for tasks that subclass the env."""
    seed: int = 42
    """Random seed of the run."""
    env: EnvCfg = field(default_factory=EnvCfg)
    """Environment settings."""
    agent: AgentCfg = field(default_factory=AgentCfg)
    """Agent settings."""
