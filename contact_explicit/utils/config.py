"""Typed configuration: dataclasses filled from YAML with strict key and type checking.

Every task's settings live in YAML under ``cfg/``. A YAML file may name a ``base:`` file
whose contents it extends (deep merge), and any mapping in it may name a part of another file as
its own base (``copy_of: ../tasks/humanoid_bimanual.yaml#env.observations.policy``), so a recipe
can reuse another task's observation group without restating it; a list item ``{copy_of: ...}``
naming a list splices its items in (``copy_of: g1_arms.yaml#actuators``). In a mapping of configs (terms,
observation groups, objects) an entry set to ``null`` is removed; elsewhere ``null`` is the value None. Dotted CLI
overrides (``env.sim.dt=0.004``) and YAML files of partial settings (``cfg/recipes/*.yaml``) are
applied to the raw mapping before validation, so a typo in an override is reported exactly like
a typo in YAML.
"""

from __future__ import annotations

import dataclasses
import difflib
import importlib
import inspect
import types
import typing
from pathlib import Path
from typing import Any, Callable, get_args, get_origin, get_type_hints

import yaml


class ConfigError(ValueError):
    """A configuration value, key or file that cannot be used, with what would be valid."""


def suggest(name: str, valid: typing.Iterable[str]) -> str:
    """The tail of an error about ``name``: the closest of ``valid`` and all of them."""
    valid = sorted(valid)
    close = difflib.get_close_matches(name, valid, n=1)
    hint = f" (did you mean '{close[0]}'?)" if close else ""
    return f"{hint}; valid: {', '.join(valid) if valid else '(none)'}"


# --------------------------------------------------------------------------------------
# YAML files
# --------------------------------------------------------------------------------------


def deep_merge(base: dict, child: dict) -> dict:
    """Return ``base`` updated recursively by ``child`` (neither is modified)."""
    out = dict(base)
    for key, value in child.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = deep_merge(out[key], value)
        else:
            out[key] = value
    return out


def load_yaml(path: str | Path) -> dict:
    """Load a YAML mapping, resolving its ``base:`` chain relative to the file."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"config file '{path}' does not exist")
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except yaml.YAMLError as err:
        raise ConfigError(f"config file '{path}' is not valid YAML: {err}") from None
    if not isinstance(data, dict):
        raise ConfigError(f"config file '{path}' must hold a mapping, got {type(data).__name__}")
    data = _resolve_copies(data, path)
    base = data.pop("base", None)
    if base is not None:
        data = deep_merge(load_yaml(path.parent / base), data)
    return data


#: Key of a mapping that takes a part of another YAML file as its base: ``FILE#dotted.key``.
COPY_KEY = "copy_of"


def _resolve_copies(node: Any, path: Path) -> Any:
    """``node`` with every mapping that holds :data:`COPY_KEY` replaced by the named part of the
    named file (its path relative to ``path``'s folder) updated by the mapping's other keys. In a
    list, an item that is only ``{copy_of: FILE#key}`` naming a list is replaced by that list's
    items, so a list can extend another file's (a robot's actuator groups, e.g.)."""
    if isinstance(node, list):
        out = []
        for item in node:
            if isinstance(item, dict) and list(item) == [COPY_KEY]:
                part = _copied_part(item[COPY_KEY], path)
                if isinstance(part, list):
                    out += part
                    continue
            out.append(_resolve_copies(item, path))
        return out
    if not isinstance(node, dict):
        return node
    node = {k: _resolve_copies(v, path) for k, v in node.items()}
    ref = node.pop(COPY_KEY, None)
    if ref is None:
        return node
    part = _copied_part(ref, path)
    if not isinstance(part, dict):
        what = "a list, which only a list item holding nothing but copy_of can take" if isinstance(part, list) \
            else f"a {type(part).__name__}, not a mapping"
        raise ConfigError(f"{path}: {COPY_KEY} '{ref}' names {what}")
    return deep_merge(part, node)


def _copied_part(ref: Any, path: Path) -> Any:
    """The part of another YAML file that a :data:`COPY_KEY` reference ``FILE#dotted.key`` names."""
    if not isinstance(ref, str) or "#" not in ref:
        raise ConfigError(f"{path}: {COPY_KEY} must be 'FILE#dotted.key' (e.g. "
                          f"'../tasks/humanoid_bimanual.yaml#env.observations.policy'), got {ref!r}")
    file, key = ref.split("#", 1)
    part: Any = load_yaml(path.parent / file)
    for i, name in enumerate(key.split(".")):
        if not isinstance(part, dict) or name not in part:
            where = ".".join(key.split(".")[: i + 1])
            raise ConfigError(f"{path}: {COPY_KEY} '{ref}': no key '{where}' in {file}"
                              + suggest(name, part.keys() if isinstance(part, dict) else []))
        part = part[name]
    return part


def apply_overrides(data: dict, overrides: typing.Sequence[str]) -> dict:
    """Apply overrides to a nested mapping in place, in order: ``a.b.c=value`` (the value parsed as
    YAML) sets one key; a path to a YAML file (laid out as a task file, ``base:`` allowed) merges
    the whole file, so a set of settings that belong together (a recipe, e.g.
    ``cfg/recipes/bimanual_lift.yaml``) travels as one argument."""
    for item in overrides:
        if "=" not in item and item.endswith((".yaml", ".yml")):
            data.update(deep_merge(data, load_yaml(item)))
            continue
        if "=" not in item:
            raise ConfigError(f"override '{item}' must have the form key.path=value or be a path to a YAML file")
        key, raw = item.split("=", 1)
        try:
            value = yaml.safe_load(raw)
        except yaml.YAMLError:
            value = raw
        node = data
        parts = key.strip().split(".")
        for i, part in enumerate(parts[:-1]):
            child = node.get(part) if isinstance(node, dict) else None
            if not isinstance(child, dict):
                where = ".".join(parts[: i + 1])
                valid = node.keys() if isinstance(node, dict) else []
                raise ConfigError(f"unknown config key '{where}' in override '{item}'" + suggest(part, valid))
            node = child
        # A new key is kept: validation against the schema reports it if it is unknown.
        node[parts[-1]] = value
    return data


# --------------------------------------------------------------------------------------
# Callables named in YAML
# --------------------------------------------------------------------------------------

#: Modules searched, in order, for a bare function or class name in a config.
SEARCH_MODULES: list[str] = ["contact_explicit.mdp"]


def resolve_callable(name: str | Callable, where: str) -> Callable:
    """Turn ``"module.path:attr"`` or a bare name from :data:`SEARCH_MODULES` into the object."""
    if callable(name):
        return name
    if not isinstance(name, str):
        raise ConfigError(f"{where}: expected a function or class name, got {type(name).__name__} {name!r}")
    if ":" in name:
        module_name, attr = name.split(":", 1)
        try:
            module = importlib.import_module(module_name)
        except ImportError as err:
            raise ConfigError(f"{where}: cannot import module '{module_name}' for '{name}': {err}") from None
        obj = module
        for part in attr.split("."):
            if not hasattr(obj, part):
                raise ConfigError(f"{where}: '{module_name}' has no attribute '{attr}'")
            obj = getattr(obj, part)
        return obj
    candidates: list[str] = []
    for module_name in SEARCH_MODULES:
        module = importlib.import_module(module_name)
        if hasattr(module, name):
            return getattr(module, name)
        candidates += [n for n in dir(module) if not n.startswith("_")]
    raise ConfigError(f"{where}: unknown term function or class '{name}'" + suggest(name, candidates)
                      + " (or give 'package.module:name')")


def callable_name(obj: Any) -> str:
    """Inverse of :func:`resolve_callable`: ``module:qualname``."""
    return f"{obj.__module__}:{obj.__qualname__}"


# --------------------------------------------------------------------------------------
# Dataclasses from mappings
# --------------------------------------------------------------------------------------


def _type_name(tp: Any) -> str:
    if isinstance(tp, type):
        return tp.__name__
    return str(tp).replace("typing.", "")


def _convert(value: Any, tp: Any, where: str) -> Any:
    origin = get_origin(tp)
    if tp is Any:
        return value
    if origin in (typing.Union, types.UnionType):
        args = get_args(tp)
        if value is None and type(None) in args:
            return None
        errors = []
        for arg in args:
            if arg is type(None):
                continue
            try:
                return _convert(value, arg, where)
            except ConfigError as err:
                errors.append(str(err))
        if len(errors) == 1:   # Optional[X]: X's own message (e.g. a Literal's valid values), plus None
            raise ConfigError(f"{errors[0]} (or null)")
        raise ConfigError(f"{where}: expected {_type_name(tp)}, got {type(value).__name__} {value!r}")
    if origin is typing.Literal:
        if value not in get_args(tp):
            raise ConfigError(f"{where}: invalid value {value!r}; valid: {', '.join(map(repr, get_args(tp)))}")
        return value
    if dataclasses.is_dataclass(tp):
        if isinstance(value, tp):
            return value
        if not isinstance(value, dict):
            raise ConfigError(f"{where}: expected a mapping for {tp.__name__}, got {type(value).__name__} {value!r}")
        return from_dict(tp, value, where)
    if origin in (list, tuple) or tp in (list, tuple):
        if not isinstance(value, (list, tuple)):
            raise ConfigError(f"{where}: expected a list, got {type(value).__name__} {value!r}")
        args = get_args(tp)
        if origin is tuple and args and args[-1] is not Ellipsis:
            if len(args) != len(value):
                raise ConfigError(f"{where}: expected {len(args)} values, got {len(value)}: {value!r}")
            return tuple(_convert(v, a, f"{where}[{i}]") for i, (v, a) in enumerate(zip(value, args)))
        item_tp = args[0] if args else Any
        items = [_convert(v, item_tp, f"{where}[{i}]") for i, v in enumerate(value)]
        return tuple(items) if origin is tuple else items
    if origin is dict or tp is dict:
        if not isinstance(value, dict):
            raise ConfigError(f"{where}: expected a mapping, got {type(value).__name__} {value!r}")
        args = get_args(tp)
        val_tp = args[1] if args else Any
        # In a mapping of configs (terms, groups, objects) a null entry removes that entry, so a
        # child YAML or an override (env.rewards.feet_air_time=null) can drop what a base defined.
        drop_none = dataclasses.is_dataclass(val_tp)
        return {k: _convert(v, val_tp, f"{where}.{k}") for k, v in value.items() if not (drop_none and v is None)}
    if origin is collections_abc_callable or tp is Callable:
        return resolve_callable(value, where)
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"{where}: expected a number, got {type(value).__name__} {value!r}")
        return float(value)
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{where}: expected an integer, got {type(value).__name__} {value!r}")
        return value
    if tp is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"{where}: expected true or false, got {type(value).__name__} {value!r}")
        return value
    if tp is str:
        if not isinstance(value, str):
            raise ConfigError(f"{where}: expected a string, got {type(value).__name__} {value!r}")
        return value
    if isinstance(tp, type):
        if not isinstance(value, tp):
            raise ConfigError(f"{where}: expected {tp.__name__}, got {type(value).__name__} {value!r}")
        return value
    return value


collections_abc_callable = typing.get_origin(typing.Callable[[], None])


def from_dict(cls: type, data: dict, where: str = "cfg") -> Any:
    """Build dataclass ``cls`` from ``data``; unknown keys and wrong types raise :class:`ConfigError`."""
    if not isinstance(data, dict):
        raise ConfigError(f"{where}: expected a mapping for {cls.__name__}, got {type(data).__name__} {data!r}")
    hints = get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls) if f.init}
    for key in data:
        if key not in fields:
            raise ConfigError(f"unknown config key '{where}.{key}'" + suggest(key, fields))
    kwargs = {}
    for name, field in fields.items():
        if name in data:
            kwargs[name] = _convert(data[name], hints[name], f"{where}.{name}")
        elif field.default is dataclasses.MISSING and field.default_factory is dataclasses.MISSING:
            raise ConfigError(f"{where}: missing required key '{name}' of {cls.__name__}")
    try:
        return cls(**kwargs)
    except (ValueError, TypeError) as err:
        if isinstance(err, ConfigError):
            raise
        raise ConfigError(f"{where}: {err}") from None


def to_dict(obj: Any) -> Any:
    """Plain-data form of a config (callables as ``module:qualname``), for saving with a run."""
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return {f.name: to_dict(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, dict):
        return {k: to_dict(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_dict(v) for v in obj]
    if inspect.isfunction(obj) or inspect.isclass(obj):
        return callable_name(obj)
    return obj


#: Stands for a key that one of two configs compared by :func:`config_changes` lacks.
MISSING = "(absent)"


def config_changes(old: Any, new: Any, prefix: str = "") -> list[tuple[str, Any, Any]]:
    """``(dotted key, old value, new value)`` for every leaf where two plain-data configs (as
    :func:`to_dict` makes them) differ; a key present on one side only has ``MISSING`` on the other,
    unless its value there is an empty mapping, which sets nothing (a field added since, e.g.)."""
    if (old is MISSING and new == {}) or (new is MISSING and old == {}):
        return []
    if isinstance(old, dict) and isinstance(new, dict):
        out = []
        for key in [*old, *(k for k in new if k not in old)]:
            out += config_changes(old.get(key, MISSING), new.get(key, MISSING), f"{prefix}{key}.")
        return out
    same = old == new or (isinstance(old, (list, tuple)) and isinstance(new, (list, tuple)) and list(old) == list(new))
    return [] if same else [(prefix[:-1], old, new)]


def check_params(func: Callable, params: dict, where: str, skip: int) -> None:
    """Fail early when ``params`` names an argument ``func`` does not take, or omits one it needs.

    ``skip`` is the number of leading positional arguments the manager supplies (env, mask...).
    """
    target = func.__init__ if inspect.isclass(func) else func
    sig = inspect.signature(target)
    args = list(sig.parameters.values())[skip + (1 if inspect.isclass(func) else 0):]
    if any(p.kind is p.VAR_KEYWORD for p in args):
        return
    names = [p.name for p in args if p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY)]
    for key in params:
        if key not in names:
            raise ConfigError(f"unknown parameter '{where}.params.{key}' of {func.__qualname__}" + suggest(key, names))
    for p in args:
        if p.default is p.empty and p.name not in params and p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY):
            raise ConfigError(f"{where}: missing parameter '{p.name}' of {func.__qualname__}")
