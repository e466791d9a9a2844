"""Quaternion helpers against MuJoCo's own routines, and the batched step-path helpers."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
import torch

from contact_explicit.utils.batched import masked_assign_, masked_write_, sample_uniform
from contact_explicit.utils.math import (
    quat_angle_error,
    quat_apply,
    quat_apply_inverse,
    quat_from_euler_xyz,
    quat_mul,
    rotate_z,
    yaw_from_quat,
)


def _random_quats(n, rng):
    q = rng.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def test_quaternion_product_and_rotation_match_mujoco():
    rng = np.random.default_rng(0)
    a, b, v = _random_quats(16, rng), _random_quats(16, rng), rng.normal(size=(16, 3))
    ours = quat_mul(torch.tensor(a), torch.tensor(b)).numpy()
    rot = quat_apply(torch.tensor(a), torch.tensor(v)).numpy()
    for i in range(16):
        ref, r = np.zeros(4), np.zeros(3)
        mujoco.mju_mulQuat(ref, a[i], b[i])
        mujoco.mju_rotVecQuat(r, v[i], a[i])
        assert np.allclose(ours[i], ref, atol=1e-12) and np.allclose(rot[i], r, atol=1e-12)
    back = quat_apply_inverse(torch.tensor(a), torch.tensor(rot)).numpy()
    assert np.allclose(back, v, atol=1e-12)


def test_euler_yaw_and_angle_error():
    roll, pitch, yaw = torch.tensor([0.3]), torch.tensor([-0.2]), torch.tensor([1.1])
    q = quat_from_euler_xyz(roll, pitch, yaw).numpy()[0].astype(np.float64)
    mat = np.zeros(9)
    mujoco.mju_quat2Mat(mat, q)
    # extrinsic x-y-z = R_z(yaw) R_y(pitch) R_x(roll)
    cx, sx, cy, sy, cz, sz = np.cos(0.3), np.sin(0.3), np.cos(-0.2), np.sin(-0.2), np.cos(1.1), np.sin(1.1)
    rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    assert np.allclose(mat.reshape(3, 3), rz @ ry @ rx, atol=1e-6)
    yaw_only = quat_from_euler_xyz(torch.zeros(1), torch.zeros(1), torch.tensor([2.0]))
    assert torch.allclose(yaw_from_quat(yaw_only), torch.tensor([2.0]), atol=1e-6)
    assert torch.allclose(quat_angle_error(torch.tensor([[1.0, 0, 0, 0]]), yaw_only), torch.tensor([2.0]), atol=1e-6)


def test_rotate_z_matches_the_quaternion_rotation_about_z():
    rng = np.random.default_rng(1)
    v = torch.tensor(rng.normal(size=(5, 3)), dtype=torch.float32)
    angle = torch.tensor(rng.uniform(-3, 3, size=5), dtype=torch.float32)
    zero = torch.zeros(5)
    want = quat_apply(quat_from_euler_xyz(zero, zero, angle), v)
    assert torch.allclose(rotate_z(v, angle), want, atol=1e-6)
    assert torch.allclose(rotate_z(v[:, :2], angle), want[:, :2], atol=1e-6)     # planar points too


def test_euler_to_quaternion_matches_mujoco_for_batches():
    rng = np.random.default_rng(2)
    euler = rng.uniform(-3.0, 3.0, size=(2, 5, 3))          # any batch shape
    q = quat_from_euler_xyz(*torch.tensor(euler).unbind(-1)).numpy()
    assert q.shape == (2, 5, 4)
    for idx in np.ndindex(2, 5):
        ref = np.zeros(4)
        mujoco.mju_euler2Quat(ref, euler[idx], "XYZ")       # upper case: extrinsic x, y, z
        assert np.allclose(q[idx], ref, atol=1e-12)


def test_masked_assign_writes_only_masked_rows_of_a_view():
    qpos = torch.arange(20.0).reshape(4, 5)
    mask = torch.tensor([True, False, True, False])
    masked_assign_(qpos[:, 1:3], mask[:, None], torch.full((4, 2), -1.0))
    want = torch.arange(20.0).reshape(4, 5)
    want[0, 1:3] = want[2, 1:3] = -1.0
    assert torch.equal(qpos, want)
    masked_assign_(qpos[:, 3:], mask[:, None], 0.0)            # a scalar value
    want[0, 3:] = want[2, 3:] = 0.0
    assert torch.equal(qpos, want)


def test_masked_write_with_slice_and_index_tensor():
    mask = torch.tensor([False, True, True])[:, None]
    for index in (slice(1, 3), torch.tensor([1, 3])):
        buf = torch.zeros(3, 4)
        masked_write_(buf, index, mask, torch.ones(3, 2))
        want = torch.zeros(3, 4)
        want[1:, index] = 1.0
        assert torch.equal(buf, want), index


def test_sample_uniform_ranges_and_bad_range():
    torch.manual_seed(0)
    x = sample_uniform(-0.5, 1.5, (4000,), "cpu")
    assert x.min() >= -0.5 and x.max() < 1.5 and abs(x.mean().item() - 0.5) < 0.05
    lo, hi = torch.tensor([0.0, 10.0]), torch.tensor([1.0, 10.0])
    y = sample_uniform(lo, hi, (1000, 2), "cpu")              # per-column tensor bounds
    assert y[:, 0].min() >= 0.0 and y[:, 0].max() < 1.0 and torch.all(y[:, 1] == 10.0)
    assert torch.all(sample_uniform(0.3, 0.3, (5,), "cpu") == 0.3)
    with pytest.raises(ValueError, match=r"\[1.0, 0.0\]"):
        sample_uniform(1.0, 0.0, (5,), "cpu")
