"""The result store of a sweep folder: one JSON record per run, tables rebuilt from them."""

from __future__ import annotations

import json
import os
import shlex
from collections.abc import Iterable
from pathlib import Path

import pandas as pd

from .._io import check_writable_dir, write_atomic
from ..exceptions import OutputError
from .grid import _LATER_FIELDS, RunSpec

RECORDS = "records"
RESULTS_CSV = "results.csv"
RESULTS_PARQUET = "results.parquet"
COMMANDS = "commands.txt"
SWEEP_LOG = "sweeps.jsonl"

FIRST_COLUMNS: tuple[str, ...] = (
    "task", "label", "configuration", "controller", "strategy", "preset", "direction",
    "distance", "orientation", "plane", "radius", "revolutions", "height", "horizon", "factor",
    "beta", "duration", "status", "fell", "reason", "error", "position_error_m",
    "angle_error_deg", "solver_time_s", "solves", "solve_time_median_s", "solve_time_p95_s",
    "solve_time_max_s", "iterations_mean", "deadline_s", "deadline_misses", "real_time_factor",
    "preplan_time_s", "wall_time_s", "host_probe_ms", "key",
)  # fmt: skip
"""The columns every sweep table starts with, in this order (the rest follow sorted)."""


def _repository_root(folder: Path) -> Path | None:
    """The nearest folder above ``folder`` that is a git work tree, if any."""
    for parent in (folder, *folder.parents):
        if (parent / ".git").exists():
            return parent
    return None


def portable_command(command: str, folder: str | Path) -> str:
    """``command`` with its absolute paths inside ``folder``'s repository made relative."""
    root = _repository_root(Path(folder).resolve())
    if root is None:
        return command
    words = []
    for word in shlex.split(command):
        path = Path(word)
        if path.is_absolute() and path.resolve().is_relative_to(root):
            word = str(path.resolve().relative_to(root)) or "."
        words.append(word)
    return shlex.join(words)


class ResultStore:
    """A sweep folder: ``records/KEY.json`` per run (written atomically), tables beside them.

    Args:
        root: The folder; created on first write.
    """

    def __init__(self, root: str | os.PathLike) -> None:
        self.root = Path(root)

    @property
    def records_dir(self) -> Path:
        """Where the per-run records live."""
        return self.root / RECORDS

    def check_writable(self) -> None:
        """Create the folder and prove it is writable, before any long work starts.

        Raises:
            OutputError: The folder cannot be created or written.
        """
        check_writable_dir(self.root)
        self.records_dir.mkdir(parents=True, exist_ok=True)

    def path(self, spec: RunSpec) -> Path:
        """The record file of a run."""
        return self.records_dir / f"{spec.key}.json"

    def has(self, spec: RunSpec) -> bool:
        """Whether a run has a record."""
        return self.path(spec).is_file()

    def status(self, spec: RunSpec) -> str | None:
        """The recorded status of a run (``None``: no record)."""
        try:
            return json.loads(self.path(spec).read_text())["status"]
        except (OSError, ValueError, KeyError):
            return None

    def fingerprints(self) -> dict[str, int]:
        """Code fingerprints of the records, with how many records each.

        ``"unknown"``: records made before records carried their code version.
        """
        counts: dict[str, int] = {}
        for f in sorted(self.records_dir.glob("*.json")) if self.records_dir.is_dir() else ():
            try:
                record = json.loads(f.read_text())
            except (OSError, ValueError):
                continue
            key = record.get("provenance.fingerprint") or "unknown"
            counts[key] = counts.get(key, 0) + 1
        return counts

    def pending(self, specs: Iterable[RunSpec], retry_failed: bool = False) -> list[RunSpec]:
        """The runs still to do: no record yet (or a failed one, with ``retry_failed``)."""
        out = []
        for spec in specs:
            status = self.status(spec)
            if status is None or (retry_failed and status == "failed"):
                out.append(spec)
        return out

    def write(self, record: dict) -> Path:
        """Store one record atomically (an interrupted write leaves no partial record)."""
        path = self.records_dir / f"{record['key']}.json"
        write_atomic(path, json.dumps(record, indent=1, sort_keys=True) + "\n")
        return path

    def add_command(self, command: str) -> None:
        """Remember a command that wrote into this folder (once)."""
        path = self.root / COMMANDS
        lines = path.read_text().splitlines() if path.is_file() else []
        if command not in lines:
            write_atomic(path, "\n".join([*lines, command]) + "\n")

    def log_sweep(self, entry: dict) -> None:
        """Append one sweep invocation (command, runs, workers, wall time) to ``sweeps.jsonl``."""
        path = self.root / SWEEP_LOG
        old = path.read_text() if path.is_file() else ""
        write_atomic(path, old + json.dumps(entry, sort_keys=True) + "\n")

    def sweep_log(self) -> list[dict]:
        """The logged sweep invocations, oldest first."""
        path = self.root / SWEEP_LOG
        if not path.is_file():
            return []
        return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]

    def commands(self) -> list[str]:
        """The commands that wrote into this folder, oldest first, as a page shows them.

        An absolute path inside the repository that holds the folder is written relative
        to the repository's root, so a committed page names no machine's folders (a command
        given once with an absolute and once with a relative path is listed once).
        """
        path = self.root / COMMANDS
        lines = path.read_text().splitlines() if path.is_file() else []
        return list(dict.fromkeys(portable_command(c, self.root) for c in lines))

    def load(self) -> pd.DataFrame:
        """Every record as one table (rows sorted by their settings, so the table is stable).

        Raises:
            OutputError: The folder holds no records, or a record is not JSON.
        """
        files = sorted(self.records_dir.glob("*.json"))
        if not files:
            raise OutputError(str(self.root), f"no run records in {self.records_dir}")
        records = []
        for f in files:
            try:
                records.append(json.loads(f.read_text()))
            except json.JSONDecodeError as e:
                raise OutputError(str(f), f"not a run record ({e.msg}, line {e.lineno}); "
                                  "delete it and rerun the sweep to redo that run") from e
        frame = pd.DataFrame(records)
        # Settings added after a record was made are at their default there.
        filled = {name: (frame[name].where(frame[name].notna(), default)
                         if default is not None else frame[name])
                  if name in frame.columns else
                  ([default] * len(frame) if isinstance(default, tuple) else default)
                  for name, default in _LATER_FIELDS.items()}  # fmt: skip
        frame = frame.assign(**filled)
        # RunSpec.settings (pairs of option name and value) as one JSON text per run: a
        # table column holds one type ("" where a run sets nothing beyond its fields).
        frame["settings"] = [json.dumps(list(map(list, v))) if len(v) else "" for v in
                             frame["settings"]]  # fmt: skip
        if "compute_delay" in frame.columns:  # steps or a mode's name: one type, as text
            frame["compute_delay"] = frame["compute_delay"].astype(str)
        first = [c for c in FIRST_COLUMNS if c in frame.columns]
        frame = frame[first + sorted(c for c in frame.columns if c not in first)]
        order = [c for c in ("task", "controller", "strategy", "preset", "configuration",
                             "horizon", "factor", "beta", "direction", "distance",
                             "orientation", "plane", "radius", "revolutions", "key")
                 if c in frame.columns]  # fmt: skip
        return frame.sort_values(order, na_position="first", kind="stable").reset_index(drop=True)

    def write_tables(self, frame: pd.DataFrame | None = None) -> list[Path]:
        """Write ``results.csv`` and ``results.parquet`` from the records."""
        frame = self.load() if frame is None else frame
        csv, parquet = self.root / RESULTS_CSV, self.root / RESULTS_PARQUET
        write_atomic(csv, frame.to_csv(index=False))
        write_atomic(parquet, frame.to_parquet(index=False))
        return [csv, parquet]
