"""The settings a run's setup is made of, as one vocabulary for the command line and sweeps.

Four groups of a run configuration: the model options (planner and plant alike), the plant's
mismatch, the sensing and the disturbances. Each field is a :class:`pacro._vocabulary.Setting`
(name, type, default, help with its unit), read by ``pacro run-*``'s options and by the
sweeps' run specs; a new setting is one field and its docstring entry.
"""

from __future__ import annotations

from .._vocabulary import Setting, settings_of
from ..models import ModelOptions
from .pushes import Disturbances
from .settings import PlantSettings, SensingSettings

SETTINGS_GROUPS: dict[str, type] = {
    "model": ModelOptions, "plant": PlantSettings, "sensing": SensingSettings,
    "disturbances": Disturbances,
}  # fmt: skip
"""The run configuration's field -> the settings dataclass it holds."""


def run_settings() -> list[Setting]:
    """Every setting of the four groups, in the run commands' ``--help`` order."""
    return [s for group, cls in SETTINGS_GROUPS.items() for s in settings_of(cls, group)]


def build_groups(values: dict[str, dict[str, object]]) -> dict[str, object]:
    """The four settings dataclasses from ``{group: {field: value}}`` (missing: defaults)."""
    return {group: cls(**values.get(group, {})) for group, cls in SETTINGS_GROUPS.items()}
