"""Executors: run specs somewhere and hand back one record per spec, whatever happens to a run.

Both executors have one method, ``map(fn, specs)``, an iterator of ``(spec, record)`` pairs in
completion order. ``fn`` turns a spec into a record (:func:`~pacro.experiments.record.execute`)
and must be importable by the worker (a module-level function). A run that raises is recorded
by ``fn`` itself; a worker process that dies (Crocoddyl can segfault) becomes a ``failed``
record here, and the sweep goes on.
"""

from __future__ import annotations

import contextlib
import multiprocessing as mp
import os
import sys
from collections import deque
from collections.abc import Callable, Iterable, Iterator
from multiprocessing.connection import Connection, wait
from typing import Protocol

from ..exceptions import ParameterError, SchedulerError
from .grid import RunSpec
from .record import failed_record

RunFn = Callable[[RunSpec], dict]


class Executor(Protocol):
    """Where the runs of a sweep execute."""

    workers: int

    def map(self, fn: RunFn, specs: Iterable[RunSpec]) -> Iterator[tuple[RunSpec, dict]]:
        """Run every spec; yield ``(spec, record)`` as each finishes."""
        ...


def available_cores() -> list[int]:
    """The cores this process may run on."""
    return sorted(os.sched_getaffinity(0))


@contextlib.contextmanager
def _main_not_rerun() -> Iterator[None]:
    """Start processes without re-running the caller's main script in them.

    multiprocessing re-executes ``__main__`` (for ``pacro``, the console script importing the
    CLI) in every new process. That costs an import per run and, worse, runs whatever source
    is on disk now, not what the sweep started with. Runs only need pacro's modules.
    """
    main = sys.modules.get("__main__")
    saved = getattr(main, "__file__", None)
    if saved is not None:
        del main.__file__
    try:
        yield
    finally:
        if saved is not None:
            main.__file__ = saved


def _child(fn: RunFn, spec: RunSpec, conn: Connection, core: int | None) -> None:
    # One run per process: a crash takes down only this run, and timings are single-core.
    if core is not None:
        os.sched_setaffinity(0, {core})
    try:
        record = fn(spec)
    except Exception as e:  # fn should not raise; if it does, the run still gets a record
        record = failed_record(spec, f"{type(e).__name__}: {e}")
    conn.send(record)
    conn.close()


class LocalExecutor:
    """A pool of local processes, one fresh process per run, each pinned to its own core.

    Processes fork from a server that has already imported pacro and computed the records'
    provenance (:mod:`._preload`: no per-run import or provenance cost), and never from the
    caller, which may hold threads (OpenMP, Dask, progress bars).

    Args:
        workers: Runs at a time (default: the number of cores available).
        pin: Pin each run to one core, so solver timings are single-core figures (the
            last cores first: ``workers=1`` on a 2-core machine times every run on a core
            nothing else is pinned to).
    """

    def __init__(self, workers: int | None = None, pin: bool = True) -> None:
        cores = available_cores()
        self.workers = len(cores) if workers is None else workers
        if not (isinstance(self.workers, int) and self.workers >= 1):
            raise ParameterError("workers", workers, "an integer >= 1")
        self.pin = pin
        self._cores = cores

    def map(self, fn: RunFn, specs: Iterable[RunSpec]) -> Iterator[tuple[RunSpec, dict]]:
        """Run every spec in its own process; yield ``(spec, record)`` as each finishes."""
        ctx = mp.get_context("forkserver")
        ctx.set_forkserver_preload(["pacro.experiments._preload"])
        queue = deque(specs)
        free = list(range(self.workers))
        running: dict[Connection, tuple[mp.process.BaseProcess, RunSpec, int]] = {}
        try:
            while queue or running:
                while queue and free:
                    slot, spec = free.pop(0), queue.popleft()
                    # Last cores first: with fewer workers than cores, core 0 keeps the OS,
                    # this process and the shell, whose wake-ups would delay a pinned solve.
                    core = self._cores[-1 - slot % len(self._cores)] if self.pin else None
                    reader, writer = ctx.Pipe(duplex=False)
                    proc = ctx.Process(target=_child, args=(fn, spec, writer, core),
                                       name=f"pacro-run-{spec.key}", daemon=True)  # fmt: skip
                    with _main_not_rerun():
                        proc.start()
                    writer.close()  # the child holds the only write end: EOF when it dies
                    running[reader] = (proc, spec, slot)
                for reader in wait(list(running)):
                    proc, spec, slot = running.pop(reader)
                    try:
                        record = reader.recv()
                    except (EOFError, OSError):
                        record = None
                    reader.close()
                    proc.join()
                    if record is None:
                        record = failed_record(
                            spec, f"worker process died (exit code {proc.exitcode})"
                        )
                    free.append(slot)
                    yield spec, record
        finally:  # interrupted: stop the runs in flight; they leave no record
            for proc, _, _ in running.values():
                proc.kill()
            for proc, _, _ in running.values():
                proc.join()


class DaskExecutor:
    """Runs on a Dask cluster (``pacro[cluster]``): the same specs, on any number of machines.

    Args:
        address: Scheduler address, e.g. ``tcp://host:8786``.
        timeout: Seconds to wait for the scheduler before giving up.

    Raises:
        SchedulerError: distributed is not installed or the scheduler does not answer.
    """

    def __init__(self, address: str, timeout: float = 10.0) -> None:
        try:
            from distributed import Client
        except ImportError as e:
            raise SchedulerError(address, "dask.distributed is not installed; "
                                 "pip install 'pacro[cluster]'") from e  # fmt: skip
        try:
            self._client = Client(address, timeout=timeout, set_as_default=False)
        except (OSError, TimeoutError, ValueError) as e:
            raise SchedulerError(address, f"cannot connect ({e})") from e
        self.address = address
        self.workers = max(1, sum(self._client.nthreads().values()))

    def close(self) -> None:
        """Disconnect from the scheduler (the cluster keeps running)."""
        self._client.close()

    def map(self, fn: RunFn, specs: Iterable[RunSpec]) -> Iterator[tuple[RunSpec, dict]]:
        """Submit every spec; yield ``(spec, record)`` as each finishes."""
        from distributed import as_completed

        futures = {}
        for spec in specs:
            future = self._client.submit(fn, spec, key=f"pacro-run-{spec.key}", pure=False)
            futures[future] = spec
        try:
            for future in as_completed(list(futures), loop=self._client.loop):
                spec = futures.pop(future)
                try:
                    record = future.result()
                except Exception as e:  # KilledWorker: the run took its workers down
                    record = failed_record(spec, f"worker died ({type(e).__name__}: {e})")
                yield spec, record
        finally:
            if futures:
                self._client.cancel(list(futures))
