"""Batched-tensor helpers for the step path, each in as few kernels as it can be.

On the GPU the managers' step is bound by kernel launches, not arithmetic (docs/benchmarks.md),
so the patterns every term repeats (a masked update of a state buffer, a uniform draw) live here
once, written to launch one kernel where the obvious form launches two or three.
"""

from __future__ import annotations

import torch


def masked_assign_(dst: torch.Tensor, mask: torch.Tensor, value: torch.Tensor | float) -> torch.Tensor:
    """``dst = value`` where ``mask`` (broadcast to ``dst``) is set, in place; returns ``dst``.

    One kernel (``torch.where`` writing into ``dst``) instead of a ``where`` and a ``copy_``.
    ``dst`` may be a view (e.g. a slice of qpos); ``value`` must not partly overlap it.
    """
    if not isinstance(value, torch.Tensor):
        return dst.masked_fill_(mask, value)
    return torch.where(mask, value, dst, out=dst)


def masked_write_(buffer: torch.Tensor, index: slice | torch.Tensor, mask: torch.Tensor,
                  value: torch.Tensor) -> None:
    """``buffer[:, index] = value`` where ``mask`` (num_envs, 1) is set, for a slice index (a
    view, written in place) or an index tensor (a gather and a scatter)."""
    if isinstance(index, slice):
        masked_assign_(buffer[:, index], mask, value)
    else:
        buffer[:, index] = torch.where(mask, value, buffer[:, index])


def sample_uniform(low: float | torch.Tensor, high: float | torch.Tensor, shape, device) -> torch.Tensor:
    """Uniform samples in [low, high) of the given shape; bounds are floats or tensors that
    broadcast to ``shape``. One kernel for float bounds, three for tensor bounds."""
    if isinstance(low, torch.Tensor) or isinstance(high, torch.Tensor):
        return torch.addcmul(torch.as_tensor(low, device=device), torch.rand(shape, device=device), high - low)
    if low > high:
        raise ValueError(f"uniform range [{low}, {high}]: low must not exceed high")
    return torch.empty(shape, device=device).uniform_(low, high)
