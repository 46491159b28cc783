"""Calibrate the twin's unknowns on the real hold: the candidate whose runs look most like it.

Each candidate (:class:`~pacro.experiments.twin.TwinUnknowns`: frame latency and marker
noise, never measured on the rig) runs the lab's controller and observer on the hold on a few
sampled plants (:func:`~pacro.experiments.twin.calibration_grid`). A candidate whose runs
fall is ranked after every candidate whose runs all balance (the real arm held 40 s); among
equals the score decides: the mean over the figures of |log(twin mean / real)| (for the
J1/J3 correlation, |difference| / 0.15 x log 2, so that the band's edge costs what a factor 2
costs). Only the hold is used: the eight is the held-out judge.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..experiments.twin import TwinUnknowns, calibration_grid
from .statistics import CORRELATION_BAND, RunFigures, compare, log_statistics, run_statistics


@dataclass(frozen=True)
class Candidate:
    """One candidate's result on the hold.

    Attributes:
        unknowns: Its values.
        runs: Runs found.
        failed: Of them, fell or crashed.
        score: Mean |log ratio| over the figures (lower: closer to the real hold).
    """

    unknowns: TwinUnknowns
    runs: int
    failed: int
    score: float


def score(real: RunFigures, twins: list[RunFigures]) -> float:
    """Mean |log(twin mean / real)| over the figures (the correlation by its band)."""
    table = compare(real, twins)
    parts = []
    for row in table.itertuples(index=False):
        if row.figure.startswith("J1/J3"):
            parts.append(abs(row.ratio) / CORRELATION_BAND * math.log(2.0))
        elif row.ratio > 0 and math.isfinite(row.ratio):
            parts.append(abs(math.log(row.ratio)))
    return float(np.mean(parts)) if parts else math.nan


def candidates(root: str | Path, seeds: int = 3) -> list[Candidate]:
    """Every candidate of the calibration grid found in ``root``, best first."""
    root = Path(root)
    real = log_statistics("hold")
    out = []
    for unknowns, specs in calibration_grid(seeds).items():
        figs, failed, runs = [], 0, 0
        for spec in specs:
            record = root / "records" / f"{spec.key}.json"
            if not record.is_file():
                continue
            runs += 1
            failed += json.loads(record.read_text())["status"] != "ok"
            folder = root / "runs" / spec.key
            if (folder / "run.npz").is_file():
                figs.append(run_statistics(folder))
        if runs:
            out.append(Candidate(unknowns, runs, failed, score(real, figs) if figs else math.nan))
    return sorted(out, key=lambda c: (c.failed / c.runs, math.inf if math.isnan(c.score)
                                      else c.score))  # fmt: skip


def best(root: str | Path, seeds: int = 3) -> Candidate | None:
    """The calibrated unknowns (``None`` before any calibration run)."""
    found = candidates(root, seeds)
    return found[0] if found else None
