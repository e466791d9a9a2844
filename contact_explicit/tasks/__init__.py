"""Tasks: named YAML configurations under ``cfg/tasks`` and the registry that finds them."""

from contact_explicit.tasks.registry import list_tasks, load_task, task_path
from contact_explicit.tasks.task_cfg import TaskCfg
