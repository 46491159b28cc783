"""The report's claims, checked one by one against sweep records, whole grids and samples.

Every check is mechanical: a table computed with pandas from the records and a verdict from a
stated criterion, each comparison with its 95 % interval (:mod:`._claim_checks`). Measures:
``falls`` (runs whose pendulum fell, 45 deg), ``crashes`` (setpoint runs that stayed up with a
mean tilt above 10 deg over the window: the report's crash), ``failures`` (the two together)
and ``median error`` (median position error of the runs that balanced; medians, because a few
near-falls dominate means).

A dataset is one controller, strategy and preset of experiment 1: a whole grid (judged only
when complete) or a seeded stratified sample of it (``pacro sweep setpoints --sample N``,
:func:`~pacro.experiments.grid.sample_cells`), named "sampled n of N, seed s". The two
strategies' samples hold the same cells, so they are also compared run by run.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from .._io import write_atomic
from ..exceptions import OutputError
from . import _claim_checks as checks
from ._claim_checks import BINDING_SHARE, REPORT_TABLES  # noqa: F401  (the claims' API)
from ._claim_checks import beta as _beta
from ._claim_checks import report_setpoints as _report_setpoints
from ._claim_checks import tables_iii_iv as _tables_iii_iv
from ._claim_checks import whole as _whole
from ._claims_page import claims_markdown
from .compare import compare_frames, summary_table
from .outcomes import outcomes
from .rates import interval_text, median_ratio, paired_difference, rate_text
from .store import ResultStore

EXP1_RUNS = 648
"""Runs of a complete experiment-1 grid per controller; a whole grid with fewer is not judged
(its sample is)."""
HOLDOUT_RUNS = 288
"""Runs of the held-out grid per controller."""
DATASETS = (  # (controller, strategy, preset) of experiment 1 that the claims are checked on
    ("mpc", "baseline", "report"),  # the closest replication: the report's model and solving
    ("mpc", "baseline", "default"),
    ("mpc", "fast", "default"),
    ("mpc", "fast", "report"),
)
_SAMPLE = re.compile(r"--sample[ =](\d+)")
_SEED = re.compile(r"--sample-seed[ =](\d+)")


def sample_of(commands: list[str]) -> tuple[int, int]:
    """``(cells per controller, seed)`` of a folder's sweep commands; ``(0, 0)`` for a whole grid.

    Raises:
        OutputError: The commands drew different samples into one folder.
    """
    found = set()
    for command in commands:
        n, seed = _SAMPLE.search(command), _SEED.search(command)
        found.add((int(n.group(1)) if n else 0, int(seed.group(1)) if seed and n else 0))
    if len(found) > 1:
        raise OutputError(commands[0], f"one folder holds several samples: {sorted(found)}")
    return found.pop() if found else (0, 0)


@dataclass(frozen=True)
class Claim:
    """One claim of the report and what the records say.

    Attributes:
        title: The claim, in the report's words.
        criterion: How it is judged.
        table: The figures.
        verdict: Per dataset, one line: its name, ``holds``, ``partly`` or ``does not hold``
            and the figures with their intervals.
    """

    title: str
    criterion: str
    table: pd.DataFrame
    verdict: str


def load_all(root: str | Path) -> pd.DataFrame:
    """Every record of every sweep folder below ``root``, with its folder and its sample.

    ``sample`` and ``sample_seed`` say which draw a sampled folder's record belongs to (0 for
    whole grids). A run in two folders counts once among the whole grids and once per draw.
    """
    frames = []
    for folder in sorted(Path(root).iterdir()):
        if (folder / "records").is_dir() and any((folder / "records").glob("*.json")):
            store = ResultStore(folder)
            n, seed = sample_of(store.commands())
            frames.append(store.load().assign(folder=folder.name, sample=n, sample_seed=seed))
    if not frames:
        raise OutputError(str(root), "no sweep folders with records below it")
    frame = pd.concat(frames, ignore_index=True)
    return frame.drop_duplicates(["key", "sample", "sample_seed"]).copy()


def _draws(frame: pd.DataFrame) -> list[tuple[int, int, pd.DataFrame]]:
    """``(cells per controller, seed, records)`` of every sampled draw."""
    if "sample" not in frame:
        return []
    part = frame[frame["sample"] > 0]
    return [(int(n), int(s), d) for (n, s), d in part.groupby(["sample", "sample_seed"])]


def _exp1(frame: pd.DataFrame, controller: str, strategy: str, preset: str) -> pd.DataFrame:
    """Experiment 1 of one dataset: the report's setpoints, exact state, beta 1, pacro's PMPC."""
    return frame[(frame["task"] == "setpoint") & (frame["controller"] == controller)
                 & (frame["strategy"] == strategy) & (frame["preset"] == preset)
                 & (frame["beta"] == 1.0) & (frame["joint_noise"] == 0.0)
                 & (frame["pmpc_formulation"] == "pacro") & _report_setpoints(frame)]  # fmt: skip


def _datasets(frame: pd.DataFrame, controller: str, strategy: str, preset: str
              ) -> list[tuple[str, pd.DataFrame]]:  # fmt: skip
    """The whole grid (when complete) and every sampled draw of one dataset, named."""
    name = f"{controller.upper()} {strategy}, {preset} preset"
    out = []
    whole = _exp1(_whole(frame), controller, strategy, preset)
    if len(whole) >= EXP1_RUNS:
        out.append((f"{name}, whole grid ({len(whole)} runs)", whole))
    for _, seed, draw in _draws(frame):
        part = _exp1(draw, controller, strategy, preset)
        if len(part):
            out.append((f"{name}, sampled {len(part)} of {EXP1_RUNS}, seed {seed}", part))
    return out


def _per_dataset(frame: pd.DataFrame, check: Callable[[pd.DataFrame], tuple[pd.DataFrame, str]]
                 ) -> tuple[pd.DataFrame, str]:  # fmt: skip
    tables, verdicts = [], []
    for controller, strategy, preset in DATASETS:
        for name, part in _datasets(frame, controller, strategy, preset):
            try:
                table, verdict = check(part)
            except (KeyError, IndexError, ZeroDivisionError):  # a level the check needs is absent
                verdicts.append(f"{name}: a level the criterion needs has no runs")
                continue
            tables.append(table.assign(dataset=name))
            verdicts.append(f"{name}: {verdict}")
    table = pd.concat(tables, ignore_index=True) if tables else pd.DataFrame()
    if not table.empty:
        table = table[["dataset", *[c for c in table.columns if c != "dataset"]]]
    return table, "\n".join(verdicts) or "no dataset of experiment 1 below the folder"


def _pair(mpc: pd.DataFrame, pmpc: pd.DataFrame, name: str) -> tuple[dict, str]:
    """PMPC against MPC on the same cells (a whole grid), paired run by run."""
    keys = ["configuration", "direction", "distance", "orientation", "horizon", "factor"]
    both = mpc.merge(pmpc, on=keys, suffixes=("_mpc", "_pmpc"))
    fm = checks.failed(both.rename(columns=lambda c: c.removesuffix("_mpc")))
    fp = checks.failed(both.rename(columns=lambda c: c.removesuffix("_pmpc")))
    n = len(both)
    d = paired_difference(int((fp & fm).sum()), int((fp & ~fm).sum()), int((~fp & fm).sum()), n)
    ok = both[(both["status_mpc"] == "ok") & (both["status_pmpc"] == "ok")]
    r = median_ratio(ok["position_error_m_pmpc"].to_numpy(), ok["position_error_m_mpc"].to_numpy())
    better = float((ok["position_error_m_pmpc"] < ok["position_error_m_mpc"]).mean()) \
        if len(ok) else math.nan  # fmt: skip
    row = {"dataset": name, "pairing": "paired", "runs MPC": n, "runs PMPC": n,
           "P(failure) MPC": rate_text(int(fm.sum()), n),
           "P(failure) PMPC": rate_text(int(fp.sum()), n),
           "P(failure) PMPC - MPC": interval_text(d), "both balanced": len(ok),
           "PMPC more accurate": f"{better:.0%}",
           "median error MPC": ok["position_error_m_mpc"].median(),
           "median error PMPC": ok["position_error_m_pmpc"].median(),
           "median error PMPC / MPC": interval_text(r, ".3g")}  # fmt: skip
    v = checks.Verdict()
    v.below("error", r, 1, f"paired: PMPC more accurate in {better:.0%} of the {len(ok)} "
            f"pairs both balance, median error ratio PMPC / MPC "
            f"{interval_text(r, '.3g')}")  # fmt: skip
    v.below("failures", d, 0, f"P(failure) PMPC minus MPC {interval_text(d)}")
    return row, f"{name}: {v.text()}"


def _pmpc_vs_mpc(frame: pd.DataFrame) -> tuple[pd.DataFrame, str]:
    rows, verdicts = [], []
    for strategy, preset in (("baseline", "report"), ("baseline", "default"),
                             ("fast", "default"), ("fast", "report")):  # fmt: skip
        name = f"{strategy}, {preset} preset"
        mpc = _exp1(_whole(frame), "mpc", strategy, preset)
        pmpc = _exp1(_whole(frame), "pmpc", strategy, preset)
        if len(mpc) >= EXP1_RUNS and len(pmpc) >= EXP1_RUNS:
            whole = f"{name}, whole grid ({len(mpc)} runs)"
            for label, rotated_f4 in ((whole, False),
                                      (f"{whole}, rotated at f = 4 (the report's scope)", True)):
                m, p = mpc, pmpc
                if rotated_f4:
                    m = mpc[(mpc["configuration"] == "rotated") & (mpc["factor"] == 4)]
                    p = pmpc[(pmpc["configuration"] == "rotated") & (pmpc["factor"] == 4)]
                row, verdict = _pair(m, p, label)
                rows.append(row)
                verdicts.append(verdict)
        for _, seed, draw in _draws(frame):
            m = _exp1(draw, "mpc", strategy, preset)
            p = _exp1(draw, "pmpc", strategy, preset)
            if len(m) and len(p):
                label = f"{name}, sampled {len(m)} of {EXP1_RUNS}, seed {seed}"
                row, verdict = checks.pmpc_vs_mpc_unpaired(m, p, label)
                rows.append(row)
                verdicts.append(f"{label}: {verdict}")
    return pd.DataFrame(rows), "\n".join(verdicts) or "no dataset with both controllers"


def _holdout_part(frame: pd.DataFrame) -> pd.DataFrame:
    return frame[(frame["task"] == "setpoint") & ~_report_setpoints(frame)
                 & (frame["joint_noise"] == 0.0) & (frame["beta"] == 1.0)
                 & (frame["pmpc_formulation"] == "pacro")]  # fmt: skip


def _holdout(frame: pd.DataFrame) -> tuple[pd.DataFrame, str]:
    """The held-out grid per dataset, strategy, controller and configuration (exact state)."""
    parts = [("whole grid", _holdout_part(_whole(frame)))]
    parts += [(f"sampled, seed {seed}", _holdout_part(d)) for _, seed, d in _draws(frame)]
    tables, verdicts = [], []
    for name, part in parts:
        if part.empty:
            continue
        by = ["strategy", "controller", "configuration"]
        if name == "whole grid":  # a whole grid counts only where complete
            size = part.groupby(["strategy", "controller"])["key"].transform("size")
            part = part[size >= HOLDOUT_RUNS]
            if part.empty:
                continue
        t = checks.summary(part, by)
        missed = part.assign(m=outcomes(part) == "missed").groupby(by, sort=True)["m"].sum()
        t.insert(t.columns.get_loc("failures") + 1, "missed", missed.to_numpy().astype(int))
        tables.append(t.assign(dataset=name))
        totals = t.groupby(["strategy", "controller"])[["runs", "failures", "missed"]].sum()
        for (s, c), r in totals.iterrows():
            verdicts.append(f"{name}, {s} {c}: {int(r.failures)} failures and {int(r.missed)} "
                            f"missed of {int(r.runs)} runs (of {HOLDOUT_RUNS}), P(failure) "
                            f"{rate_text(int(r.failures), int(r.runs))}")  # fmt: skip
    if not tables:
        return pd.DataFrame(), "no held-out run below the folder"
    table = pd.concat(tables, ignore_index=True)
    return table[["dataset", *[c for c in table.columns if c != "dataset"]]], "\n".join(verdicts)


def _strategies(frame: pd.DataFrame) -> tuple[pd.DataFrame, str]:
    """The fast strategy against the baseline on every sampled draw they share, paired."""
    rows, verdicts = [], []
    for n, seed, draw in _draws(frame):
        exact = draw[(draw["joint_noise"] == 0.0) & (draw["beta"] == 1.0)
                     & (draw["pmpc_formulation"] == "pacro") & (draw["task"] == "setpoint")]
        grids = (("experiment 1", _report_setpoints(exact), EXP1_RUNS),
                 ("held-out grid", ~_report_setpoints(exact), HOLDOUT_RUNS))
        for grid, sel, total in grids:
            for preset, part in exact[sel].groupby("preset"):
                fast, base = part[part["strategy"] == "fast"], part[part["strategy"] == "baseline"]
                if fast.empty or base.empty:
                    continue
                c = compare_frames(fast, base, "fast", "baseline")
                name = (f"{grid}, {preset} preset, sampled {n} of {total} per controller, "
                        f"seed {seed}")
                rows.append(summary_table(c).assign(dataset=name))
                for r in c.summary.itertuples():
                    verdicts.append(
                        f"{name}, {r.controller} ({r.runs} paired runs): P(fall) fast minus "
                        f"baseline {interval_text(r.falls_difference)} ({r.falls_a} vs "
                        f"{r.falls_b} falls), crashes {r.crashes_a} vs {r.crashes_b}, median "
                        f"error fast / baseline {interval_text(r.error_ratio, '.3g')}")
                verdicts[-1] += f"; solver time baseline / fast {c.solver_ratio:.1f}x"
    if not rows:
        return pd.DataFrame(), "no sampled draw with both strategies"
    table = pd.concat(rows, ignore_index=True)
    return table[["dataset", *[c for c in table.columns if c != "dataset"]]], "\n".join(verdicts)


def check_claims(frame: pd.DataFrame) -> list[Claim]:
    """Check every claim of the report on the records (whole grids and sampled draws)."""
    per = " (a whole grid has {} per {}; a sample about a quarter as many)"
    claims = [
        ("Factor 4 does not degrade the results",
         "f = 4 has no more failures (falls + crashes) than f = 1: the interval of the "
         "difference of their rates; and no larger median error of the balanced runs: the "
         "bootstrap interval of the ratio f = 4 / f = 1" + per.format(216, "factor"),
         lambda: _per_dataset(frame, checks.factor)),
        ("The standard configuration is poor (near a singularity)",
         "standard has a larger median error of the balanced runs than the next worst "
         "configuration (ratio above 1) and more failures than the next most failing one "
         "(difference above 0)" + per.format(162, "configuration"),
         lambda: _per_dataset(frame, checks.standard_poor)),
        ("Rotated and human-like are best at larger factors, and similar",
         "ranked by failures, then median error, at f = 2 and 4: they rank first and second "
         "(the third's median error above the worse of the two), their median errors within "
         "2x" + per.format(108, "configuration"),
         lambda: _per_dataset(frame, checks.rotated_humanlike)),
        ("Standard-angled is best at f = 1",
         "ranked by failures, then median error, at f = 1: it ranks first (the second's median "
         "error above its own)" + per.format(54, "configuration"),
         lambda: _per_dataset(frame, checks.angled_f1)),
        ("Longer horizons help (and 10-rotated is a little better than 20-rotated)",
         "failures and the median error decrease from H = 5 to 10 and from 10 to 20 (each "
         "step: difference of failure rates at most 0, error ratio below 1)"
         + per.format(216, "horizon"), lambda: _per_dataset(frame, checks.horizon)),
        ("Each configuration has favourable directions",
         "per configuration, the median errors of the balanced runs of the worst and the best "
         "direction differ by >= 2x" + per.format(54, "direction"),
         lambda: _per_dataset(frame, checks.directions)),
        ("PMPC beats MPC",
         "PMPC has the smaller median error (ratio PMPC / MPC below 1) and no more failures "
         "(falls + crashes). On a whole grid the runs are paired by configuration, task, H and "
         "f (648 pairs; and the report's scope, rotated at f = 4, 54 pairs); on a sample the "
         "two controllers' cells are drawn apart and compared unpaired",
         lambda: _pmpc_vs_mpc(frame)),
        ("beta < 1 is unstable, beta > 1 brings no gain",
         "PMPC, rotated, H = 20, f = 4, the 18 tasks per beta, each strategy and formulation: "
         f"where the angle barrier binds (active at >= {BINDING_SHARE:.0%} of the online "
         "nodes at beta < 1), every beta < 1 has more failures than beta = 1, and no beta > 1 "
         "has a median error 10 % lower or fewer failures", lambda: _beta(_whole(frame))),
        ("Tables III and IV", "pacro's headline rows beside the report's numbers (one run "
         "each), per strategy and preset; the closest replication is baseline at the report "
         "preset", lambda: _tables_iii_iv(frame)),
        ("Held-out grid (pacro's check, not a claim of the report)",
         "per configuration 18 seeded reachable setpoints no rule was tuned on, H 10/20, f 2/4: "
         "failures (falls + crashes) and missed runs (balanced, error > 5 cm) per controller",
         lambda: _holdout(frame)),
        ("pacro's fast strategy against the report's way (pacro's check)",
         "on every sampled draw both strategies ran, the same cells paired run by run: fall "
         "and crash rates with Wilson intervals, their difference with Newcombe's paired "
         "interval, and the paired median error ratio fast / baseline over the runs both "
         "balanced with its bootstrap interval", lambda: _strategies(frame)),
    ]  # fmt: skip
    out = []
    for title, criterion, check in claims:
        table, verdict = check()
        out.append(Claim(title, criterion, table, verdict))
    return out


def write_claims(root: str | Path, out: str | Path | None = None) -> Path:
    """Check the claims on every sweep below ``root``; write ``root/README.md`` (or ``out``)."""
    root = Path(root)
    frame = load_all(root)
    commands = []
    for folder in sorted(root.iterdir()):
        if (folder / "records").is_dir():
            commands += ResultStore(folder).commands()
    path = Path(out) if out else root / "README.md"
    write_atomic(path, claims_markdown(check_claims(frame), commands) + "\n")
    return path
