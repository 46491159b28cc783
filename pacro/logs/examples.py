"""The lab's real WAM logs, shipped with pacro: worked examples that need no download.

``hold``: 40 s of the real arm balancing the pendulum (``stabilization/``); ``eight``: 65 s
of it tracking the figure eight, looped (``tracking/``), with its reference. The files are the
lab's, unchanged (``Flo-Wo/IP2-Pendulum-Acrobatics``, commit 79525aff, CC BY 4.0; see
``lab_wam_data/README.md`` beside this module). Anywhere a log is read on the command line,
``example:hold`` and ``example:eight`` name them (and ``example:eight`` its reference where a
reference is read).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from .._registry import lookup

DATA = Path(__file__).parent / "lab_wam_data"
PREFIX = "example:"


@dataclass(frozen=True)
class Example:
    """A shipped log.

    Attributes:
        log: The log (``lab-wam`` format).
        reference: Its reference of tip offsets (``lab-wam`` format), ``None`` for a hold.
        observed: The lab's observer's estimates along it.
        plan: The lab's offline plan's torques (tracking only), ``None`` otherwise.
    """

    log: Path
    reference: Path | None
    observed: Path
    plan: Path | None = None


EXAMPLES: dict[str, Example] = {
    "hold": Example(DATA / "stabilization" / "achieved_trajectory_vid1.npz", None,
                    DATA / "stabilization" / "observed_trajectory_vid1.npz"),
    "eight": Example(DATA / "tracking" / "achieved_trajectory_looped.npz",
                     DATA / "tracking" / "eight_trajectories.npz",
                     DATA / "tracking" / "observed_trajectory_looped.npz",
                     DATA / "tracking" / "solver_results.npy"),
}  # fmt: skip
"""The shipped logs by name."""


def example(name: str) -> Example:
    """The shipped log ``name`` (``hold`` or ``eight``).

    Raises:
        UnknownNameError: No such example (lists them).
    """
    return lookup(EXAMPLES, "example log", name)


def log_path(text: str | Path) -> Path:
    """``text`` as a path, with ``example:NAME`` standing for a shipped log."""
    text = str(text)
    if text.startswith(PREFIX):
        return example(text[len(PREFIX):]).log
    return Path(text)


def reference_path(text: str | Path) -> Path:
    """``text`` as a path, with ``example:NAME`` standing for a shipped log's reference.

    Raises:
        UnknownNameError: No such example, or one without a reference (a hold).
    """
    text = str(text)
    if not text.startswith(PREFIX):
        return Path(text)
    name = text[len(PREFIX):]
    with_reference = {k: v for k, v in EXAMPLES.items() if v.reference is not None}
    return lookup(with_reference, "example reference", name).reference
