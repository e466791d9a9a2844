"""Observation groups: terms concatenated into one ``(num_envs, dim)`` vector per group."""

from __future__ import annotations

from typing import TYPE_CHECKING

import torch

from contact_explicit.managers.manager_base import ManagerBase
from contact_explicit.managers.term_cfg import NoiseCfg, ObservationGroupCfg, ObservationTermCfg
from contact_explicit.utils.batched import sample_uniform

if TYPE_CHECKING:
    from contact_explicit.envs.manager_based_rl_env import ManagerBasedRlEnv


def apply_noise(x: torch.Tensor, noise: NoiseCfg) -> torch.Tensor:
    """``x`` plus noise of the configured distribution (same shape)."""
    if noise.type == "uniform":
        return x + sample_uniform(noise.low, noise.high, x.shape, x.device)
    return x + torch.randn_like(x) * noise.std


def _term_key(cfg: ObservationTermCfg):
    """Identity of a pure function term's raw value (None for stateful class terms)."""
    if isinstance(cfg.func, type):
        return None
    try:
        return (cfg.func, tuple(sorted((k, repr(v)) for k, v in cfg.params.items())))
    except TypeError:
        return None


class _Group(ManagerBase):
    """The terms of one group, with their history buffers and the group's output buffer."""

    title = "Observations"

    def __init__(self, name: str, cfg: ObservationGroupCfg, env: "ManagerBasedRlEnv",
                 shared: dict | None = None):
        self.group_cfg = cfg
        self.name = name
        # Values of pure function terms computed this step, shared by all groups: the critic
        # usually repeats most of the policy's terms, and they need computing once.
        self.shared = {} if shared is None else shared
        super().__init__(cfg.terms, env, section=f"env.observations.{name}.terms")
        self._keys = {n: _term_key(c) for n, c in self.cfgs.items()}
        self.term_dims: dict[str, int] = {}
        self.history: dict[str, torch.Tensor] = {}
        for term_name in self.terms:
            value = self._compute_raw(term_name)
            if value.ndim != 2 or value.shape[0] != env.num_envs:
                raise ValueError(f"observation term '{self.section}.{term_name}' must return (num_envs, dim), "
                                 f"got {tuple(value.shape)}")
            h = self.cfgs[term_name].history_length
            if h > 0:
                self.history[term_name] = value[:, None].repeat(1, h, 1)
            self.term_dims[term_name] = value.shape[1] * max(h, 1)
        self.dim = sum(self.term_dims.values())
        self.buffer = torch.zeros(env.num_envs, self.dim, device=env.device)

    def _compute_raw(self, term_name: str) -> torch.Tensor:
        cfg: ObservationTermCfg = self.cfgs[term_name]
        key = self._keys[term_name]
        if key is not None and key in self.shared:
            x = self.shared[key]
        else:
            x = self.call(term_name).float()
            if key is not None:
                self.shared[key] = x
        if cfg.noise is not None and self.group_cfg.enable_corruption:
            x = apply_noise(x, cfg.noise)
        if cfg.clip is not None:
            x = x.clamp(cfg.clip[0], cfg.clip[1])
        if cfg.scale is not None:
            x = x * cfg.scale
        return x

    def compute(self) -> torch.Tensor:
        parts = []
        for term_name in self.term_dims:
            x = self._compute_raw(term_name)
            hist = self.history.get(term_name)
            if hist is not None:
                hist[:, :-1] = hist[:, 1:].clone()
                hist[:, -1] = x
                x = hist.flatten(1)
            parts.append(x)
        torch.cat(parts, dim=1, out=self.buffer)  # one copy into the persistent buffer
        return self.buffer

    def reset(self, env_mask: torch.Tensor) -> None:
        self.reset_terms(env_mask)
        for term_name, hist in self.history.items():
            # A fresh episode has no past: fill its history with the current value.
            x = self._compute_raw(term_name)
            hist[:] = torch.where(env_mask[:, None, None], x[:, None].expand_as(hist), hist)

    def table_header(self):
        return ("term", "function", "dim", "noise", "clip", "scale", "history")

    def table_rows(self):
        rows = []
        for n, c in self.cfgs.items():
            noise = "-" if c.noise is None or not self.group_cfg.enable_corruption else (
                f"U({c.noise.low},{c.noise.high})" if c.noise.type == "uniform" else f"N(0,{c.noise.std})")
            rows.append((n, c.func.__qualname__, self.term_dims[n], noise, c.clip or "-", c.scale or "-",
                         c.history_length or "-"))
        return rows


class ObservationManager:
    """All observation groups; :meth:`compute` returns ``{group: (num_envs, dim)}``."""

    def __init__(self, groups: dict[str, ObservationGroupCfg], env: "ManagerBasedRlEnv"):
        self._shared: dict = {}
        self.groups = {name: _Group(name, cfg, env, self._shared) for name, cfg in groups.items()}
        self._shared.clear()

    @property
    def group_dims(self) -> dict[str, int]:
        return {name: g.dim for name, g in self.groups.items()}

    def compute(self) -> dict[str, torch.Tensor]:
        """Every group's observation vector; the tensors are persistent buffers (copy to keep)."""
        self._shared.clear()
        out = {name: g.compute() for name, g in self.groups.items()}
        self._shared.clear()
        return out

    def reset(self, env_mask: torch.Tensor) -> None:
        self._shared.clear()
        for g in self.groups.values():
            g.reset(env_mask)
        self._shared.clear()

    def __str__(self) -> str:
        return "\n".join(f"[group '{name}', dim {g.dim}]\n{g}" for name, g in self.groups.items())
