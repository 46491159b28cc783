"""One settings vocabulary: a settings dataclass's fields as command-line options and sweep keys.

A settings field is described once, where it is defined: its name, its type (from the
annotation), its default, its help (its entry in the class docstring's ``Attributes:``
section, which holds the unit) and, where the defaults do not fit, a few facts in
:func:`option` metadata (the option's name, bounds, choices, a flag's two names). The command
line (:mod:`pacro.cli._settings_options`) and the sweeps' specs read :func:`settings_of`, so
a new setting is one field and its docstring entry.
"""

from __future__ import annotations

import inspect
import re
import types
import typing
from collections.abc import Callable, Sequence
from dataclasses import MISSING, dataclass, fields

_KEY = "pacro"


@dataclass(frozen=True)
class OptionMeta:
    """What a field's option needs beyond its name, type, default and help.

    Attributes:
        name: The option's name with underscores (``None``: the field's name).
        low: Lowest value allowed on the command line (``None``: no bound).
        high: Highest value allowed.
        low_open: ``low`` itself is not allowed.
        high_open: ``high`` itself is not allowed.
        choices: The allowed names, or a function returning them (read when the command line
            is shown, so a registry's later entries appear).
        metavar: The value's placeholder in ``--help``.
        flag: ``"on/off"`` names of a boolean flag's two options (``None``: ``--name``).
        multiple: The option may be repeated; each value parsed by ``parse``.
        parse: Turns one command-line string into a value (``multiple`` options).
        spec: The field's name in a sweep's run spec (``None``: the option's name).
        cli: The field is an option of the run commands.
    """

    name: str | None = None
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False
    choices: Sequence[str] | Callable[[], Sequence[str]] | None = None
    metavar: str | None = None
    flag: str | None = None
    multiple: bool = False
    parse: Callable[[str], object] | None = None
    spec: str | None = None
    cli: bool = True


def option(**kwargs: object) -> dict:
    """Field metadata: ``field(default=..., metadata=option(...))`` (:class:`OptionMeta`)."""
    return {_KEY: OptionMeta(**kwargs)}


@dataclass(frozen=True)
class Setting:
    """One settings field as the command line and the sweeps see it.

    Attributes:
        group: The run configuration's field that holds the dataclass (``"sensing"``, ...).
        field: The field's name in its dataclass.
        option: The option's name with underscores (``--`` + dashes on the command line).
        type: ``float``, ``int``, ``str`` or ``bool`` (of one value).
        optional: ``None`` is a valid value.
        default: The field's default.
        help: The field's docstring entry.
        meta: The rest (:class:`OptionMeta`).
    """

    group: str
    field: str
    option: str
    type: type
    optional: bool
    default: object
    help: str
    meta: OptionMeta

    @property
    def spec(self) -> str:
        """The field's name in a sweep's run spec."""
        return self.meta.spec or self.option

    def choices(self) -> tuple[str, ...] | None:
        """The allowed names now (``None``: any value of the type)."""
        c = self.meta.choices
        return None if c is None else tuple(c() if callable(c) else c)


def attribute_docs(cls: type) -> dict[str, str]:
    """The entries of a class docstring's ``Attributes:`` section, one line each."""
    doc = inspect.cleandoc(cls.__doc__ or "")
    out: dict[str, str] = {}
    inside, name = False, None
    for line in doc.splitlines():
        if line.strip() == "Attributes:":
            inside = True
            continue
        if not inside:
            continue
        if line and not line.startswith(" "):
            break  # the next section
        m = re.match(r"^    (\w+): (.*)$", line)
        if m:
            name = m.group(1)
            out[name] = m.group(2).strip()
        elif name and line.strip():
            out[name] += " " + line.strip()
    return out


def _scalar(annotation: object) -> tuple[type, bool]:
    """The value type of an annotation and whether ``None`` is allowed."""
    args = typing.get_args(annotation)
    if typing.get_origin(annotation) in (typing.Union, types.UnionType):
        rest = [a for a in args if a is not type(None)]
        return _scalar(rest[0])[0], type(None) in args
    if typing.get_origin(annotation) is tuple:
        return _scalar(args[0])[0], False
    return annotation, False  # type: ignore[return-value]


def settings_of(cls: type, group: str, prefix: str = "") -> list[Setting]:
    """The command-line settings of a dataclass, in field order.

    Args:
        cls: The settings dataclass.
        group: The run configuration's field that holds it.
        prefix: Put before each option's name that :func:`option` does not name.
    """
    hints = typing.get_type_hints(cls)
    docs = attribute_docs(cls)
    out = []
    for f in fields(cls):
        meta = f.metadata.get(_KEY, OptionMeta())
        if not meta.cli:
            continue
        kind, optional = _scalar(hints[f.name])
        if f.default is not MISSING:
            default = f.default
        elif f.default_factory is not MISSING:
            default = f.default_factory()
        else:
            default = None
        out.append(Setting(group, f.name, meta.name or prefix + f.name, kind, optional, default,
                           docs.get(f.name, ""), meta))  # fmt: skip
    return out
