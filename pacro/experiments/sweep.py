"""A sweep: the pending runs of a grid, executed and stored one record at a time."""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass

from .._provenance import provenance
from ..exceptions import MixedVersionError
from .executors import Executor, RunFn
from .grid import RunSpec
from .record import execute
from .store import ResultStore


@dataclass(frozen=True)
class SweepPlan:
    """What a sweep will do.

    Attributes:
        specs: Every run of the grid.
        pending: The runs without a record (the ones that will execute).
    """

    specs: tuple[RunSpec, ...]
    pending: tuple[RunSpec, ...]

    @property
    def skipped(self) -> int:
        """Runs already recorded by an earlier, interrupted or finished sweep."""
        return len(self.specs) - len(self.pending)


def plan_sweep(specs: Sequence[RunSpec], store: ResultStore, retry_failed: bool = False,
               allow_mixed: bool = False) -> SweepPlan:  # fmt: skip
    """Check the folder is writable and find the runs still to do (resume).

    Args:
        specs: Every run of the grid.
        store: The sweep folder.
        retry_failed: Run again the runs recorded as ``failed``.
        allow_mixed: Add records to a folder whose records another code version made.

    Raises:
        OutputError: The folder cannot be written.
        MixedVersionError: There are runs to do and the folder's records were made by code
            of another fingerprint (``allow_mixed`` not given).
    """
    store.check_writable()
    plan = SweepPlan(tuple(specs), tuple(store.pending(specs, retry_failed)))
    current = provenance()["fingerprint"]
    others = {k: n for k, n in store.fingerprints().items() if k != current}
    if plan.pending and others and not allow_mixed:
        raise MixedVersionError(str(store.root), current, others)
    return plan


def run_sweep(plan: SweepPlan, store: ResultStore, executor: Executor,
              fn: RunFn = execute) -> Iterator[dict]:  # fmt: skip
    """Execute the pending runs; store and yield each record as it arrives.

    A run that raises or kills its worker is stored as ``failed`` and the sweep goes on.
    Interrupting the iteration stops the runs in flight without a record for them.
    """
    for _, record in executor.map(fn, plan.pending):
        store.write(record)
        yield record
