"""A probe of a bimanual policy's goal mapping: the repose goal it is told, scaled.

``scaled_goal_delta`` is the task's ``object_goal_delta`` observation (the current and the next
target relative to the object) with the position offsets multiplied by ``pos_gain`` and the
rotations' angles by ``rot_gain`` (about the same axes). Put in for the policy's term, it tells the
policy that each target lies that much further than it does, while the reward, the goal rule and
the metrics keep the true target. If a policy that stops short of its targets only under-gained
them, a gain above 1 would bring the box nearer the true target; if its errors grow instead, what
stops it short is not a gain a bigger command makes up (docs/results.md, fifty-sixth session):

    python play.py --task Humanoid-Bimanual --checkpoint CKPT --num_envs 128 --steps 1050 \\
        cfg/recipes/g1_damped_arms.yaml cfg/recipes/palm_friction.yaml \\
        env.observations.policy.enable_corruption=false env.commands.object_pose.params.tasks=[repose] \\
        env.observations.policy.terms.goal_delta.func=benchmarks.goal_gain:scaled_goal_delta \\
        env.observations.policy.terms.goal_delta.params.pos_gain=1.7
"""

from __future__ import annotations

import math

import torch

from contact_explicit.mdp.manipulation import object_goal_delta


def scale_rotation(q: torch.Tensor, gain: float) -> torch.Tensor:
    """Unit quaternions (w first) ``q`` (n, 4) turned ``gain`` times as far about the same axes,
    capped at a half turn; ``q`` and ``-q`` give the same result."""
    q = q * torch.where(q[:, :1] < 0, -1.0, 1.0)   # the short way round
    sin_half = q[:, 1:].norm(dim=1, keepdim=True)
    half = torch.atan2(sin_half, q[:, :1])
    axis = q[:, 1:] / sin_half.clamp_min(1e-12)
    half = (half * gain).clamp(max=math.pi / 2)
    return torch.cat([torch.cos(half), axis * torch.sin(half)], dim=1)


def scaled_goal_delta(env, command_name: str, pos_gain: float = 1.0, rot_gain: float = 1.0) -> torch.Tensor:
    """``object_goal_delta`` with its two targets' position offsets times ``pos_gain`` and their
    rotation angles times ``rot_gain``, (num_envs, 14)."""
    delta = object_goal_delta(env, command_name).clone()
    for start in (0, 7):   # (pos 3, quat 4) of the current target, then of the next one
        delta[:, start:start + 3] *= pos_gain
        delta[:, start + 3:start + 7] = scale_rotation(delta[:, start + 3:start + 7], rot_gain)
    return delta
