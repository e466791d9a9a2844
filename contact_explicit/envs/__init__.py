"""Environments: the manager-based RL env and its config."""

from contact_explicit.envs.env_cfg import EnvCfg
from contact_explicit.envs.manager_based_rl_env import ManagerBasedRlEnv
