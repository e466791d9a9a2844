"""Configuration of manager terms: a function or class plus its parameters, and per-manager extras.

Function terms are called as ``func(env, **params)`` (events and curricula also receive the
``(num_envs,)`` bool mask of the environments they act on: ``func(env, env_mask, **params)``).
Class terms (subclasses of :class:`~contact_explicit.managers.manager_base.ManagerTerm`) are
built once as ``cls(env, cfg)`` and then called like functions.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable, Literal


@dataclass(kw_only=True)
class TermCfg:
    """A term: what to compute and with which parameters."""

    func: Callable
    """Function or ManagerTerm class; in YAML a name from ``contact_explicit.mdp`` or ``pkg.module:name``."""
    params: dict[str, Any] = field(default_factory=dict)
    """Keyword arguments of the function (or the class's ``Params``)."""


@dataclass
class NoiseCfg:
    """Additive observation noise."""

    type: Literal["uniform", "gaussian"] = "uniform"
    """Distribution of the noise."""
    low: float = 0.0
    """Lower bound (uniform)."""
    high: float = 0.0
    """Upper bound (uniform)."""
    std: float = 0.0
    """Standard deviation (gaussian)."""


@dataclass(kw_only=True)
class ObservationTermCfg(TermCfg):
    """One observation term: computed, then noise, clip and scale, then history, in that order."""

    noise: NoiseCfg | None = None
    """Noise added when the group has corruption enabled."""
    clip: tuple[float, float] | None = None
    """Clip range applied after noise."""
    scale: float | None = None
    """Factor applied after clipping."""
    history_length: int = 0
    """Past values stacked (oldest first) and flattened; 0 keeps only the current value."""


@dataclass
class ObservationGroupCfg:
    """A named observation vector (e.g. ``policy``, ``critic``) made of terms concatenated in order."""

    terms: dict[str, ObservationTermCfg] = field(default_factory=dict)
    """Terms in concatenation order."""
    enable_corruption: bool = False
    """Add each term's noise (typically on for the policy, off for the critic)."""


@dataclass(kw_only=True)
class RewardTermCfg(TermCfg):
    """A reward term; the manager adds ``weight * value * step_dt``."""

    weight: float
    """Weight (per second: it is scaled by the environment step)."""


@dataclass(kw_only=True)
class TerminationTermCfg(TermCfg):
    """A condition that ends an episode."""

    time_out: bool = False
    """True for truncations (bootstrapped by PPO), False for failures."""


@dataclass(kw_only=True)
class EventTermCfg(TermCfg):
    """A state or model change at start-up, at reset or at random intervals."""

    mode: Literal["startup", "reset", "interval"]
    """When the event fires."""
    interval_range_s: tuple[float, float] | None = None
    """For ``interval`` events: time between firings, drawn per environment (s)."""


@dataclass(kw_only=True)
class CommandTermCfg(TermCfg):
    """A command generator (a CommandTerm class)."""

    resampling_time_range: tuple[float, float] = (10.0, 10.0)
    """Time between resamplings, drawn per environment (s)."""


@dataclass(kw_only=True)
class ActionTermCfg(TermCfg):
    """An action term (an ActionTerm class) that owns a slice of the policy's action vector."""


@dataclass(kw_only=True)
class CurriculumTermCfg(TermCfg):
    """A curriculum rule, run at every reset with the mask of the resetting environments."""
