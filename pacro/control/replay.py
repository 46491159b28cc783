"""Run again from a record: ``summary.json``, a sweep record, or ``--show-settings`` output.

A record made at this version stores the resolved settings (:class:`RunSettings`), which run as
they are. Records made before the strategies resolved once (they store the request,
``settings.mpc.strategy`` among it) are resolved again by their strategy; a request that used an
option since removed from pacro (an ablation's) is refused, naming it.
"""

from __future__ import annotations

import json
from dataclasses import asdict, fields, replace
from pathlib import Path

from .._dataclass_io import from_dict, unflatten
from ..exceptions import ModelFileError, ParameterError
from ..tasks import CircleTask, FigureEightTask, FileTask, SetpointTask, SpiralTask, Task, task_name
from .run import RunConfig, RunSettings, resolve_run

TASKS: dict[str, type] = {
    "setpoint": SetpointTask, "circle": CircleTask, "spiral": SpiralTask,
    "figureeight": FigureEightTask, "figure-eight": FigureEightTask, "file": FileTask,
}  # fmt: skip
"""Task classes by the name a summary (``task``) or a sweep record stores."""

# Request fields that left the library (ablation options) and the values that meant "off".
_REMOVED = {"deadline_guard": (False,), "feedback_scaling": (None, False),
            "warm_start": (None, "shift"), "problem.torque_rate": (0.0,)}  # fmt: skip


def task_from(name: str, settings: dict) -> Task:
    """The task a summary names (``task``, ``task_settings``)."""
    if name not in TASKS:
        raise ParameterError("task", name, f"one of {', '.join(TASKS)}")
    return from_dict(TASKS[name], settings, "task_settings.")


def _legacy(settings: dict) -> RunConfig:
    """The request an older record stored, with removed options checked off."""
    mpc = dict(settings.get("mpc") or {})
    problem = dict(mpc.get("problem") or {}) if mpc.get("problem") else None
    for name, off in _REMOVED.items():
        holder, key = (problem, name.split(".")[1]) if name.startswith("problem.") else (mpc, name)
        if holder is None or key not in holder:
            continue
        value = holder.pop(key)
        if not any(value is o or (value == o and not isinstance(value, bool)) for o in off):
            raise ParameterError(f"settings.mpc.{name}", value,
                                 "off: that option was removed from pacro (an ablation's; its "
                                 "data are under benchmarks/results/ablations)")  # fmt: skip
    if problem is not None:
        mpc["problem"] = problem
    return from_dict(RunConfig, {**settings, "mpc": mpc}, "settings.")


def settings_from(summary: dict) -> tuple[Task, RunSettings]:
    """Task and resolved settings of a summary (nested) or a sweep record (flat keys)."""
    if isinstance(summary.get("settings"), dict):
        settings, task_settings = summary["settings"], summary.get("task_settings", {})
    else:
        settings = unflatten(summary, "settings.")
        task_settings = unflatten(summary, "task_settings.")
    if not settings or "task" not in summary:
        raise ParameterError("record", sorted(summary)[:5], "a summary.json, a sweep record "
                             "or --show-settings output (with task and settings)")  # fmt: skip
    name = str(summary["task"])
    task = task_from(name, task_settings)
    if "strategy" in settings:  # resolved: this version's record
        return task, from_dict(RunSettings, settings, "settings.")
    return task, resolve_run(task, _legacy(settings))


def load_settings(path: str | Path) -> tuple[Task, RunSettings]:
    """Task and resolved settings stored in a JSON file (``summary.json``, a sweep record).

    Raises:
        ModelFileError: The file is missing or not JSON.
        ParameterError: It holds no run's settings, or settings this version cannot run.
    """
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except OSError as e:
        raise ModelFileError(str(path), e.strerror or str(e)) from e
    except json.JSONDecodeError as e:
        raise ModelFileError(str(path), f"not JSON ({e})") from e
    if not isinstance(data, dict):
        raise ModelFileError(str(path), "not a JSON object")
    return settings_from(data)


def settings_record(task: Task, settings: RunSettings) -> dict:
    """What ``--show-settings`` prints and :func:`settings_from` reads: task and settings."""
    task_settings = {f.name: getattr(task, f.name) for f in fields(task) if f.name != "kind"}
    return {"task": task_name(task), "task_settings": task_settings,
            "settings": asdict(settings)}  # fmt: skip


def with_fields(settings: RunSettings, **changes) -> RunSettings:
    """``settings`` with run-level fields replaced (``configuration``, ``plant`` ...)."""
    allowed = {f.name for f in fields(RunSettings)} - {"mpc", "preplan", "preplan_problem",
                                                       "strategy", "task_kind"}
    bad = sorted(set(changes) - allowed)
    if bad:
        raise ParameterError(bad[0], changes[bad[0]], f"one of {', '.join(sorted(allowed))}")
    return replace(settings, **changes)
