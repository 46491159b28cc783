"""The report's claims, checked one by one against sweep records.

Every check is mechanical: a table computed with pandas from the records and a verdict from a
stated criterion. Measures: ``falls`` (runs whose pendulum fell, 45 deg), ``crashes`` (setpoint
runs that stayed up with a mean tilt above 10 deg over the window: the report's crash),
``failures`` (the two together) and ``median error`` (median position error of the runs that
balanced; medians, because a few near-falls dominate means).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from .._io import write_atomic
from ..exceptions import OutputError
from .grid import REPORT_SETPOINTS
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
    ("mpc", "baseline", "report"),  # the closest replication: the report's model and solving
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
    outcome = outcomes(frame)
    marked = frame.assign(fell_=outcome == "fell", crashed_=outcome == "crashed",
                          err=frame["position_error_m"].where(frame["status"] == "ok"))
    t = marked.groupby(by, sort=True).agg(
        runs=("key", "size"), falls=("fell_", "sum"), crashes=("crashed_", "sum"),
        median_error_m=("err", "median")
    ).reset_index().astype({"falls": int, "crashes": int})  # fmt: skip
    t.insert(t.columns.get_loc("median_error_m"), "failures", t["falls"] + t["crashes"])
    return t


def _report_setpoints(frame: pd.DataFrame) -> pd.Series:
    """Rows of the report's 18 setpoints (not the held-out grid's, nor other tasks)."""
    keys = set(REPORT_SETPOINTS)
    return pd.Series([(d, dist, o) in keys for d, dist, o in
                      zip(frame["direction"], frame["distance"], frame["orientation"],
                          strict=True)], index=frame.index)  # fmt: skip


def _exp1(frame: pd.DataFrame, controller: str, strategy: str, preset: str) -> pd.DataFrame:
    """Experiment 1 of one dataset: the report's setpoints, exact state, beta 1, pacro's PMPC."""
    return frame[(frame["task"] == "setpoint") & (frame["controller"] == controller)
                 & (frame["strategy"] == strategy) & (frame["preset"] == preset)
                 & (frame["beta"] == 1.0) & (frame["joint_noise"] == 0.0)
                 & (frame["pmpc_formulation"] == "pacro") & _report_setpoints(frame)]  # fmt: skip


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
    ok = f4["failures"] <= f1["failures"] and f4["median_error_m"] <= f1["median_error_m"]
    return t, ("holds" if ok else "does not hold") + (
        f" (f = 4: {int(f4['failures'])} failures, median {f4['median_error_m']:.2e} m; f = 1: "
        f"{int(f1['failures'])} failures, {f1['median_error_m']:.2e} m)")


def _ranking(part: pd.DataFrame, factors: tuple[int, ...]) -> pd.DataFrame:
    t = _summary(part[part["factor"].isin(factors)], ["configuration"])
    return t.sort_values(["failures", "median_error_m"]).reset_index(drop=True)


def _standard_poor(part: pd.DataFrame) -> tuple[pd.DataFrame, str]:
    t = _summary(part, ["configuration"]).set_index("configuration")
    worst_err = t["median_error_m"].fillna(math.inf).idxmax()  # none balanced: the worst
    most_falls = t["failures"].idxmax()
    hits = [worst_err == "standard", most_falls == "standard"]
    verdict = "holds" if all(hits) else "partly" if any(hits) else "does not hold"
    return t.reset_index(), (f"{verdict} (largest median error: {worst_err}; most failures: "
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
    mono = list(s["failures"]) == sorted(s["failures"], reverse=True)
    err = list(s["median_error_m"]) == sorted(s["median_error_m"], reverse=True)
    rot = _summary(part[part["configuration"] == "rotated"], ["horizon"]).set_index("horizon")
    r10, r20 = rot.loc[10], rot.loc[20]
    rot_text = (f"rotated H = 10: {int(r10['failures'])} failures, {r10['median_error_m']:.2e} "
                f"m vs H = 20: {int(r20['failures'])} failures, "
                f"{r20['median_error_m']:.2e} m")
    verdict = "holds" if mono and err else "partly" if mono or err else "does not hold"
    return t, (f"{verdict} (failures fall with H: {mono}; error falls with H: {err}; "
               f"{rot_text})")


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


def _pair(mpc: pd.DataFrame, pmpc: pd.DataFrame, scope: str, strategy: str, preset: str
          ) -> tuple[dict, str]:  # fmt: skip
    keys = ["configuration", "direction", "distance", "orientation", "horizon", "factor"]
    both = mpc.merge(pmpc, on=keys, suffixes=("_mpc", "_pmpc"))
    om = outcomes(both.rename(columns=lambda c: c.removesuffix("_mpc")))
    op = outcomes(both.rename(columns=lambda c: c.removesuffix("_pmpc")))
    fm, fp = int(om.isin(("fell", "crashed")).sum()), int(op.isin(("fell", "crashed")).sum())
    ok = both[(both["status_mpc"] == "ok") & (both["status_pmpc"] == "ok")]
    better = float((ok["position_error_m_pmpc"] < ok["position_error_m_mpc"]).mean()) \
        if len(ok) else math.nan  # fmt: skip
    row = {"strategy": strategy, "preset": preset, "scope": scope, "paired runs": len(both),
           "failures MPC": fm, "failures PMPC": fp, "both balanced": len(ok),
           "PMPC more accurate": f"{better:.0%}",
           "median error MPC": ok["position_error_m_mpc"].median(),
           "median error PMPC": ok["position_error_m_pmpc"].median()}  # fmt: skip
    holds = better > 0.5 and fp <= fm
    verdict = "holds" if holds else "partly" if better > 0.5 else "does not hold"
    return row, (f"{strategy}, {preset} preset, {scope}: {verdict} (PMPC more accurate in "
                 f"{better:.0%} of the runs both balance; failures {fp} vs {fm})")


def _pmpc_vs_mpc(frame: pd.DataFrame) -> tuple[pd.DataFrame, str]:
    rows, verdicts = [], []
    for strategy, preset in (("baseline", "report"), ("baseline", "default"),
                             ("fast", "default")):  # fmt: skip
        mpc = _exp1(frame, "mpc", strategy, preset)
        pmpc = _exp1(frame, "pmpc", strategy, preset)
        if len(mpc) < EXP1_RUNS or len(pmpc) < EXP1_RUNS:
            if len(mpc) or len(pmpc):
                verdicts.append(f"{strategy}, {preset} preset: incomplete ({len(mpc)} MPC and "
                                f"{len(pmpc)} PMPC of {EXP1_RUNS} runs each), not judged")
            continue
        for scope, sel in (("whole grid", slice(None)),
                           ("rotated, f = 4 (the report's scope)", None)):  # fmt: skip
            m, p = mpc, pmpc
            if sel is None:
                m = mpc[(mpc["configuration"] == "rotated") & (mpc["factor"] == 4)]
                p = pmpc[(pmpc["configuration"] == "rotated") & (pmpc["factor"] == 4)]
            row, verdict = _pair(m, p, scope, strategy, preset)
            rows.append(row)
            verdicts.append(verdict)
    return pd.DataFrame(rows), "; ".join(verdicts) or "not measured"


BINDING_SHARE = 0.01
"""The angle barrier binds in a beta study when it is active at >= 1 % of the online nodes
(the mean over its runs at beta < 1); below that, beta cannot change much and the claim is
untestable there."""


def _beta(frame: pd.DataFrame) -> tuple[pd.DataFrame, str]:
    part = frame[(frame["task"] == "setpoint") & (frame["controller"] == "pmpc")
                 & (frame["configuration"] == "rotated") & (frame["horizon"] == 20)
                 & (frame["factor"] == 4) & (frame["preset"] == "default")
                 & (frame["joint_noise"] == 0.0) & _report_setpoints(frame)]  # fmt: skip
    if part["beta"].nunique() < 2:
        return pd.DataFrame(), "not measured"
    verdicts, tables = [], []
    if "angle_barrier_active" not in part:
        part = part.assign(angle_barrier_active=math.nan)
    for (strategy, form), sub in part.groupby(["strategy", "pmpc_formulation"]):
        t = _summary(sub, ["beta"]).assign(strategy=strategy, formulation=form)
        share = sub.groupby("beta")["angle_barrier_active"].mean()
        t["barrier active"] = t["beta"].map(share)
        tables.append(t)
        s = t.set_index("beta")
        name = f"{strategy}, {form} formulation"
        if 1.0 not in s.index:
            continue
        one = s.loc[1.0]
        lower, higher = s[s.index < 1.0], s[s.index > 1.0]
        binding = lower["barrier active"].mean() if len(lower) else math.nan
        if not binding >= BINDING_SHARE:  # NaN (records without the share) included
            verdicts.append(f"{name}: untestable (the barrier is active at "
                            f"{binding:.1%} of the nodes at beta < 1)")  # fmt: skip
            continue
        unstable = bool((lower["failures"] > one["failures"]).all()) if len(lower) else None
        no_gain = bool((higher["median_error_m"] >= 0.9 * one["median_error_m"]).all()
                       and (higher["failures"] >= one["failures"]).all()) if len(higher) \
            else None  # fmt: skip
        verdicts.append(f"{name} (barrier active at {binding:.1%} of the nodes at beta < 1): "
                        f"beta < 1 fails more than beta = 1: {unstable}; beta > 1 no gain "
                        f"(error not 10 % lower, no fewer failures): {no_gain}")  # fmt: skip
    return pd.concat(tables, ignore_index=True), "; ".join(verdicts)


def _tables_iii_iv(frame: pd.DataFrame) -> tuple[pd.DataFrame, str]:
    rows = []
    for (task, controller), (pos, ang, solver) in REPORT_TABLES.items():
        sel = frame[(frame["task"] == task) & (frame["controller"] == controller)
                    & (frame["configuration"] == "rotated") & (frame["horizon"] == 20)
                    & (frame["factor"] == 4) & (frame["beta"] == 1.0)
                    & (frame["joint_noise"] == 0.0)
                    & (frame["pmpc_formulation"] == "pacro")]  # fmt: skip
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


def _holdout(frame: pd.DataFrame) -> tuple[pd.DataFrame, str]:
    """The held-out grid per strategy, controller and configuration (exact state)."""
    part = frame[(frame["task"] == "setpoint") & ~_report_setpoints(frame)
                 & (frame["joint_noise"] == 0.0) & (frame["beta"] == 1.0)
                 & (frame["pmpc_formulation"] == "pacro")]  # fmt: skip
    if part.empty:
        return pd.DataFrame(), "not measured"
    outcome = outcomes(part)
    t = _summary(part, ["strategy", "controller", "configuration"])
    missed = part.assign(m=outcome == "missed").groupby(
        ["strategy", "controller", "configuration"], sort=True)["m"].sum().to_numpy()
    t.insert(t.columns.get_loc("failures") + 1, "missed", missed.astype(int))
    totals = t.groupby(["strategy", "controller"])[["runs", "failures", "missed"]].sum()
    verdict = "; ".join(f"{s} {c}: {int(r.failures)} failures and {int(r.missed)} missed of "
                        f"{int(r.runs)} runs" for (s, c), r in totals.iterrows())  # fmt: skip
    return t, verdict


def check_claims(frame: pd.DataFrame) -> list[Claim]:
    """Check every claim of the report on the records."""
    crit_f = ("f = 4 has no more failures (falls + crashes, counted over the dataset's 216 "
              "runs per factor) and no larger median error of the balanced runs than f = 1")
    claims = [
        ("Factor 4 does not degrade the results", crit_f, lambda: _per_dataset(frame, _factor)),
        ("The standard configuration is poor (near a singularity)",
         "over the dataset's 162 runs per configuration, standard has the largest median error "
         "of the balanced runs and the most failures (falls + crashes)",
         lambda: _per_dataset(frame, _standard_poor)),
        ("Rotated and human-like are best at larger factors, and similar",
         "ranked by failures, then median error, over the 108 runs per configuration at f = 2 "
         "and 4: they rank first and second, their median errors within 2x",
         lambda: _per_dataset(frame, _rotated_humanlike)),
        ("Standard-angled is best at f = 1",
         "ranked by failures, then median error, over the 54 runs per configuration at f = 1: "
         "it ranks first", lambda: _per_dataset(frame, _angled_f1)),
        ("Longer horizons help (and 10-rotated is a little better than 20-rotated)",
         "over the 216 runs per horizon, failures and the median error decrease from H = 5 to "
         "10 to 20", lambda: _per_dataset(frame, _horizon)),
        ("Each configuration has favourable directions",
         "per configuration, the median errors of the balanced runs of the best and the worst "
         "direction (54 runs each) differ by >= 2x", lambda: _per_dataset(frame, _directions)),
        ("PMPC beats MPC",
         "runs paired by configuration, task, H and f: PMPC has the smaller error in more than "
         "half of the pairs where both balance, and no more failures (falls + crashes); judged "
         "on the whole grid (648 pairs) and on the report's scope, rotated at f = 4 (54 pairs)",
         lambda: _pmpc_vs_mpc(frame)),
        ("beta < 1 is unstable, beta > 1 brings no gain",
         "PMPC, rotated, H = 20, f = 4, the 18 tasks per beta, each formulation: where the "
         f"angle barrier binds (active at >= {BINDING_SHARE:.0%} of the online nodes at beta "
         "< 1), every beta < 1 has more failures than beta = 1, and no beta > 1 has a median "
         "error 10 % lower or fewer failures", lambda: _beta(frame)),
        ("Tables III and IV", "pacro's headline rows beside the report's numbers (one run each)",
         lambda: _tables_iii_iv(frame)),
        ("Held-out grid (pacro's check, not a claim of the report)",
         "per configuration 18 seeded reachable setpoints no rule was tuned on, H 10/20, f 2/4: "
         "failures (falls + crashes) and missed runs (balanced, error > 5 cm) per controller",
         lambda: _holdout(frame)),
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
             "Falls: runs whose pendulum fell (tilt > 45 deg or unstable simulation). "
             "Crashes: setpoint runs that stayed up with a mean tilt above 10 deg over the last "
             "0.6 s (the report's crash). Failures: both. Median error: median position error "
             "of the runs that balanced (setpoints: last 0.6 s). Every dataset is exact-state, "
             "beta 1 and pacro's PMPC formulation unless a claim says otherwise.",
             ""]  # fmt: skip
    lines += ["Known differences from the report's setup, which explain most of what does not "
              "reproduce:", "",
              "- The default preset uses the lab's torque limits (150, 125, 40, 60 N m), ten "
              "times below the report's model files (1500, 1250, 400, 600 N m; the `report` "
              "preset), and Barrett's inertias in the link frames; the report preset "
              "reproduces the report's files, mistakes included. The closest replication is "
              "the report preset with `--strategy baseline`.",
              "- The report tuned the cost weights per configuration; pacro uses one set for "
              "all four, so configuration rankings partly measure how well one set suits each.",
              "- `baseline` is the report's solving: full actuation with zero hinge bounds, up "
              "to 100 cold BoxFDDP iterations per solve at Crocoddyl's stopping threshold, "
              "each solve's torque held. `fast` is pacro's real-time strategy: solves "
              "warm-started from the previous solution and its last regularisation (divided "
              "by 10 between solves for plain MPC, kept for PMPC), stopping at a threshold of "
              "1e-3 or at a deadline budget of 1 to 20 iterations; penalised hinge inputs; a "
              "10 % torque margin; feedback gains between solves for PMPC and on paths (plain "
              "MPC on a setpoint holds each solve's torque); the smooth weights (a "
              "joint-acceleration cost about the plan's accelerations, lighter tilt weights) "
              "in PMPC and on paths; plain MPC on a path stretches the last half of its nodes.",
              "- pacro's PMPC adds a quadratic upright cost and a terminal pull towards the "
              "plan to the report's clipped angle barrier; `--pmpc-formulation report` drops "
              "both (claim 8 runs both).",
              "- Falls are counted at 45 deg tilt; the report gave no fall counts and judged a "
              "mean angle above 10 deg a crash, which the failures include.", ""]  # fmt: skip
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
