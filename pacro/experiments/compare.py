"""Two sweeps of the same grid, run by run: falls, crashes, errors, deadline misses, solver time.

A strategy is judged against another on the runs both hold, paired: per controller, the fall
and crash rates with their Wilson intervals, the paired interval of their difference and the
paired median error ratio with its bootstrap interval; then every (controller, configuration,
horizon, factor) cell, never totals alone.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from .._io import write_atomic
from ..exceptions import OutputError
from .outcomes import outcomes
from .rates import interval_text, median_ratio, paired_difference, per_10k, rate_text
from .store import ResultStore

CELL = ["controller", "configuration", "horizon", "factor"]
RUN = [*CELL, "task", "direction", "distance", "orientation", "plane", "radius", "revolutions",
       "height", "beta", "preset", "pmpc_formulation", "joint_noise", "noise_seed",
       "reference", "estimator"]  # fmt: skip
"""What names one run across two sweeps (a column missing from either side is left out)."""


@dataclass(frozen=True)
class Comparison:
    """Sweep A against sweep B on the runs both hold.

    Attributes:
        name_a: Label of A (its strategy, or its folder).
        name_b: Label of B.
        cells: One row per cell: runs, falls of each, runs where only A falls (``a_only``) or
            only B (``b_only``), A's deadline misses (total and runs with any), solver time
            of each [s].
        runs: Runs matched (both sweeps hold them).
        unmatched: Runs only one of the two holds.
        probe_ms: Median host probe of A's runs, and of those with deadline misses [ms]
            (:func:`~pacro.experiments.probe.host_probe_ms`; NaN where no record has one).
        summary: One row per controller: paired runs, falls and crashes of each, their
            paired differences A - B with 95 % intervals (``(estimate, low, high)``), runs
            both balanced and the median over them of A's position error over B's, with its
            bootstrap 95 % interval.
    """

    name_a: str
    name_b: str
    cells: pd.DataFrame
    runs: int
    unmatched: int
    probe_ms: tuple[float, float] = (float("nan"), float("nan"))
    summary: pd.DataFrame = field(default_factory=pd.DataFrame)

    @property
    def worse_cells(self) -> pd.DataFrame:
        """Cells where A falls more often than B."""
        return self.cells[self.cells["falls_a"] > self.cells["falls_b"]]

    @property
    def solver_ratio(self) -> float:
        """B's total solver time over A's."""
        return float(self.cells["solver_b_s"].sum() / self.cells["solver_a_s"].sum())


def _one(frame: pd.DataFrame, column: str) -> str | None:
    values = frame[column].dropna().unique() if column in frame else []
    return str(values[0]) if len(values) == 1 else None


def _labels(a: pd.DataFrame, b: pd.DataFrame, folder_a: Path, folder_b: Path
            ) -> tuple[str, str]:  # fmt: skip
    """Names for A and B that tell them apart.

    Their strategies, else their folders' names, else their code versions (two sweeps of one
    strategy at two commits), else ``A`` and ``B``.
    """
    for x, y in ((_one(a, "strategy"), _one(b, "strategy")), (folder_a.name, folder_b.name),
                 (_one(a, "provenance.git_commit"), _one(b, "provenance.git_commit"))):
        if x and y and x != y:
            return (x[:8], y[:8]) if len(x) == 40 and len(y) == 40 else (x, y)
    return "A", "B"


def compare(folder_a: str | Path, folder_b: str | Path) -> Comparison:
    """Match the runs of two sweep folders by their settings (all but the strategy).

    Raises:
        OutputError: A folder holds no records, or the two share no run.
    """
    a, b = ResultStore(folder_a).load(), ResultStore(folder_b).load()
    try:
        return compare_frames(a, b, *_labels(a, b, Path(folder_a), Path(folder_b)))
    except ValueError as e:
        raise OutputError(str(folder_b), f"no run in common with {folder_a}") from e


def compare_frames(a: pd.DataFrame, b: pd.DataFrame, name_a: str, name_b: str) -> Comparison:
    """Match the runs of two record tables by their settings (all but the strategy).

    Raises:
        ValueError: The two share no run, or the names are one (the tables would mix them).
    """
    if name_a == name_b:
        raise ValueError(f"one name for both sides: {name_a!r}")
    if "solves" not in a:  # records without their solve count (hand-made)
        a = a.assign(solves=float("nan"))
    a = a.rename(columns={"host_probe_ms": "probe_a"})
    b = b.drop(columns=["host_probe_ms"], errors="ignore")
    keys = [c for c in RUN if c in a.columns and c in b.columns]
    merged = a.merge(b, on=keys, suffixes=("_a", "_b"), how="outer", indicator=True)
    both = merged[merged["_merge"] == "both"].copy()  # one block: cheap to add columns to
    if both.empty:
        raise ValueError("no run in common")
    # One rule (pacro.runs.outcome): a fall is a fall; a failed run is counted apart.
    oa = outcomes(both.rename(columns=lambda c: c.removesuffix("_a")))
    ob = outcomes(both.rename(columns=lambda c: c.removesuffix("_b")))
    fa, fb = oa == "fell", ob == "fell"
    marked = both.assign(fa=fa, fb=fb, a_only=fa & ~fb, b_only=fb & ~fa,
                         ca=oa == "crashed", cb=ob == "crashed",
                         xa=oa == "failed", xb=ob == "failed",
                         missed=both["deadline_misses_a"] > 0)  # fmt: skip
    cells = marked.groupby(CELL, sort=True).agg(
        runs=("fa", "size"), falls_a=("fa", "sum"), falls_b=("fb", "sum"),
        crashes_a=("ca", "sum"), crashes_b=("cb", "sum"),
        failed_a=("xa", "sum"), failed_b=("xb", "sum"),
        a_only=("a_only", "sum"), b_only=("b_only", "sum"),
        misses_a=("deadline_misses_a", "sum"), runs_missing_a=("missed", "sum"),
        solves_a=("solves_a" if "solves_a" in both else "solves", "sum"),
        solver_a_s=("solver_time_s_a", "sum"), solver_b_s=("solver_time_s_b", "sum"),
    ).reset_index()  # fmt: skip
    ints = ["falls_a", "falls_b", "crashes_a", "crashes_b", "failed_a", "failed_b", "a_only",
            "b_only", "misses_a", "runs_missing_a"]
    cells = cells.astype(dict.fromkeys(ints, int))
    probe = (pd.to_numeric(both["probe_a"], errors="coerce") if "probe_a" in both
             else pd.Series(float("nan"), index=both.index))  # fmt: skip
    probe_ms = (float(probe.median()), float(probe[marked["missed"]].median()))
    up = ("balanced", "missed")  # the pendulum stayed up, the error is measured
    marked["ok_both"] = oa.isin(up) & ob.isin(up)
    summary = pd.DataFrame([_controller_row(c, m) for c, m in
                            marked.groupby("controller", sort=True)])  # fmt: skip
    return Comparison(name_a, name_b, cells, len(both),
                      int((merged["_merge"] != "both").sum()), probe_ms, summary)  # fmt: skip


def _controller_row(controller: str, m: pd.DataFrame) -> dict:
    """A controller's paired rates, their differences and the paired error ratio."""
    n = len(m)
    ok = m[m["ok_both"]]
    row = {"controller": controller, "runs": n}
    for what, x, y in (("falls", m["fa"], m["fb"]), ("crashes", m["ca"], m["cb"])):
        row[f"{what}_a"], row[f"{what}_b"] = int(x.sum()), int(y.sum())
        row[f"{what}_difference"] = paired_difference(int((x & y).sum()), int((x & ~y).sum()),
                                                      int((~x & y).sum()), n)  # fmt: skip
    row["balanced_both"] = len(ok)
    if "position_error_m_a" in ok and "position_error_m_b" in ok:
        row["error_ratio"] = median_ratio(ok["position_error_m_a"].to_numpy(),
                                          ok["position_error_m_b"].to_numpy())  # fmt: skip
    else:  # records without errors (hand-made)
        row["error_ratio"] = (math.nan, math.nan, math.nan)
    return row


def summary_table(c: Comparison) -> pd.DataFrame:
    """The per-controller table as text: rates, their paired difference, the error ratio."""
    a, b = c.name_a, c.name_b
    return pd.DataFrame([{
        "controller": r.controller, "paired runs": r.runs,
        f"P(fall) {a}": rate_text(r.falls_a, r.runs), f"P(fall) {b}": rate_text(r.falls_b, r.runs),
        f"P(fall) {a} - {b}": interval_text(r.falls_difference),
        f"P(crash) {a}": rate_text(r.crashes_a, r.runs),
        f"P(crash) {b}": rate_text(r.crashes_b, r.runs),
        f"P(crash) {a} - {b}": interval_text(r.crashes_difference),
        "both balanced": r.balanced_both,
        f"median error {a} / {b}": interval_text(r.error_ratio, ".3g"),
    } for r in c.summary.itertuples()])  # fmt: skip


def summary_markdown(c: Comparison) -> str:
    """The per-controller table as Markdown (:func:`summary_table`)."""
    t = summary_table(c)
    lines = ["| " + " | ".join(t.columns) + " |", "|" + "---|" * len(t.columns)]
    lines += ["| " + " | ".join(str(v) for v in row) + " |" for row in t.itertuples(index=False)]
    return "\n".join(lines)


def _probe_text(c: Comparison) -> str:
    every, missed = c.probe_ms
    if math.isnan(every):  # records from before the probe
        return ""
    text = f"; host probe (exp of 1e5 numbers) {every:.3f} ms median over {c.name_a}'s runs"
    return text + ("" if math.isnan(missed) else f", {missed:.3f} ms over those with misses")


def comparison_markdown(c: Comparison, command: str = "") -> str:
    """The comparison as a Markdown page: verdicts first, then every cell."""
    t = c.cells
    a, b = c.name_a, c.name_b
    deadline = t[(t["factor"] >= 2) | (t["horizon"] <= 10)]
    lines = [f"<!-- produced by `{command}` -->" if command else "",
             f"# {a} against {b}, cell by cell", "",
             f"{c.runs} runs matched ({c.unmatched} unmatched).", "",
             f"- Falls: {a} {int(t['falls_a'].sum())}, {b} {int(t['falls_b'].sum())}; "
             f"{a} falls where {b} does not in {int(t['a_only'].sum())} runs, the reverse in "
             f"{int(t['b_only'].sum())}. Crashes (setpoints, mean tilt above 10 deg): {a} "
             f"{int(t['crashes_a'].sum())}, {b} {int(t['crashes_b'].sum())}; failed runs: {a} "
             f"{int(t['failed_a'].sum())}, {b} {int(t['failed_b'].sum())}.",
             f"- Cells where {a} falls more often than {b}: {len(c.worse_cells)} of {len(t)}"
             + (": " + ", ".join(f"{r.controller} {r.configuration} H {r.horizon} f {r.factor} "
                                 f"({r.falls_a} vs {r.falls_b})"
                                 for r in c.worse_cells.itertuples()) if len(c.worse_cells)
                else "") + ".",
             f"- Deadline misses of {a} (solves slower than f x 2 ms) where the goal asks for "
             f"none (f >= 2, and f = 1 at H <= 10): {int(deadline['misses_a'].sum())} solves "
             f"in {int(deadline['runs_missing_a'].sum())} of {int(deadline['runs'].sum())} runs"
             f" ({per_10k(deadline['misses_a'].sum(), deadline['solves_a'].sum()):.2g} per "
             f"10^4 solves; all cells: {per_10k(t['misses_a'].sum(), t['solves_a'].sum()):.2g})"
             + _probe_text(c) + ".",
             f"- Total solver time: {a} {t['solver_a_s'].sum():.0f} s, {b} "
             f"{t['solver_b_s'].sum():.0f} s ({c.solver_ratio:.1f}x).", "",
             "Per controller, paired run by run: rates with their 95 % Wilson intervals, the "
             "difference with Newcombe's paired 95 % interval, and the median over the runs "
             "both balanced of the ratio of their position errors, with its bootstrap 95 % "
             "interval (below 1: " + a + " is more accurate).", "",
             summary_markdown(c), "",
             "P(fall) and P(crash): share of the cell's runs (over every replica of a "
             "`--replicas` grid) with its 95 % Wilson interval.", "",
             "| controller | configuration | H | f | runs | falls " + a + " | falls " + b +
             " | P(fall) " + a + " | P(fall) " + b + " | P(crash) " + a + " | P(crash) " + b +
             " | only " + a + " falls | only " + b + " falls | deadline misses " + a +
             " (runs) | solver " + a + " [s] | solver " + b + " [s] |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]  # fmt: skip
    for r in t.itertuples():
        lines.append(f"| {r.controller} | {r.configuration} | {r.horizon} | {r.factor} | "
                     f"{r.runs} | {r.falls_a} | {r.falls_b} | {rate_text(r.falls_a, r.runs)} | "
                     f"{rate_text(r.falls_b, r.runs)} | {rate_text(r.crashes_a, r.runs)} | "
                     f"{rate_text(r.crashes_b, r.runs)} | {r.a_only} | {r.b_only} | "
                     f"{r.misses_a} ({r.runs_missing_a}) | {r.solver_a_s:.1f} | "
                     f"{r.solver_b_s:.1f} |")  # fmt: skip
    return "\n".join(lines).lstrip("\n") + "\n"


def write_comparison(folder_a: str | Path, folder_b: str | Path, out: str | Path,
                     command: str = "") -> Comparison:  # fmt: skip
    """Compare two sweep folders and write the page to ``out`` (atomically)."""
    c = compare(folder_a, folder_b)
    write_atomic(Path(out), comparison_markdown(c, command))
    return c
