"""What every manager shares: term resolution and validation, and the table printed at build."""

from __future__ import annotations

import inspect
from typing import TYPE_CHECKING, Any, ClassVar

import torch

from contact_explicit.managers.term_cfg import TermCfg
from contact_explicit.utils.config import check_params, from_dict

if TYPE_CHECKING:
    from contact_explicit.envs.manager_based_rl_env import ManagerBasedRlEnv


class ManagerTerm:
    """A stateful term. Subclasses may declare a ``Params`` dataclass that validates ``cfg.params``.

    Built once as ``cls(env, cfg)``; called as ``term(env, *args)`` with the manager's arguments;
    ``reset(env_mask)`` clears per-environment state of the environments in the mask.
    """

    Params: ClassVar[type | None] = None

    def __init__(self, env: "ManagerBasedRlEnv", cfg: TermCfg, name: str = ""):
        self.env = env
        self.cfg = cfg
        self.name = name
        self.num_envs = env.num_envs
        self.device = env.device
        self.params: Any = from_dict(self.Params, cfg.params, where=name) if self.Params else cfg.params

    def reset(self, env_mask: torch.Tensor) -> None:
        """Clear the state of the environments where ``env_mask`` (num_envs,) is True."""

    def __call__(self, env: "ManagerBasedRlEnv", *args) -> Any:
        raise NotImplementedError


def _describe(func: Any) -> str:
    return getattr(func, "__qualname__", repr(func))


class ManagerBase:
    """Holds named terms of one kind; function terms are checked against their signatures."""

    #: Leading positional arguments the manager passes before ``params`` (after ``env``).
    num_call_args: ClassVar[int] = 0
    #: Heading of the table printed at build.
    title: ClassVar[str] = "Manager"

    def __init__(self, terms: dict[str, TermCfg], env: "ManagerBasedRlEnv", section: str):
        self.env = env
        self.section = section
        self.cfgs = dict(terms)
        self.terms: dict[str, Any] = {}
        for name, cfg in self.cfgs.items():
            self.terms[name] = self._build_term(name, cfg)

    def _build_term(self, name: str, cfg: TermCfg) -> Any:
        where = f"{self.section}.{name}"
        if inspect.isclass(cfg.func):
            if not issubclass(cfg.func, ManagerTerm):
                raise TypeError(f"{where}.func: class {cfg.func.__qualname__} must subclass ManagerTerm")
            return cfg.func(self.env, cfg, name=where)
        check_params(cfg.func, cfg.params, where, skip=1 + self.num_call_args)
        return cfg.func

    def call(self, name: str, *args) -> Any:
        term = self.terms[name]
        if isinstance(term, ManagerTerm):
            return term(self.env, *args)
        return term(self.env, *args, **self.cfgs[name].params)

    def check_outputs(self, shape: tuple[int, ...]) -> None:
        """Call every term once so a bad parameter or output shape fails at build, not mid-training."""
        for name in self.terms:
            value = self.call(name)
            if not isinstance(value, torch.Tensor) or tuple(value.shape) != shape:
                got = tuple(value.shape) if isinstance(value, torch.Tensor) else type(value).__name__
                raise ValueError(f"term '{self.section}.{name}' must return a tensor of shape {shape}, got {got}")

    def reset_terms(self, env_mask: torch.Tensor) -> None:
        for term in self.terms.values():
            if isinstance(term, ManagerTerm):
                term.reset(env_mask)

    # Table ----------------------------------------------------------------------------------

    def table_rows(self) -> list[tuple[str, ...]]:
        return [(name, _describe(cfg.func)) for name, cfg in self.cfgs.items()]

    def table_header(self) -> tuple[str, ...]:
        return ("term", "function")

    def __str__(self) -> str:
        header, rows = self.table_header(), self.table_rows()
        widths = [max(len(str(r[i])) for r in [header, *rows]) for i in range(len(header))]
        line = "+-" + "-+-".join("-" * w for w in widths) + "-+"
        fmt = lambda r: "| " + " | ".join(str(c).ljust(w) for c, w in zip(r, widths)) + " |"  # noqa: E731
        title = f" {self.title} ({len(rows)} terms) "
        return "\n".join([title.center(len(line), "="), line, fmt(header), line, *map(fmt, rows), line])

