"""Task registry: every ``cfg/tasks/*.yaml`` with a ``name:`` is a task.

A new task is a YAML file (often ``base: other.yaml`` plus changes) whose terms name functions
from :mod:`contact_explicit.mdp` or the user's own ``package.module:function``.
"""

from __future__ import annotations

import copy
from pathlib import Path

import yaml

from contact_explicit.tasks.task_cfg import TaskCfg
from contact_explicit.utils.config import ConfigError, apply_overrides, from_dict, load_yaml, suggest

#: Folder of the bundled task files.
TASK_DIR = Path(__file__).resolve().parents[2] / "cfg" / "tasks"


def _scan(task_dir: Path = TASK_DIR) -> dict[str, Path]:
    tasks = {}
    for path in sorted(task_dir.glob("*.yaml")):
        head = yaml.safe_load(path.read_text()) or {}
        name = head.get("name")
        if name:
            if name in tasks:
                raise ConfigError(f"task '{name}' is defined twice: {tasks[name]} and {path}")
            tasks[name] = path
    return tasks


def list_tasks() -> dict[str, str]:
    """Task name -> description."""
    return {name: (load_yaml(p).get("description") or "") for name, p in _scan().items()}


def task_path(name: str) -> Path:
    """YAML file of a task name (or a path to a task YAML file)."""
    if name.endswith((".yaml", ".yml")) and Path(name).is_file():
        return Path(name)
    tasks = _scan()
    if name not in tasks:
        raise ConfigError(f"unknown task '{name}'{suggest(name, tasks)}")
    return tasks[name]


def load_task_dict(name: str, overrides: list[str] | tuple[str, ...] = (), env: dict | None = None,
                   agent: dict | None = None) -> dict:
    """The raw merged mapping of a task with overrides applied (not validated); ``env`` and
    ``agent``, when given, replace the task's whole section of that name before the overrides apply."""
    data = load_yaml(task_path(name))
    for section, replacement in (("env", env), ("agent", agent)):
        if replacement is not None:
            data[section] = copy.deepcopy(replacement)
    return apply_overrides(data, list(overrides))


def load_task(name: str, overrides: list[str] | tuple[str, ...] = (), env: dict | None = None,
              agent: dict | None = None) -> TaskCfg:
    """Validated :class:`TaskCfg` of a task, with ``key.path=value`` overrides applied; ``env`` and
    ``agent`` (e.g. the config a checkpoint was trained with) replace the task's sections first."""
    data = load_task_dict(name, overrides, env=env, agent=agent)
    return from_dict(TaskCfg, data, where="task")
