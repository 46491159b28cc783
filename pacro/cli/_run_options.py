"""Options of the ``run-*`` commands for the model, the plant, the sensors and disturbances.

None of them is listed here: each is a field of a settings dataclass
(:class:`~pacro.models.ModelOptions`, :class:`~pacro.rig.PlantSettings`,
:class:`~pacro.rig.SensingSettings`, :class:`~pacro.rig.Disturbances`) and its option is
derived from the field (:mod:`pacro._vocabulary`): name, type, default, bounds, choices and
the help from the field's docstring entry.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import click

from .._vocabulary import Setting
from ._choices import RegistryChoice


def run_settings() -> list[Setting]:
    """Every settings field that is an option of the run commands, in ``--help`` order."""
    from ..rig import run_settings as settings

    return settings()


def _click_type(s: Setting):
    m = s.meta
    if m.choices is not None:
        return RegistryChoice(s.choices)
    if m.low is not None or m.high is not None:
        kind = click.IntRange if s.type is int else click.FloatRange
        return kind(min=m.low, max=m.high, min_open=m.low_open, max_open=m.high_open)
    return {float: float, int: int}.get(s.type)


def click_option(s: Setting) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    """The click option of one setting."""
    m = s.meta
    if s.type is bool:
        on, _, off = (m.flag or s.option.replace("_", "-")).partition("/")
        names = [f"--{on}/--{off}" if off else f"--{on}", s.option]
        return click.option(*names, default=s.default, show_default=True, help=s.help)
    names = [f"--{m.flag}" if m.flag else "--" + s.option.replace("_", "-"), s.option]
    if m.multiple:
        return click.option(*names, multiple=True, metavar=m.metavar, help=s.help)
    return click.option(*names, type=_click_type(s), default=s.default, metavar=m.metavar,
                        show_default=s.default is not None, help=s.help)  # fmt: skip


def settings_params() -> list[click.Parameter]:
    """The setup's options (model, plant, sensing, disturbances) as click parameters."""
    return [click_option(s)(lambda **_: None).__click_params__[0] for s in run_settings()]


class RunCommand(click.Command):
    """A ``run-*`` command whose setup options are derived when first needed.

    Deriving them imports the settings dataclasses (and with them MuJoCo and Pinocchio);
    ``pacro --help`` and ``pacro --version`` need none of that. The options stand between
    the task's and the run's own (those from ``--config`` on), as they always did.
    """

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        self._own: list[click.Parameter] = []
        self._all: list[click.Parameter] | None = None
        super().__init__(*args, **kwargs)

    @property
    def params(self) -> list[click.Parameter]:  # noqa: D102
        if self._all is None:
            i = next((k for k, p in enumerate(self._own) if p.name == "configuration"),
                     len(self._own))  # fmt: skip
            self._all = [*self._own[:i], *settings_params(), *self._own[i:]]
        return self._all

    @params.setter
    def params(self, value: list[click.Parameter]) -> None:
        self._own, self._all = list(value), None


def option_fields() -> dict[str, tuple[str, str]]:
    """Each setup option -> (run configuration field, dataclass field)."""
    return {s.option: (s.group, s.field) for s in run_settings()}


def run_extras(o: dict[str, Any]) -> dict[str, Any]:
    """The run configuration's groups from the options (validated by their dataclasses)."""
    from ..rig import build_groups

    values: dict[str, dict[str, Any]] = {}
    for s in run_settings():
        value = o[s.option]
        if s.meta.multiple:
            value = tuple(s.meta.parse(v) for v in value)
        values.setdefault(s.group, {})[s.field] = value
    return build_groups(values)
