"""Exception hierarchy of pacro.

Every error the library raises on purpose derives from :class:`PacroError`. Each subclass carries
the data that describe what went wrong (the field, the value, the allowed range or choices), so
that callers can react programmatically and the CLI can print a one-line message.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any


class PacroError(Exception):
    """Root of all pacro errors."""


class InputError(PacroError):
    """Bad user input: a wrong name, a malformed file, a value out of range.

    The CLI maps this family to exit code 2.
    """


class ParameterError(InputError, ValueError):
    """A parameter of a dataclass is invalid.

    Attributes:
        field: Name of the offending field (dotted for nested parameters).
        value: The rejected value.
        allowed: Human-readable description of what is allowed.
    """

    def __init__(self, field: str, value: Any, allowed: str) -> None:
        self.field = field
        self.value = value
        self.allowed = allowed
        super().__init__(f"invalid {field} = {value!r}: must be {allowed}")


class UnknownNameError(InputError, KeyError):
    """A name (mount, configuration, preset, task, ...) is not one of the known choices.

    Attributes:
        kind: What kind of name it is (e.g. ``"mount"``).
        name: The unknown name.
        choices: The valid names.
    """

    def __init__(self, kind: str, name: str, choices: Iterable[str]) -> None:
        self.kind = kind
        self.name = name
        self.choices = tuple(choices)
        super().__init__(f"unknown {kind} {name!r}; valid choices: {', '.join(self.choices)}")

    def __str__(self) -> str:  # KeyError would add quotes around the message
        return self.args[0]


class ModelFileError(InputError):
    """A robot description file is missing, malformed or rejected by its parser.

    Attributes:
        path: The file (or ``"<string>"`` for in-memory text).
        problem: What is wrong with it.
    """

    def __init__(self, path: str, problem: str) -> None:
        self.path = path
        self.problem = problem
        super().__init__(f"{path}: {problem}")


class JointMatchError(InputError):
    """The joints of two robot descriptions cannot be matched.

    Attributes:
        only_first: Joint names found only in the first description.
        only_second: Joint names found only in the second description.
        type_mismatch: Joint names whose types differ, with both types.
        ambiguous: Joints with several equally good candidates, each with its candidates.
    """

    def __init__(
        self,
        only_first: Iterable[str],
        only_second: Iterable[str],
        type_mismatch: Iterable[str] = (),
        ambiguous: Iterable[str] = (),
    ) -> None:
        self.only_first = tuple(only_first)
        self.only_second = tuple(only_second)
        self.type_mismatch = tuple(type_mismatch)
        self.ambiguous = tuple(ambiguous)
        parts = []
        if self.ambiguous:
            parts.append(f"ambiguous: {'; '.join(self.ambiguous)} (give --joint URDF=MJCF)")
        if self.only_first:
            parts.append(f"only in URDF: {', '.join(self.only_first)}")
        if self.only_second:
            parts.append(f"only in MJCF: {', '.join(self.only_second)}")
        if self.type_mismatch:
            parts.append(f"different types: {', '.join(self.type_mismatch)}")
        super().__init__("joints cannot be matched (" + "; ".join(parts) + ")")


class TrajectoryFileError(InputError):
    """A user trajectory file is missing or malformed.

    Attributes:
        path: The file.
        row: The 1-based data row at fault, or ``None`` for file-level problems.
        problem: What is wrong.
    """

    def __init__(self, path: str, problem: str, row: int | None = None) -> None:
        self.path = path
        self.row = row
        self.problem = problem
        where = f"{path}, row {row}" if row is not None else path
        super().__init__(f"{where}: {problem}")


class LogFileError(InputError):
    """A robot log (or its reference) is missing, malformed or has no usable rows.

    Attributes:
        path: The file.
        problem: What is wrong.
    """

    def __init__(self, path: str, problem: str) -> None:
        self.path = path
        self.problem = problem
        super().__init__(f"{path}: {problem}")


class BarrierDomainError(PacroError, ValueError):
    """A strict log barrier was evaluated outside its domain (at or beyond its bound).

    Attributes:
        index: Component index at fault.
        value: The value of the component.
        bound: The bound it reached or crossed.
    """

    def __init__(self, index: int, value: float, bound: float) -> None:
        self.index = index
        self.value = value
        self.bound = bound
        super().__init__(
            f"log barrier evaluated outside its domain: component {index} = {value:.6g} "
            f"is not strictly inside the bound {bound:.6g}; use the relaxed barrier for "
            "infeasible iterates"
        )


class OutputError(InputError):
    """An output or results folder cannot be written, or holds nothing to read.

    Attributes:
        path: The folder or file.
        problem: What is wrong.
    """

    def __init__(self, path: str, problem: str) -> None:
        self.path = path
        self.problem = problem
        super().__init__(f"{path}: {problem}")


class SchedulerError(InputError):
    """A Dask scheduler cannot be reached, or the cluster extra is not installed.

    Attributes:
        address: The scheduler address.
        problem: What went wrong.
    """

    def __init__(self, address: str, problem: str) -> None:
        self.address = address
        self.problem = problem
        super().__init__(f"Dask scheduler {address}: {problem}")


class RunFailedError(PacroError):
    """A run that a benchmark needs raised or lost its process.

    Attributes:
        run: The run's name.
        error: The recorded error.
    """

    def __init__(self, run: str, error: str) -> None:
        self.run = run
        self.error = error
        super().__init__(f"run {run} failed: {error}")


class UnreachableTargetError(InputError):
    """A task asks the tip to go where the arm cannot reach.

    Attributes:
        distance: Largest distance of a target from the first joint [m].
        reach: The arm's reach from its first joint to the pendulum tip [m].
        time: When the task asks for that point [s].
    """

    def __init__(self, distance: float, reach: float, time: float) -> None:
        self.distance = distance
        self.reach = reach
        self.time = time
        super().__init__(
            f"target out of reach: at t = {time:.3f} s the task puts the tip {distance:.3f} m "
            f"from the first joint, and the arm with its pendulum reaches {reach:.3f} m "
            "(20 % beyond that is tried)"
        )


class RenderError(PacroError):
    """Offscreen rendering or video encoding is not available or failed.

    Attributes:
        backend: The OpenGL backend in use (``MUJOCO_GL``).
        problem: What went wrong.
    """

    def __init__(self, backend: str, problem: str) -> None:
        self.backend = backend
        self.problem = problem
        super().__init__(f"cannot render (MUJOCO_GL={backend}): {problem}")


class ViewerBindError(InputError):
    """The web viewer cannot be served on the interface asked for (loopback by default).

    Attributes:
        host: The address the viewer was to listen on.
        problem: What went wrong.
    """

    def __init__(self, host: str, problem: str) -> None:
        self.host = host
        self.problem = problem
        super().__init__(f"web viewer on {host}: {problem}")


class MixedVersionError(InputError):
    """A sweep would add records to a folder whose records another code version made.

    Attributes:
        folder: The sweep folder.
        current: This code's fingerprint.
        others: The folder's other fingerprints, with their record counts.
    """

    def __init__(self, folder: str, current: str, others: dict[str, int]) -> None:
        self.folder = folder
        self.current = current
        self.others = dict(others)
        found = ", ".join(f"{k} ({n} records)" for k, n in sorted(self.others.items()))
        super().__init__(f"{folder} holds records of other code versions ({found}; this code: "
                         f"{current}): use a new folder, or --allow-mixed to add to it anyway")
