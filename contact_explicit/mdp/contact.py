"""Contact-goal terms: the paper's observations and reach / hold / detach rewards.

Each reads a contact-goal command (:class:`~contact_explicit.mdp.commands.ContactGoalBase`) by name. Rewards are
summed over end-effectors; ``d`` is the L2 distance between the goal location ``p_1`` and the
end-effector position, and the paper's kernel is ``exp(-d / sigma^2)``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import torch

from contact_explicit.mdp.commands.contact_goal import ContactGoalBase

if TYPE_CHECKING:
    from contact_explicit.envs import ManagerBasedRlEnv


def _goal(env: "ManagerBasedRlEnv", command_name: str) -> ContactGoalBase:
    return env.command_manager.get(command_name, ContactGoalBase)


def _distance(env: "ManagerBasedRlEnv", goal: ContactGoalBase) -> torch.Tensor:
    """|p_1 - p_act| per end-effector, (num_envs, num_ee)."""
    return (goal.location - env.robot.ee_pos_w).norm(dim=-1)


# Observations --------------------------------------------------------------------------


def contact_indicators(env: "ManagerBasedRlEnv", command_name: str) -> torch.Tensor:
    """Current and next contact indicators I_1, I_2 of all end-effectors, (num_envs, 2 * num_ee)."""
    g = _goal(env, command_name)
    return torch.cat([g.indicator, g.next_indicator], dim=1).float()


def contact_locations_b(env: "ManagerBasedRlEnv", command_name: str) -> torch.Tensor:
    """Current and next contact locations p_1, p_2 in the base frame, (num_envs, 2 * num_ee * 3)."""
    p1, p2 = _goal(env, command_name).locations_b()
    return torch.cat([p1.flatten(1), p2.flatten(1)], dim=1)


def contact_time_left(env: "ManagerBasedRlEnv", command_name: str) -> torch.Tensor:
    """Time left s in the current contact command (0 while overdue), (num_envs, 1)."""
    return _goal(env, command_name).time_left_contact.clamp(min=0.0)[:, None]


def contact_goal_distance(env: "ManagerBasedRlEnv", command_name: str) -> torch.Tensor:
    """Each end-effector's distance to its current goal location, (num_envs, num_ee)."""
    g = _goal(env, command_name)
    return _distance(env, g)


# Rewards -------------------------------------------------------------------------------


def contact_reach(env: "ManagerBasedRlEnv", command_name: str, sigma: float) -> torch.Tensor:
    """r_reach = exp(-d / sigma^2) while I_1 = 0 and s <= delta."""
    g = _goal(env, command_name)
    return (torch.exp(-_distance(env, g) / sigma**2) * g.phases["reach"]).sum(dim=1)


def contact_hold(env: "ManagerBasedRlEnv", command_name: str, sigma: float, alpha_hold: float) -> torch.Tensor:
    """r_hold = 1 + alpha_hold * exp(-d / sigma^2) while desired and actual contact are both 1."""
    g = _goal(env, command_name)
    both = g.indicator & env.robot.ee_contact
    return ((1.0 + alpha_hold * torch.exp(-_distance(env, g) / sigma**2)) * both).sum(dim=1)


def contact_detach(env: "ManagerBasedRlEnv", command_name: str) -> torch.Tensor:
    """r_detach = 1 while desired and actual contact are both 0 and s > delta."""
    g = _goal(env, command_name)
    return (g.phases["detach"] & ~env.robot.ee_contact).float().sum(dim=1)


def contact_goal_reached(env: "ManagerBasedRlEnv", command_name: str) -> torch.Tensor:
    """1 in the step a goal is reached by the advance rule (the paper's progress bonus)."""
    return _goal(env, command_name).goal_reached
