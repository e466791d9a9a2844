"""Quaternion and frame helpers. Quaternions are (w, x, y, z), as in MuJoCo; shapes (..., 4)."""

from __future__ import annotations

import functools

import torch

# Hamilton product as a sum of signed pairwise products: out_i = sum_n S[i, n] * a_j b_k with
# (j, k) = PAIRS[i, n] (flat index 4 j + k). Four kernels for any batch instead of ten.
_QUAT_MUL_PAIRS = ((0, 5, 10, 15), (1, 4, 11, 14), (2, 7, 8, 13), (3, 6, 9, 12))
_QUAT_MUL_SIGNS = ((1.0, -1.0, -1.0, -1.0), (1.0, 1.0, 1.0, -1.0), (1.0, -1.0, 1.0, 1.0), (1.0, 1.0, -1.0, 1.0))
# Quaternion of extrinsic x-y-z Euler angles: every component is c c c + sign * s s s over
# (roll, pitch, yaw) halves, each factor a cosine (index 0-2) or a sine (3-5) of one angle.
_EULER_FACTORS = ((0, 1, 2), (3, 1, 2), (0, 4, 2), (0, 1, 5),     # first products of w, x, y, z
                  (3, 4, 5), (0, 4, 5), (3, 1, 5), (3, 4, 2))     # second products
_EULER_SIGNS = (1.0, -1.0, 1.0, -1.0)


@functools.lru_cache(maxsize=16)
def _constants(name: str, device: torch.device, dtype: torch.dtype) -> tuple[torch.Tensor, torch.Tensor]:
    """Index and sign tensors of the product tables above, built once per device and dtype."""
    if name == "quat_mul":
        return (torch.tensor(_QUAT_MUL_PAIRS, device=device), torch.tensor(_QUAT_MUL_SIGNS, device=device, dtype=dtype))
    return torch.tensor(_EULER_FACTORS, device=device), torch.tensor(_EULER_SIGNS, device=device, dtype=dtype)


def quat_conjugate(q: torch.Tensor) -> torch.Tensor:
    """Conjugate (inverse for unit quaternions), (..., 4)."""
    return torch.cat([q[..., :1], -q[..., 1:]], dim=-1)


def quat_unique(q: torch.Tensor) -> torch.Tensor:
    """q or -q, whichever has w >= 0: one of the two quaternions of each rotation, (..., 4)."""
    return torch.where(q[..., :1] < 0, -q, q)


def quat_to_rotvec(q: torch.Tensor) -> torch.Tensor:
    """Axis times angle (rad, in [0, pi]) of unit quaternions ``q`` (..., 4), w first: the shorter
    of the two rotations, so ``q`` and ``-q`` give the same vector, (..., 3)."""
    q = quat_unique(q)
    xyz = q[..., 1:]
    sin_half = xyz.norm(dim=-1, keepdim=True)
    angle = 2.0 * torch.atan2(sin_half, q[..., :1])
    return torch.where(sin_half > 1e-9, xyz / sin_half.clamp_min(1e-9) * angle, 2.0 * xyz)


def quat_from_rotvec(v: torch.Tensor) -> torch.Tensor:
    """Unit quaternions (w first) of rotation vectors ``v`` (..., 3), axis times angle (rad), (..., 4)."""
    angle = v.norm(dim=-1, keepdim=True)
    axis = v / angle.clamp_min(1e-12)
    return torch.cat([torch.cos(0.5 * angle), axis * torch.sin(0.5 * angle)], dim=-1)


def quat_mul(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    """Hamilton product a * b, (..., 4)."""
    pairs, signs = _constants("quat_mul", a.device, a.dtype)
    products = (a[..., :, None] * b[..., None, :]).flatten(-2)     # (..., 16): a_j b_k
    return (products[..., pairs] * signs).sum(dim=-1)


def quat_apply(q: torch.Tensor, v: torch.Tensor) -> torch.Tensor:
    """Rotate vectors v (..., 3) by q (..., 4): body frame to world frame."""
    w, xyz = q[..., :1], q[..., 1:]
    t = 2.0 * torch.cross(xyz, v, dim=-1)
    return v + w * t + torch.cross(xyz, t, dim=-1)


def quat_apply_inverse(q: torch.Tensor, v: torch.Tensor) -> torch.Tensor:
    """Rotate vectors v (..., 3) by the inverse of q: world frame to body frame."""
    w, xyz = q[..., :1], q[..., 1:]
    t = 2.0 * torch.cross(xyz, v, dim=-1)
    return v - w * t + torch.cross(xyz, t, dim=-1)


def quat_from_euler_xyz(roll: torch.Tensor, pitch: torch.Tensor, yaw: torch.Tensor) -> torch.Tensor:
    """Quaternion of extrinsic x-y-z (roll, pitch, yaw) rotations, (..., 4)."""
    factors, signs = _constants("euler", roll.device, roll.dtype)
    half = torch.stack([roll, pitch, yaw], dim=-1) * 0.5
    cos_sin = torch.cat([half.cos(), half.sin()], dim=-1)      # (..., 6): cr cp cy sr sp sy
    products = cos_sin[..., factors].prod(dim=-1)              # (..., 8)
    return torch.addcmul(products[..., :4], products[..., 4:], signs)


def offset_pose(pos: torch.Tensor, quat: torch.Tensor, offsets: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """A pose (3,), (4,) moved by ``offsets`` (n, 6: x, y, z in the world frame, then roll, pitch,
    yaw applied after ``quat``): positions (n, 3), orientations (n, 4)."""
    turn = quat_from_euler_xyz(offsets[:, 3], offsets[:, 4], offsets[:, 5])
    return pos + offsets[:, :3], quat_mul(quat.expand(offsets.shape[0], 4), turn)


def yaw_from_quat(q: torch.Tensor) -> torch.Tensor:
    """Heading angle (rad) of q about the world z axis, (...,)."""
    w, x, y, z = q.unbind(-1)
    return torch.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def rotate_z(v: torch.Tensor, angle: torch.Tensor) -> torch.Tensor:
    """v (..., 2) or (..., 3) with its x, y turned by ``angle`` (rad, broadcast to (...,)) about z."""
    c, s = torch.cos(angle), torch.sin(angle)
    x, y = v[..., 0], v[..., 1]
    return torch.cat([torch.stack([c * x - s * y, s * x + c * y], dim=-1), v[..., 2:]], dim=-1)


def yaw_quat(q: torch.Tensor) -> torch.Tensor:
    """The pure-yaw part of q, (..., 4)."""
    half = 0.5 * yaw_from_quat(q)
    zero = torch.zeros_like(half)
    return torch.stack([torch.cos(half), zero, zero, torch.sin(half)], dim=-1)


def quat_angle_error(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    """Rotation angle (rad, in [0, pi]) between orientations a and b, (...,)."""
    rel = quat_mul(quat_conjugate(a), b)
    return 2.0 * torch.atan2(rel[..., 1:].norm(dim=-1), rel[..., 0].abs())

