"""RL glue: rsl-rl runner construction, entropy-decay PPO, checkpoints."""

from contact_explicit.rl.agent_cfg import AgentCfg
from contact_explicit.rl.ppo import EntropyDecayPPO
