"""What a checkpoint records about the config it was trained under, against a run's config now.

train.py saves the resolved task config (``infos["task_cfg"]``) and a record of the robot
(``infos["robot_cfg"]``) in every checkpoint; play.py and a resumed train.py name the settings in
which they differ from it, and ``play.py --as_trained`` builds its env from the recorded one.
"""

from __future__ import annotations

from typing import Any

from contact_explicit.utils.config import MISSING, ConfigError, config_changes, to_dict


def trained_config(infos: dict, source: Any, section: str = "env") -> dict:
    """A section (``env`` or ``agent``) of the task config recorded in a checkpoint's ``infos``;
    ``source`` names the checkpoint in the error raised when it holds none."""
    trained = infos.get("task_cfg") or {}
    if section not in trained:
        raise ConfigError(f"checkpoint '{source}' holds no training config (it predates configs saved with "
                          "checkpoints); pass its recipes and overrides instead")
    return trained[section]


def read_trained_config(checkpoint: Any, sections: tuple[str, ...] = ("env",)) -> dict:
    """``{section: recorded config}`` for each of ``sections`` of the task config the checkpoint
    file at ``checkpoint`` was trained with (for ``--as_trained``)."""
    from contact_explicit.rl.runner import read_checkpoint_file

    infos = read_checkpoint_file(checkpoint).get("infos") or {}
    return {section: trained_config(infos, checkpoint, section) for section in sections}


def config_differences(infos: dict, task: Any, robot: Any, skip: tuple[str, ...] = ()) -> list[tuple[str, Any, Any]]:
    """``(key, trained, now)`` for each env and robot setting in which ``task`` and the robot
    record of ``robot`` (its :class:`RobotCfg`) differ from a checkpoint's ``infos``: the user's
    overrides, or the task or robot changed since training. Keys starting with one of ``skip``
    are left out; checkpoints that predate either record contribute nothing for it."""
    from contact_explicit.robots.robot_cfg import record_changes

    changes = []
    trained = infos.get("task_cfg")
    if trained and "env" in trained:
        # A key added since the checkpoint, left at None, keeps the behaviour it was trained with
        # (None defaults mean "as before": the robot's integrator, the scene's sizes...).
        changes += [c for c in config_changes(trained["env"], to_dict(task.env), "env.")
                    if not c[0].startswith(skip) and not (c[1] == MISSING and c[2] is None)]
    if infos.get("robot_cfg"):
        changes += record_changes(infos["robot_cfg"], robot)
    return changes


def format_change(key: str, trained: Any, now: Any) -> str:
    """One indented note line for a setting that differs from training."""
    return f"    {key}: trained {trained!r}, now {now!r}"


def change_note(header: str, groups: list[tuple[str | None, list[tuple[str, Any, Any]]]], most: int = 12) -> list[str]:
    """``header``, then up to ``most`` :func:`format_change` lines of ``groups`` in order (each
    group's ``(heading, changes)``, its heading above it when it has one and shows a line), then
    how many were left out."""
    lines, room = [header], most
    for heading, changes in groups:
        shown = changes[:room]
        if shown and heading:
            lines.append(heading)
        lines += [format_change(*c) for c in shown]
        room -= len(shown)
    left = sum(len(changes) for _, changes in groups) - most
    if left > 0:
        lines.append(f"    ... and {left} more")
    return lines
