"""The report's claims, checked one by one against sweep records.

Every check is mechanical: a table computed with pandas from the records and a verdict from a
stated criterion. Measures: ``falls`` (runs whose pendulum fell) and ``median error`` (median
position error of the runs that balanced; medians, because a few near-falls dominate means).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from .._io import write_atomic
from ..exceptions import OutputError
from .outcomes import outcomes
from .store import ResultStore

REPORT_TABLES = {  # Table III / IV of the report: position error [m], angle [deg], solver [s]
    ("setpoint", "mpc"): (9.237e-2, 2.284e-1, 7.924),
    ("setpoint", "pmpc"): (7.065e-3, 4.298e-2, 6.011),
    ("circle", "pmpc"): (6.32e-3, None, 6.89),
    ("spiral", "pmpc"): (6.77e-3, None, 6.87),
}
EXP1_RUNS = 648
"""Runs of a complete experiment-1 grid; a dataset with fewer is shown but not judged."""
DATASETS = (  # (controller, strategy, preset) of experiment 1 that the claims are checked on
    ("mpc", "baseline", "default"),
    ("mpc", "fast", "default"),
    ("mpc", "fast", "report"),
)


@dataclass(frozen=True)
class Claim:
    """One claim of the report and what the records say.

    Attributes:
        title: The claim, in the report's words.
        criterion: How it is judged.
        table: The figures.
        verdict: ``holds``, ``does not hold``, ``partly`` or ``not measured``, with the reason.
    """

    title: str
    criterion: str
    table: pd.DataFrame
    verdict: str


def load_all(root: str | Path) -> pd.DataFrame:
    """Every record of every sweep folder below ``root`` (a run in two folders counts once)."""
    frames = []
    for folder in sorted(Path(root).iterdir()):
        if (folder / "records").is_dir() and any((folder / "records").glob("*.json")):
            frames.append(ResultStore(folder).load().assign(folder=folder.name))
    if not frames:
        raise OutputError(str(root), "no sweep folders with records below it")
    return pd.concat(frames, ignore_index=True).drop_duplicates("key")


def _summary(frame: pd.DataFrame, by: list[str]) -> pd.DataFrame:
    marked = frame.assign(fell_=outcomes(frame) == "fell",
                          err=frame["position_error_m"].where(frame["status"] == "ok"))
    return marked.groupby(by, sort=True).agg(
        runs=("key", "size"), falls=("fell_", "sum"), median_error_m=("err", "median")
    ).reset_index().astype({"falls": int})  # fmt: skip


def _exp1(frame: pd.DataFrame, controller: str, strategy: str, preset: str) -> pd.DataFrame:
    return frame[(frame["task"] == "setpoint") & (frame["controller"] == controller)
                 & (frame["strategy"] == strategy) & (frame["preset"] == preset)
                 & (frame["beta"] == 1.0)]  # fmt: skip


def _per_dataset(frame: pd.DataFrame, check: Callable[[pd.DataFrame], tuple[pd.DataFrame, str]]
                 ) -> tuple[pd.DataFrame, str]:  # fmt: skip
    tables, verdicts = [], []
    for controller, strategy, preset in DATASETS:
        part = _exp1(frame, controller, strategy, preset)
        name = f"{controller.upper()} {strategy}, {preset} preset"
        if part.empty:
            verdicts.append(f"{name}: not measured")
            continue
        if len(part) < EXP1_RUNS:
            verdicts.append(f"{name}: incomplete ({len(part)} of {EXP1_RUNS} runs), not judged")
            continue
        try:
            table, verdict = check(part)
        except (KeyError, IndexError, ZeroDivisionError):  # a level the check needs is absent
            verdicts.append(f"{name} ({len(part)} runs): not enough of the grid measured yet")
            continue
        tables.append(table.assign(dataset=name))
        verdicts.append(f"{name} ({len(part)} runs): {verdict}")
    table = pd.concat(tables, ignore_index=True) if tables else pd.DataFrame()
    if not table.empty:
        table = table[["dataset", *[c for c in table.columns if c != "dataset"]]]
    return table, "; ".join(verdicts)


def _factor(part: pd.DataFrame) -> tuple[pd.DataFrame, str]:
    t = _summary(part, ["factor"])
    f1, f4 = t.set_index("factor").loc[1], t.set_index("factor").loc[4]
    ok = f4["falls"] <= f1["falls"] and f4["median_error_m"] <= f1["median_error_m"]
    return t, ("holds" if ok else "does not hold") + (
        f" (f = 4: {int(f4['falls'])} falls, median {f4['median_error_m']:.2e} m; f = 1: "
        f"{int(f1['falls'])} falls, {f1['median_error_m']:.2e} m)")


def _ranking(part: pd.DataFrame, factors: tuple[int, ...]) -> pd.DataFrame:
    t = _summary(part[part["factor"].isin(factors)], ["configuration"])
    return t.sort_values(["falls", "median_error_m"]).reset_index(drop=True)


def _standard_poor(part: pd.DataFrame) -> tuple[pd.DataFrame, str]:
    t = _summary(part, ["configuration"]).set_index("configuration")
    worst_err = t["median_error_m"].fillna(math.inf).idxmax()  # none balanced: the worst
    most_falls = t["falls"].idxmax()
    hits = [worst_err == "standard", most_falls == "standard"]
    verdict = "holds" if all(hits) else "partly" if any(hits) else "does not hold"
    return t.reset_index(), (f"{verdict} (largest median error: {worst_err}; most falls: "
                             f"{most_falls})")  # fmt: skip


def _rotated_humanlike(part: pd.DataFrame) -> tuple[pd.DataFrame, str]:
    t = _ranking(part, (2, 4))
    top = list(t["configuration"][:2])
    similar = t.set_index("configuration").loc[["rotated", "human-like"], "median_error_m"]
    ratio = float(similar.max() / similar.min())
    best = set(top) == {"rotated", "human-like"}
    verdict = "holds" if best and ratio < 2 else "partly" if set(top) & {"rotated",
                                                                         "human-like"} else \
        "does not hold"  # fmt: skip
    return t, f"{verdict} (best two at f = 2, 4: {', '.join(top)}; median error ratio {ratio:.2f})"


def _angled_f1(part: pd.DataFrame) -> tuple[pd.DataFrame, str]:
    t = _ranking(part, (1,))
    best = t["configuration"].iloc[0]
    return t, f"{'holds' if best == 'standard-angled' else 'does not hold'} (best at f = 1: {best})"


def _horizon(part: pd.DataFrame) -> tuple[pd.DataFrame, str]:
    t = _summary(part, ["horizon"])
    s = t.set_index("horizon")
    mono = list(s["falls"]) == sorted(s["falls"], reverse=True)
    err = list(s["median_error_m"]) == sorted(s["median_error_m"], reverse=True)
    rot = _summary(part[part["configuration"] == "rotated"], ["horizon"]).set_index("horizon")
    r10, r20 = rot.loc[10], rot.loc[20]
    rot_text = (f"rotated H = 10: {int(r10['falls'])} falls, {r10['median_error_m']:.2e} m vs "
                f"H = 20: {int(r20['falls'])} falls, {r20['median_error_m']:.2e} m")  # fmt: skip
    verdict = "holds" if mono and err else "partly" if mono or err else "does not hold"
    return t, f"{verdict} (falls fall with H: {mono}; error falls with H: {err}; {rot_text})"


def _directions(part: pd.DataFrame) -> tuple[pd.DataFrame, str]:
    t = _summary(part, ["configuration", "direction"])
    piv = t.pivot(index="configuration", columns="direction", values="median_error_m")
    filled = piv.fillna(math.inf)  # a direction where nothing balanced is the worst
    spread = (filled.max(axis=1) / filled.min(axis=1)).rename("max/min median error")
    best = filled.idxmin(axis=1).rename("best direction")
    out = pd.concat([piv, best, spread], axis=1).reset_index()
    verdict = "holds" if (spread >= 2).all() else "partly" if (spread >= 2).any() else \
        "does not hold"  # fmt: skip
    return out, f"{verdict} (criterion: best/worst direction differ by >= 2x in every config)"


def _pmpc_vs_mpc(frame: pd.DataFrame) -> tuple[pd.DataFrame, str]:
    rows, verdicts = [], []
    keys = ["configuration", "direction", "distance", "orientation", "horizon", "factor"]
    for strategy in ("baseline", "fast"):
        mpc = _exp1(frame, "mpc", strategy, "default")
        pmpc = _exp1(frame, "pmpc", strategy, "default")
        if len(mpc) < EXP1_RUNS or len(pmpc) < EXP1_RUNS:
            verdicts.append(f"{strategy}: incomplete ({len(mpc)} MPC and {len(pmpc)} PMPC of "
                            f"{EXP1_RUNS} runs each), not judged")  # fmt: skip
            continue
        both = mpc.merge(pmpc, on=keys, suffixes=("_mpc", "_pmpc"))
        ok = both[(both["status_mpc"] == "ok") & (both["status_pmpc"] == "ok")]
        better = float((ok["position_error_m_pmpc"] < ok["position_error_m_mpc"]).mean())
        rows.append({"strategy": strategy, "paired runs": len(both),
                     "falls MPC": int((both["status_mpc"] == "fell").sum()),
                     "falls PMPC": int((both["status_pmpc"] == "fell").sum()),
                     "both balanced": len(ok), "PMPC more accurate": f"{better:.0%}",
                     "median error MPC": ok["position_error_m_mpc"].median(),
                     "median error PMPC": ok["position_error_m_pmpc"].median()})  # fmt: skip
        r = rows[-1]
        holds = better > 0.5 and r["falls PMPC"] <= r["falls MPC"]
        verdicts.append(f"{strategy}: {'holds' if holds else 'partly' if better > 0.5 else 'does not hold'}"  # noqa: E501
                        f" (PMPC more accurate in {better:.0%} of the cells both balance; falls "
                        f"{r['falls PMPC']} vs {r['falls MPC']})")  # fmt: skip
    return pd.DataFrame(rows), "; ".join(verdicts)


def _beta(frame: pd.DataFrame) -> tuple[pd.DataFrame, str]:
    part = frame[(frame["task"] == "setpoint") & (frame["controller"] == "pmpc")
                 & (frame["configuration"] == "rotated") & (frame["horizon"] == 20)
                 & (frame["factor"] == 4) & (frame["preset"] == "default")]  # fmt: skip
    if part["beta"].nunique() < 2:
        return pd.DataFrame(), "not measured"
    verdicts = []
    tables = []
    for strategy, sub in part.groupby("strategy"):
        t = _summary(sub, ["beta"]).assign(strategy=strategy)
        tables.append(t)
        s = t.set_index("beta")
        if 1.0 not in s.index:
            continue
        one = s.loc[1.0]
        lower = s[s.index < 1.0]
        higher = s[s.index > 1.0]
        unstable = bool((lower["falls"] > one["falls"]).all()) if len(lower) else None
        no_gain = bool((higher["median_error_m"] >= 0.9 * one["median_error_m"]).all()
                       and (higher["falls"] >= one["falls"]).all()) if len(higher) else None
        verdicts.append(f"{strategy}: beta < 1 more falls than beta = 1: {unstable}; beta > 1 "
                        f"no gain (error not 10 % lower, no fewer falls): {no_gain}")  # fmt: skip
    return pd.concat(tables, ignore_index=True), "; ".join(verdicts)


def _tables_iii_iv(frame: pd.DataFrame) -> tuple[pd.DataFrame, str]:
    rows = []
    for (task, controller), (pos, ang, solver) in REPORT_TABLES.items():
        sel = frame[(frame["task"] == task) & (frame["controller"] == controller)
                    & (frame["configuration"] == "rotated") & (frame["horizon"] == 20)
                    & (frame["factor"] == 4) & (frame["beta"] == 1.0)]  # fmt: skip
        if task == "setpoint":
            sel = sel[(sel["direction"] == "x") & (sel["distance"] == 0.1)
                      & (sel["orientation"] == -1)]  # fmt: skip
        else:
            sel = sel[sel["plane"] == ("xz" if task == "circle" else "xy")]
        for _, r in sel.iterrows():
            rows.append({"task": task, "controller": controller, "strategy": r["strategy"],
                         "preset": r["preset"], "status": r["status"],
                         "position error [m]": r["position_error_m"],
                         "report position error [m]": pos,
                         "angle error [deg]": r["angle_error_deg"], "report angle [deg]": ang,
                         "solver time [s]": r["solver_time_s"],
                         "report solver time [s]": solver})  # fmt: skip
    t = pd.DataFrame(rows)
    if t.empty:
        return t, "not measured"
    ok = t[t["status"] == "ok"]
    within = int((ok["position error [m]"] <= ok["report position error [m]"]).sum())
    return t, (f"{within} of {len(t)} rows balance with a position error at or below the "
               f"report's")


def check_claims(frame: pd.DataFrame) -> list[Claim]:
    """Check every claim of the report on the records."""
    crit_f = "f = 4 has no more falls and no larger median error than f = 1"
    claims = [
        ("Factor 4 does not degrade the results", crit_f, lambda: _per_dataset(frame, _factor)),
        ("The standard configuration is poor (near a singularity)",
         "standard has the largest median error and the most falls",
         lambda: _per_dataset(frame, _standard_poor)),
        ("Rotated and human-like are best at larger factors, and similar",
         "they rank first and second (falls, then median error) at f = 2 and 4, median errors "
         "within 2x", lambda: _per_dataset(frame, _rotated_humanlike)),
        ("Standard-angled is best at f = 1", "it ranks first (falls, then median error) at f = 1",
         lambda: _per_dataset(frame, _angled_f1)),
        ("Longer horizons help (and 10-rotated is a little better than 20-rotated)",
         "falls and median error decrease from H = 5 to 10 to 20",
         lambda: _per_dataset(frame, _horizon)),
        ("Each configuration has favourable directions",
         "per configuration, the best and worst direction differ by >= 2x in median error",
         lambda: _per_dataset(frame, _directions)),
        ("PMPC beats MPC", "on the same cells, PMPC is more accurate in most runs that both "
         "balance and falls no more often", lambda: _pmpc_vs_mpc(frame)),
        ("beta < 1 is unstable, beta > 1 brings no gain",
         "PMPC, rotated, H = 20, f = 4, 18 tasks: beta < 1 falls more than beta = 1; beta > 1 "
         "is not 10 % more accurate and falls no less", lambda: _beta(frame)),
        ("Tables III and IV", "pacro's headline rows beside the report's numbers",
         lambda: _tables_iii_iv(frame)),
    ]  # fmt: skip
    out = []
    for title, criterion, check in claims:
        table, verdict = check()
        out.append(Claim(title, criterion, table, verdict))
    return out


def claims_markdown(claims: list[Claim], commands: list[str]) -> str:
    """The claims page."""
    lines = ["# The report's claims against pacro's sweeps", "",
             "Generated by `pacro sweep claims benchmarks/results/experiments` from the sweep "
             "folders beside this page, which these commands produced:", "",
             *[f"    {c}" for c in commands], "",
             "Falls: runs whose pendulum fell (tilt > 45 deg or unstable simulation). Median "
             "error: median position error of the runs that balanced (setpoints: last 0.6 s).",
             ""]  # fmt: skip
    lines += ["Known differences from the report's setup, which explain most of what does not "
              "reproduce:", "",
              "- The default preset uses the lab's torque limits (150, 125, 40, 60 N m), ten "
              "times below the report's model files (1500, 1250, 400, 600 N m; the `report` "
              "preset), and Barrett's COM-referenced inertias; the report preset reproduces "
              "the report's files, mistakes included.",
              "- The report tuned the cost weights per configuration; pacro uses one set for "
              "all four, so configuration rankings partly measure how well one set suits each.",
              "- `baseline` is the report's solving (full actuation with zero hinge bounds, "
              "up to 100 BoxFDDP iterations per solve); `fast` is pacro's real-time strategy "
              "(solves warm-started from the previous solution and a tenth of its "
              "regularisation that stop at "
              "convergence or at a deadline budget of 1 to 20 iterations, feedback gains "
              "between solves, plans with a 10 % torque margin, and on paths and in PMPC the "
              "smooth weights: a joint-acceleration cost about the plan's accelerations and "
              "lighter tilt weights).",
              "- Falls are counted at 45 deg tilt; the report judged a mean angle above 10 deg "
              "a crash and gave no fall counts.", ""]  # fmt: skip
    for i, c in enumerate(claims, 1):
        lines += [f"## {i}. {c.title}", "", f"Criterion: {c.criterion}.", "",
                  f"**Verdict:** {c.verdict}.", ""]  # fmt: skip
        if not c.table.empty:
            lines += [c.table.to_markdown(index=False, floatfmt=".3g"), ""]
    return "\n".join(lines)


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
