"""Click types and options whose names and defaults come from pacro's registries.

They are read when shown or used, not when the command line is built: ``pacro --help`` imports
nothing heavy, and a name registered later (a plugin, a test's toy) is offered like the others.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import click


class RegistryChoice(click.Choice):
    """A choice whose names are read from a registry whenever they are needed.

    So a name registered after the command line was built (a plugin, a test's toy) is
    offered, checked and shown in ``--help`` like the others.
    """

    def __init__(self, names: Callable[[], Sequence[str]]) -> None:
        self._names = names
        super().__init__(())

    @property
    def choices(self) -> tuple[str, ...]:  # noqa: D102
        return tuple(self._names())

    @choices.setter
    def choices(self, value) -> None:
        pass  # the registry is the only source


class LazyOption(click.Option):
    """An option whose help and default are computed when shown or used, not at import.

    Pass ``help`` and ``default`` as functions; the command line then imports nothing to
    build itself (``pacro --help`` stays fast) and shows a registry's current names.
    """

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        self._lazy_help = kwargs.pop("help", None)
        self._lazy_default = kwargs.pop("default", None)
        super().__init__(*args, **kwargs)

    @property
    def help(self) -> str | None:  # noqa: D102
        h = self._lazy_help
        return h() if callable(h) else h

    @help.setter
    def help(self, value) -> None:
        pass  # given to __init__

    @property
    def default(self):  # noqa: D102
        d = self._lazy_default
        return d() if callable(d) else d

    @default.setter
    def default(self, value) -> None:
        pass  # given to __init__


def names_of(package: str, registry: str) -> Callable[[], tuple[str, ...]]:
    """A function returning the names of a pacro package's registry (imported when called)."""

    def names() -> tuple[str, ...]:
        import importlib

        return tuple(getattr(importlib.import_module(f"pacro.{package}"), registry))

    return names
