"""Registries: pacro's extension points are dicts of name -> implementation; one lookup."""

from __future__ import annotations

from collections.abc import Mapping
from typing import TypeVar

from .exceptions import UnknownNameError

T = TypeVar("T")


def lookup(registry: Mapping[str, T], what: str, name: str) -> T:
    """The entry ``name`` of ``registry``.

    Raises:
        UnknownNameError: No such entry; the message names ``what`` and lists the entries.
    """
    if name not in registry:
        raise UnknownNameError(what, name, tuple(registry))
    return registry[name]
