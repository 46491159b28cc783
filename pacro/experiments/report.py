"""Report of a sweep folder: the report's tables (pandas) and heat maps (matplotlib)."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pandas as pd

from .._io import write_atomic
from ..models import CONFIGURATIONS
from .grid import REPORT_SETPOINTS
from .outcomes import outcomes
from .rates import per_10k, rate_text
from .store import ResultStore

GROUP = ["controller", "strategy", "preset", "beta", "pmpc_formulation", "joint_noise"]
"""A sweep folder may mix these; each combination gets its own tables and figures."""
CELL = ["configuration", "horizon", "factor"]
"""The report's cells: configuration x horizon x factor."""
LOG10_RANGE = (-4.0, -0.5)
"""Colour range of the heat maps, log10 of the position error [m] (fixed so figures compare)."""


def _balanced(frame: pd.DataFrame) -> pd.DataFrame:
    return frame[frame["status"] == "ok"]


def cell_table(frame: pd.DataFrame, by: list[str] | None = None) -> pd.DataFrame:
    """Per cell: runs, outcomes, mean errors of the runs that did not fall, solver time.

    Outcomes (falls, crashes, misses, failures) follow :mod:`pacro.runs.outcome`;
    ``P(fall)`` and ``P(crash)`` are their share of the cell's runs with the 95 % Wilson
    interval (over the replicas of a ``--replicas`` grid); deadline misses are per 10^4 solves.

    Args:
        frame: Sweep records.
        by: Grouping columns (default: :data:`GROUP` + :data:`CELL`).
    """
    by = by or GROUP + CELL
    outcome = outcomes(frame)
    g = frame.assign(
        solves=frame["solves"] if "solves" in frame else float("nan"),
        fell_=outcome == "fell",
        crashed_=outcome == "crashed",
        missed_=outcome == "missed",
        failed_=outcome == "failed",
        pos_ok=frame["position_error_m"].where(frame["status"] == "ok"),
        ang_ok=frame["angle_error_deg"].where(frame["status"] == "ok"),
    ).groupby(by, dropna=False, sort=True)
    table = g.agg(
        runs=("key", "size"),
        falls=("fell_", "sum"),
        crashed=("crashed_", "sum"),
        missed=("missed_", "sum"),
        failed=("failed_", "sum"),
        position_error_m=("pos_ok", "mean"),
        angle_error_deg=("ang_ok", "mean"),
        solver_time_s=("solver_time_s", "mean"),
        deadline_misses=("deadline_misses", "sum"),
        solves=("solves", lambda v: v.sum(min_count=1)),
        wall_time_s=("wall_time_s", "sum"),
    ).reset_index()
    table.insert(table.columns.get_loc("falls"), "P(fall)",
                 [rate_text(k, n) for k, n in zip(table["falls"], table["runs"], strict=True)])
    table.insert(table.columns.get_loc("crashed"), "P(crash)",
                 [rate_text(k, n) for k, n in zip(table["crashed"], table["runs"],
                                                  strict=True)])  # fmt: skip
    table["misses_per_1e4"] = [per_10k(m, n) for m, n in
                               zip(table["deadline_misses"], table["solves"], strict=True)]
    return table.drop(columns=["solves"])


def falls_table(frame: pd.DataFrame) -> pd.DataFrame:
    """Falls per report cell (rows) and controller/strategy/preset/beta (columns)."""
    marked = frame.assign(falls=(outcomes(frame) == "fell").astype(int))
    table = marked.pivot_table(index=CELL, columns=GROUP, values="falls", aggfunc="sum",
                               fill_value=0, margins=True, margins_name="total")  # fmt: skip
    table.columns = [" ".join(str(c) for c in col) if isinstance(col, tuple) else str(col)
                     for col in table.columns]  # fmt: skip
    return table.reset_index()


def _markdown(table: pd.DataFrame) -> str:
    return table.to_markdown(index=False, floatfmt=".3g")


def heatmap_png(frame: pd.DataFrame, title: str) -> bytes:
    """Configuration x task heat map(s) of log10 position error; falls marked x, failures !.

    One panel per (horizon, factor) present in ``frame``.
    """
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    cells = sorted(frame.groupby(["horizon", "factor"]).groups)
    rows = [c for c in CONFIGURATIONS if c in set(frame["configuration"])]
    present = list(dict.fromkeys(frame["label"]))
    report_order = [f"({d}, {dist:g}, {o:+d})" for d, dist, o in REPORT_SETPOINTS]
    cols = [c for c in report_order if c in present] + [c for c in present
                                                        if c not in report_order]  # fmt: skip
    horizons = sorted({h for h, _ in cells})
    factors = sorted({f for _, f in cells})
    fig, axes = plt.subplots(len(horizons), len(factors), squeeze=False, layout="constrained",
                             figsize=(2.5 + 0.3 * len(cols) * len(factors),
                                      1.6 + (0.3 * len(rows) + 0.4) * len(horizons)))  # fmt: skip
    image = None
    for i, h in enumerate(horizons):
        for j, f in enumerate(factors):
            ax = axes[i][j]
            sub = frame[(frame["horizon"] == h) & (frame["factor"] == f)]
            values = np.full((len(rows), len(cols)), np.nan)
            for _, r in sub.iterrows():
                y, x = rows.index(r["configuration"]), cols.index(r["label"])
                if r["status"] == "ok" and r["position_error_m"] > 0:
                    values[y, x] = np.log10(r["position_error_m"])
                else:
                    ax.text(x, y, "x" if r["status"] == "fell" else "!", ha="center",
                            va="center", color="red", fontsize=9, fontweight="bold")  # fmt: skip
            image = ax.imshow(values, cmap="viridis", vmin=LOG10_RANGE[0], vmax=LOG10_RANGE[1],
                              aspect="auto")  # fmt: skip
            ax.set_title(f"H = {h}, f = {f}", fontsize=9)
            ax.set_yticks(range(len(rows)), rows if j == 0 else [""] * len(rows), fontsize=8)
            bottom = i == len(horizons) - 1
            ax.set_xticks(range(len(cols)), cols if bottom else [""] * len(cols), rotation=90,
                          fontsize=7)  # fmt: skip
    fig.suptitle(f"{title}: log10 position error [m]; x fell, ! failed", fontsize=10)
    fig.colorbar(image, ax=axes, shrink=0.8, pad=0.01)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=90)
    plt.close(fig)
    return buffer.getvalue()


def run_links(frame: pd.DataFrame, root: Path) -> pd.DataFrame:
    """The records with a ``run`` column linking each saved run's page (``runs/KEY``)."""
    links = [f"[page](runs/{k}/index.html)" if (root / "runs" / k / "index.html").is_file()
             else "" for k in frame["key"]]  # fmt: skip
    return frame.assign(run=links)


def _group_name(key: tuple) -> str:
    controller, strategy, preset, beta, formulation, noise = key
    extra = ("" if formulation == "pacro" else f"_{formulation}") + (
        f"_noise{noise:g}" if noise else "")  # fmt: skip
    return f"{controller}_{strategy}_{preset}_beta{beta:g}{extra}"


def _group_title(key: tuple) -> str:
    controller, strategy, preset, beta, formulation, noise = key
    title = f"{controller.upper()} ({strategy}), preset {preset}, beta {beta:g}"
    if formulation != "pacro":
        title += f", {formulation}'s formulation"
    return title + (f", replicas with {noise:g} rad joint noise" if noise else "")


def _heatmaps(part: pd.DataFrame, figures: Path, prefix: str, title_prefix: str):
    """Write one heat map per controller/strategy/preset/beta; yield (title, file, rows)."""
    for key, sub in part.groupby(GROUP, sort=True):
        title = f"{title_prefix}{_group_title(key)}"
        png = figures / f"{prefix}_{_group_name(key)}.png"
        write_atomic(png, heatmap_png(sub, title))
        yield title, png, sub


def write_report(store: ResultStore) -> list[Path]:
    """Rebuild ``results.csv``, ``results.parquet``, ``report.md`` and the heat maps.

    Returns:
        The files written.
    """
    frame = store.load()
    written = store.write_tables(frame)
    lines = ["# Sweep report", ""]
    commands = store.commands()
    if commands:
        lines += ["Produced by:", "", *[f"    {c}" for c in commands], ""]
    log = store.sweep_log()
    if log:
        lines += ["Sweep invocations (wall time of the runs they executed):", "",
                  _markdown(pd.DataFrame(log)[["finished", "executor", "runs", "ok", "fell",
                                               "failed", "wall_time_s"]]), ""]  # fmt: skip
    if "provenance.fingerprint" in frame.columns:
        versions = frame.fillna({"provenance.fingerprint": "unknown"}).groupby(
            "provenance.fingerprint", dropna=False)
        rows = [f"{fp} ({len(g)} runs; commit "
                f"{', '.join(sorted({str(c)[:8] for c in g.get('provenance.git_commit', [])}))})"
                for fp, g in versions]  # fmt: skip
    else:
        rows = [f"unknown ({len(frame)} runs: made before records named their code version)"]
    mixed = len(rows) > 1
    lines += [("**Mixed code versions**: this table mixes " if mixed else "Code version: ")
              + "; ".join(rows) + ".", ""]  # fmt: skip
    probe = pd.to_numeric(frame.get("host_probe_ms", pd.Series(dtype=float)), errors="coerce")
    if probe.notna().any():
        empty = pd.Series(dtype=float)
        solves = pd.to_numeric(frame.get("solves", empty), errors="coerce").sum()
        misses = pd.to_numeric(frame.get("deadline_misses", empty), errors="coerce").sum()
        lines += [f"Host probe (median time of exp over 1e5 numbers before each run): median "
                  f"{probe.median():.3f} ms, 5-95 % {probe.quantile(0.05):.3f}-"
                  f"{probe.quantile(0.95):.3f} ms. Deadline misses: {int(misses)} of "
                  f"{int(solves)} solves ({per_10k(misses, solves):.3g} per 10^4), as measured.",
                  ""]  # fmt: skip
    counts = frame["status"].value_counts()
    lines += [
        f"{len(frame)} runs: " + ", ".join(f"{counts.get(s, 0)} {s}" for s in
                                           ("ok", "fell", "failed")) + ".",  # fmt: skip
        "Errors are means over the runs that balanced (setpoints: last 0.6 s; paths: whole "
        "run); solver time is the mean total online solver time per run [s]; deadline "
        "misses are summed over the cell's runs and given per 10^4 solves. P(fall) and "
        "P(crash): share of the cell's runs, with the 95 % Wilson interval.",
        "",
    ]
    figures = store.root / "figures"
    setpoints = frame[frame["task"] == "setpoint"]
    if not setpoints.empty:
        lines += ["## Falls per cell", "", _markdown(falls_table(setpoints)), ""]
        for title, png, sub in _heatmaps(setpoints, figures, "setpoint", ""):
            written.append(png)
            lines += [f"## {title}", "", _markdown(cell_table(sub).drop(columns=GROUP)), "",
                      f"![{title}](figures/{png.name})", ""]  # fmt: skip
    paths = frame[frame["task"] != "setpoint"]
    if not paths.empty:
        by = GROUP + ["configuration", "task", "plane", "radius", "revolutions", "horizon",
                      "factor"]  # fmt: skip
        lines += ["## Paths", "", _markdown(cell_table(paths, by)), ""]
        for title, png, _ in _heatmaps(paths, figures, "paths", "Paths, "):
            written.append(png)
            lines += [f"![{title}](figures/{png.name})", ""]
    saved = run_links(frame, store.root)
    if (saved["run"] != "").any():
        cols = ["label", "configuration", "controller", "strategy", "horizon", "factor",
                "status", "position_error_m", "run"]  # fmt: skip
        lines += ["## Runs", "", _markdown(saved[saved["run"] != ""][cols]), ""]
    failed = frame[frame["status"] == "failed"]
    if not failed.empty:
        lines += ["## Failed runs", "",
                  _markdown(failed[["label", "configuration", "controller", "strategy",
                                    "horizon", "factor", "error"]]), ""]  # fmt: skip
    report = store.root / "report.md"
    write_atomic(report, "\n".join(lines))
    written.append(report)
    return written
