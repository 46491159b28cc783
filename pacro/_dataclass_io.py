"""Frozen dataclasses from JSON-like dicts (``asdict`` output, or a sweep record's flat columns).

Nested dataclasses, optional fields, tuples (also as the JSON text a sweep record stores them
as) and NaN written as ``null`` are read back; an unknown or missing field is a
:class:`~pacro.exceptions.ParameterError` naming it.
"""

from __future__ import annotations

import dataclasses
import json
import math
import types
import typing
from typing import Any, TypeVar

from .exceptions import ParameterError

T = TypeVar("T")


def from_dict(cls: type[T], data: Any, path: str = "") -> T:
    """An instance of the dataclass ``cls`` from ``data`` (validated by its ``__post_init__``).

    Args:
        cls: A dataclass type.
        data: A dict of its fields (or its JSON text); missing fields take their defaults.
        path: Dotted prefix of the field names, for error messages.

    Raises:
        ParameterError: ``data`` is not a dict, has an unknown field, lacks a required one,
            or a value is invalid.
    """
    if isinstance(data, str):
        data = json.loads(data)
    if not isinstance(data, dict):
        raise ParameterError(path.rstrip(".") or cls.__name__, data, f"a {cls.__name__} (dict)")
    hints = typing.get_type_hints(cls)
    names = {f.name for f in dataclasses.fields(cls) if f.init}
    unknown = sorted(set(data) - names)
    if unknown:
        raise ParameterError(path + unknown[0], data[unknown[0]],
                             f"one of the fields of {cls.__name__}: {', '.join(sorted(names))}")
    kwargs = {name: _convert(hints[name], value, f"{path}{name}")
              for name, value in data.items()}  # fmt: skip
    try:
        return cls(**kwargs)
    except TypeError as e:  # a required field is missing
        raise ParameterError(path.rstrip(".") or cls.__name__, sorted(data),
                             f"all fields of {cls.__name__} ({e})") from e


def _convert(tp: Any, value: Any, path: str) -> Any:
    origin, args = typing.get_origin(tp), typing.get_args(tp)
    if origin in (typing.Union, types.UnionType):
        if value is None and type(None) in args:
            return None
        (inner,) = [a for a in args if a is not type(None)] or [Any]
        return _convert(inner, value, path)
    if dataclasses.is_dataclass(tp):
        return from_dict(tp, value, path + ".")
    if origin is tuple:
        if isinstance(value, str):
            value = json.loads(value)
        if not isinstance(value, list | tuple):
            raise ParameterError(path, value, "a list")
        item = args[0] if args else Any
        return tuple(_convert(item, v, f"{path}[{i}]") for i, v in enumerate(value))
    if tp is float:
        if value is None:  # NaN and inf are written as null
            return math.nan
        if isinstance(value, int | float) and not isinstance(value, bool):
            return float(value)
    if tp is int and isinstance(value, float) and value.is_integer():
        return int(value)
    return value


def unflatten(flat: dict, prefix: str) -> dict:
    """The nested dict under ``prefix`` of a dict whose keys are joined with dots."""
    tree: dict = {}
    for key, value in flat.items():
        if not key.startswith(prefix):
            continue
        node = tree
        *parents, leaf = key[len(prefix):].split(".")
        for part in parents:
            node = node.setdefault(part, {})
        node[leaf] = value
    return tree
