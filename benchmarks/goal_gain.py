"""A probe of a bimanual policy's goal mapping: the repose goal it is told, scaled.

``scaled_goal_delta`` is the task's ``object_goal_delta`` observation (the current and the next
target relative to the object) with the position offsets multiplied by ``pos_gain`` and the
rotation vectors by ``rot_gain``, each one number or one per axis (``pos_gain=[2.0,1.0,1.0]`` asks
twice as far forward only; ``rot_gain=[1.0,2.0,1.0]`` twice the turn about the object's y, the axis
through a fixed repose grip). Put in for the policy's term, it tells the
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
from collections.abc import Sequence

import torch

from contact_explicit.mdp.manipulation import object_goal_delta
from contact_explicit.utils.math import quat_from_rotvec, quat_to_rotvec


def _gains(gain: float | Sequence[float], like: torch.Tensor) -> torch.Tensor:
    """``gain``, one number or one per axis (x, y, z), as a (3,) tensor on ``like``'s device."""
    g = torch.as_tensor(gain, dtype=like.dtype, device=like.device).flatten()
    if g.numel() == 1:
        g = g.expand(3)
    if g.numel() != 3:
        raise ValueError(f"a goal gain is one number or three (x, y, z), got {gain!r}")
    return g


def scale_rotation(q: torch.Tensor, gain: float | Sequence[float]) -> torch.Tensor:
    """Unit quaternions (w first) ``q`` (n, 4) with their rotation vectors scaled by ``gain``, one
    number (the angle scaled about the same axis) or one per axis of ``q``'s frame; capped at a
    half turn; ``q`` and ``-q`` give the same result."""
    rotvec = quat_to_rotvec(q) * _gains(gain, q)
    angle = rotvec.norm(dim=1, keepdim=True)
    return quat_from_rotvec(rotvec * (angle.clamp(max=math.pi) / angle.clamp_min(1e-12)))


def scaled_goal_delta(env, command_name: str, pos_gain: float | Sequence[float] = 1.0,
                      rot_gain: float | Sequence[float] = 1.0) -> torch.Tensor:
    """``object_goal_delta`` with its two targets' position offsets (base frame) times ``pos_gain``
    and their rotation vectors (object frame) times ``rot_gain``, each one number or one per axis
    (x, y, z), (num_envs, 14)."""
    delta = object_goal_delta(env, command_name).clone()
    pos_gain = _gains(pos_gain, delta)
    for start in (0, 7):   # (pos 3, quat 4) of the current target, then of the next one
        delta[:, start:start + 3] *= pos_gain
        delta[:, start + 3:start + 7] = scale_rotation(delta[:, start + 3:start + 7], rot_gain)
    return delta
