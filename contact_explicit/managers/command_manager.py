"""Commands: goal generators with per-environment resampling timers and tracking metrics."""

from __future__ import annotations

from typing import TYPE_CHECKING, TypeVar

import torch

from contact_explicit.managers.manager_base import ManagerBase, ManagerTerm
from contact_explicit.managers.term_cfg import CommandTermCfg
from contact_explicit.utils.batched import masked_assign_, sample_uniform

if TYPE_CHECKING:
    from contact_explicit.envs.manager_based_rl_env import ManagerBasedRlEnv

T = TypeVar("T", bound="CommandTerm")


class CommandTerm(ManagerTerm):
    """A command. Subclasses implement :meth:`_resample` (masked) and :meth:`_update_metrics`.

    ``time_left`` (num_envs,) counts down every step; where it runs out the command is
    resampled and the timer redrawn from ``resampling_time_range``. ``metrics`` holds
    per-environment running values (num_envs,) summed over the measured steps of the episode and
    logged at its end as per-step means; a step is measured when the env acted in it (see
    :meth:`_measure_step`).
    """

    cfg: CommandTermCfg

    def __init__(self, env: "ManagerBasedRlEnv", cfg: CommandTermCfg, name: str = ""):
        super().__init__(env, cfg, name)
        self.time_left = torch.zeros(self.num_envs, device=self.device)
        self.metrics: dict[str, torch.Tensor] = {}
        self._steps = torch.zeros(self.num_envs, device=self.device)
        """Measured steps of the running episode, (num_envs,)."""
        self._acted = torch.zeros(self.num_envs, dtype=torch.bool, device=self.device)
        """Whether this step is measured, (num_envs,) bool (set by :meth:`_measure_step`)."""

    @property
    def command(self) -> torch.Tensor:
        """The command tensor, (num_envs, ...)."""
        raise NotImplementedError

    def _resample(self, env_mask: torch.Tensor) -> None:
        """Draw new commands where ``env_mask`` (num_envs,) is set; leave the others unchanged."""
        raise NotImplementedError

    def _measure_step(self) -> torch.Tensor:
        """Mark and count the envs whose metrics this step measures, (num_envs,) bool.

        An env reset inside this step stands at its reset state, which no action of the policy
        produced: it is left out once. After a reset outside the step (``env.reset()``) the first
        step is the policy's and counts."""
        self._acted.copy_(self.env.episode_length_buf > 0)
        self._steps += self._acted
        return self._acted

    def _update_metrics(self) -> None:
        """Accumulate per-step tracking metrics into :attr:`metrics`, where :attr:`_acted`."""

    def _update(self, dt: float) -> None:
        """Per-step update of command state that is not a resampling (e.g. heading control)."""

    def refresh(self) -> None:
        """Recompute derived command state (e.g. goal positions from a plan) without advancing time.

        ``compute`` must leave the command current; ``reset`` need not (the env steps commands
        after every reset and calls ``refresh`` after a reset outside the step)."""

    def _draw_time(self, env_mask: torch.Tensor) -> None:
        lo, hi = self.cfg.resampling_time_range
        masked_assign_(self.time_left, env_mask, sample_uniform(lo, hi, self.num_envs, self.device))

    def compute(self, dt: float) -> None:
        self._measure_step()
        self._update_metrics()
        self.time_left.sub_(dt)
        expired = self.time_left <= 0.0
        self._draw_time(expired)
        self._resample(expired)
        self._update(dt)

    def reset(self, env_mask: torch.Tensor) -> None:
        for m in self.metrics.values():
            m.masked_fill_(env_mask, 0.0)
        self._steps.masked_fill_(env_mask, 0.0)
        self._draw_time(env_mask)
        self._resample(env_mask)

    def episode_metrics(self) -> dict[str, torch.Tensor]:
        """Per-step mean of each metric over the measured steps of the running episode, (num_envs,) each."""
        steps = self._steps.clamp(min=1)
        return {k: v / steps for k, v in self.metrics.items()}

    def __call__(self, env, *args):
        return self.command


class CommandManager(ManagerBase):
    """Steps every command term and exposes them by name: ``env.command_manager.get("base_velocity")``."""

    title = "Commands"

    def __init__(self, terms: dict[str, CommandTermCfg], env: "ManagerBasedRlEnv"):
        super().__init__(terms, env, section="env.commands")
        for name, term in self.terms.items():
            if not isinstance(term, CommandTerm):
                raise TypeError(f"env.commands.{name}.func must be a CommandTerm class, got {term!r}")

    def get(self, name: str, kind: type | None = None) -> CommandTerm:
        """The command term ``name``; with ``kind``, it must be an instance of that class."""
        if name not in self.terms:
            raise KeyError(f"unknown command '{name}'; valid: {', '.join(self.terms) or '(none)'}")
        term = self.terms[name]
        if kind is not None and not isinstance(term, kind):
            raise TypeError(f"command '{name}' is a {type(term).__name__}, not a {kind.__name__}")
        return term

    def find(self, kind: type[T]) -> T:
        """The first command term that is a ``kind``, for tools that work with any task using one.

        Raises LookupError naming the task's terms and their classes when none is."""
        for term in self.terms.values():
            if isinstance(term, kind):
                return term
        have = ", ".join(f"{n} ({type(t).__name__})" for n, t in self.terms.items()) or "(none)"
        raise LookupError(f"no command term is a {kind.__name__}; the task's commands: {have}")

    def compute(self, dt: float) -> None:
        for term in self.terms.values():
            term.compute(dt)

    def reset(self, env_mask: torch.Tensor) -> None:
        for term in self.terms.values():
            term.reset(env_mask)

    def refresh(self) -> None:
        for term in self.terms.values():
            term.refresh()

    def episode_metrics(self) -> dict[str, torch.Tensor]:
        out = {}
        for name, term in self.terms.items():
            out.update({f"Metrics/{name}/{k}": v for k, v in term.episode_metrics().items()})
        return out

    def table_header(self):
        return ("term", "class", "resampling (s)")

    def table_rows(self):
        return [(n, type(t).__qualname__, self.cfgs[n].resampling_time_range) for n, t in self.terms.items()]
