"""The checks of the report's claims on one experiment-1 dataset, each with its intervals.

A check takes a dataset's records (one controller, strategy and preset; a whole grid or a
sample of it) and returns its table and its verdict. The verdict word comes from the
estimates (``holds``, ``partly``, ``does not hold``); every comparison it rests on is given
with its 95 % interval, and a comparison whose interval reaches across the criterion's
boundary is named as not resolved: another draw of the runs could turn it.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from .grid import REPORT_SETPOINTS
from .outcomes import outcomes
from .rates import difference, interval_text, median_ratio, rate_text, ratio_of_medians

Interval = tuple[float, float, float]
REPORT_TABLES = {  # Table III / IV of the report: position error [m], angle [deg], solver [s]
    ("setpoint", "mpc"): (9.237e-2, 2.284e-1, 7.924),
    ("setpoint", "pmpc"): (7.065e-3, 4.298e-2, 6.011),
    ("circle", "pmpc"): (6.32e-3, None, 6.89),
    ("spiral", "pmpc"): (6.77e-3, None, 6.87),
}


def whole(frame: pd.DataFrame) -> pd.DataFrame:
    """The records of whole grids (not of a sampled draw)."""
    return frame[frame["sample"] == 0] if "sample" in frame else frame


def report_setpoints(frame: pd.DataFrame) -> pd.Series:
    """Rows of the report's 18 setpoints (not the held-out grid's, nor other tasks)."""
    keys = set(REPORT_SETPOINTS)
    return pd.Series([(d, dist, o) in keys for d, dist, o in
                      zip(frame["direction"], frame["distance"], frame["orientation"],
                          strict=True)], index=frame.index)  # fmt: skip


class Verdict:
    """Parts of a claim: each holds or not on its estimate, and is resolved or not."""

    def __init__(self) -> None:
        self.parts: list[tuple[str, bool, bool, str]] = []

    def below(self, name: str, value: Interval, bound: float, text: str) -> None:
        """The part holds when ``value`` is below ``bound`` (at or below for ``bound`` 0)."""
        x, lo, hi = value
        holds = x <= bound if bound == 0 else x < bound
        resolved = (hi < bound) if holds else (lo > bound)
        self.parts.append((name, bool(holds), bool(resolved), text))

    def above(self, name: str, value: Interval, bound: float, text: str) -> None:
        """The part holds when ``value`` is above ``bound``."""
        x, lo, hi = value
        holds = x > bound
        resolved = (lo > bound) if holds else (hi < bound)
        self.parts.append((name, bool(holds), bool(resolved), text))

    def fact(self, name: str, holds: bool, text: str) -> None:
        """A part without sampling doubt (or whose doubt another part carries)."""
        self.parts.append((name, bool(holds), True, text))

    def text(self) -> str:
        """``holds (...)``, ``partly (...)`` or ``does not hold (...)``, unresolved parts named."""
        held = [h for _, h, _, _ in self.parts]
        word = "holds" if all(held) else "partly" if any(held) else "does not hold"
        figures = "; ".join(t for _, _, _, t in self.parts)
        open_ = [n for n, _, r, _ in self.parts if not r]
        tail = (f"; not resolved by the 95 % intervals: {', '.join(open_)}" if open_
                else "; every part resolved by its 95 % interval")  # fmt: skip
        return f"{word} ({figures}{tail})"


def failed(part: pd.DataFrame) -> pd.Series:
    """Failures: falls and crashes."""
    return outcomes(part).isin(("fell", "crashed"))


def errors(part: pd.DataFrame) -> np.ndarray:
    """Position errors of the runs that balanced (status ok) [m]."""
    return part.loc[part["status"] == "ok", "position_error_m"].to_numpy(dtype=float)


def summary(part: pd.DataFrame, by: list[str]) -> pd.DataFrame:
    """Runs, falls, crashes, failures (with P(failure) and its interval), median error."""
    outcome = outcomes(part)
    marked = part.assign(fell_=outcome == "fell", crashed_=outcome == "crashed",
                         err=part["position_error_m"].where(part["status"] == "ok"))
    t = marked.groupby(by, sort=True).agg(
        runs=("key", "size"), falls=("fell_", "sum"), crashes=("crashed_", "sum"),
        median_error_m=("err", "median")
    ).reset_index().astype({"falls": int, "crashes": int})  # fmt: skip
    t.insert(t.columns.get_loc("median_error_m"), "failures", t["falls"] + t["crashes"])
    t.insert(t.columns.get_loc("median_error_m"), "P(failure)",
             [rate_text(k, n) for k, n in zip(t["failures"], t["runs"], strict=True)])
    return t


def _group(part: pd.DataFrame, column: str, value) -> pd.DataFrame:
    return part[part[column] == value]


def _fail_diff(a: pd.DataFrame, b: pd.DataFrame) -> Interval:
    return difference(int(failed(a).sum()), len(a), int(failed(b).sum()), len(b))


def _err_ratio(a: pd.DataFrame, b: pd.DataFrame) -> Interval:
    return ratio_of_medians(errors(a), errors(b))


def _paired_ratio(a: pd.DataFrame, b: pd.DataFrame) -> Interval:
    """Median over the tasks both balanced of ``a``'s error over ``b``'s, with its interval."""
    task = ["direction", "distance", "orientation"]
    both = a[a["status"] == "ok"].merge(b[b["status"] == "ok"], on=task, suffixes=("_a", "_b"))
    return median_ratio(both["position_error_m_a"].to_numpy(),
                        both["position_error_m_b"].to_numpy())  # fmt: skip


def _iv(value: Interval, fmt: str = ".2f") -> str:
    return interval_text(value, fmt)


def factor(part: pd.DataFrame) -> tuple[pd.DataFrame, str]:
    """F = 4 has no more failures and no larger median error than f = 1."""
    t = summary(part, ["factor"])
    f4, f1 = _group(part, "factor", 4), _group(part, "factor", 1)
    v = Verdict()
    v.below("failures", _fail_diff(f4, f1), 0,
            f"P(failure) f = 4 minus f = 1: {_iv(_fail_diff(f4, f1))}")
    v.below("error", _err_ratio(f4, f1), 1,
            f"median error f = 4 / f = 1: {_iv(_err_ratio(f4, f1), '.3g')}")
    return t, v.text()


def _rank(part: pd.DataFrame) -> pd.DataFrame:
    t = summary(part, ["configuration"])
    return t.sort_values(["failures", "median_error_m"]).reset_index(drop=True)


def standard_poor(part: pd.DataFrame) -> tuple[pd.DataFrame, str]:
    """Standard has the largest median error and the most failures."""
    t = summary(part, ["configuration"]).set_index("configuration")
    others = t.drop(index="standard")
    worst_err = others["median_error_m"].fillna(math.inf).idxmax()
    most_fail = others["failures"].idxmax()
    std = _group(part, "configuration", "standard")
    v = Verdict()
    if not errors(std).size:
        v.fact("error", True, "nothing balanced in standard")
    else:
        r = _err_ratio(std, _group(part, "configuration", worst_err))
        v.above("error", r, 1, f"median error standard / {worst_err} (the next largest): "
                f"{_iv(r, '.3g')}")  # fmt: skip
    d = _fail_diff(std, _group(part, "configuration", most_fail))
    v.above("failures", d, 0, f"P(failure) standard minus {most_fail} (the next most): "
            f"{_iv(d)}")  # fmt: skip
    return t.reset_index(), v.text()


def rotated_humanlike(part: pd.DataFrame) -> tuple[pd.DataFrame, str]:
    """At f = 2 and 4, rotated and human-like rank first and second, within 2x in error."""
    sub = part[part["factor"].isin((2, 4))]
    t = _rank(sub)
    order = list(t["configuration"])
    pair = ("rotated", "human-like")
    v = Verdict()
    top = set(order[:2]) == set(pair)
    third = order[2]
    worse_of_pair = max(pair, key=order.index)
    r3 = _err_ratio(_group(sub, "configuration", third),
                    _group(sub, "configuration", worse_of_pair))  # fmt: skip
    v.fact("ranking", top, f"ranked {', '.join(order)}")
    if top:
        v.above("third", r3, 1, f"median error {third} (third) / {worse_of_pair}: "
                f"{_iv(r3, '.3g')}")  # fmt: skip
    r = _err_ratio(_group(sub, "configuration", "rotated"),
                   _group(sub, "configuration", "human-like"))  # fmt: skip
    x, lo, hi = r
    similar = 0.5 <= x <= 2
    v.parts.append(("similar", similar, (0.5 <= lo and hi <= 2) if similar else
                    (hi < 0.5 or lo > 2), f"median error rotated / human-like: "
                    f"{_iv(r, '.3g')} (within 2x: {similar})"))  # fmt: skip
    return t, v.text()


def angled_f1(part: pd.DataFrame) -> tuple[pd.DataFrame, str]:
    """At f = 1, standard-angled ranks first."""
    sub = part[part["factor"] == 1]
    t = _rank(sub)
    order = list(t["configuration"])
    v = Verdict()
    if order[0] == "standard-angled":
        r = _err_ratio(_group(sub, "configuration", order[1]),
                       _group(sub, "configuration", "standard-angled"))  # fmt: skip
        v.above("ranking", r, 1, f"best: standard-angled; median error {order[1]} (second) / "
                f"standard-angled: {_iv(r, '.3g')}")  # fmt: skip
    else:
        r = _err_ratio(_group(sub, "configuration", "standard-angled"),
                       _group(sub, "configuration", order[0]))  # fmt: skip
        v.below("ranking", r, 1, f"best: {order[0]}; median error standard-angled / "
                f"{order[0]}: {_iv(r, '.3g')}")  # fmt: skip
    return t, v.text()


def horizon(part: pd.DataFrame) -> tuple[pd.DataFrame, str]:
    """Failures and the median error decrease from H = 5 to 10 to 20."""
    t = summary(part, ["horizon"])
    v = Verdict()
    for short, long in ((5, 10), (10, 20)):
        a, b = _group(part, "horizon", long), _group(part, "horizon", short)
        d, r = _fail_diff(a, b), _err_ratio(a, b)
        v.below(f"failures H {short}-{long}", d, 0,
                f"P(failure) H = {long} minus H = {short}: {_iv(d)}")
        v.below(f"error H {short}-{long}", r, 1,
                f"median error H = {long} / H = {short}: {_iv(r, '.3g')}")
    rot = part[part["configuration"] == "rotated"]
    r = _err_ratio(_group(rot, "horizon", 10), _group(rot, "horizon", 20))
    text = v.text()
    return t, f"{text}; rotated, median error H = 10 / H = 20: {_iv(r, '.3g')}"


def directions(part: pd.DataFrame) -> tuple[pd.DataFrame, str]:
    """Per configuration, the best and the worst direction differ by >= 2x in median error."""
    t = summary(part, ["configuration", "direction"])
    piv = t.pivot(index="configuration", columns="direction", values="median_error_m")
    filled = piv.fillna(math.inf)  # a direction where nothing balanced is the worst
    best, worst = filled.idxmin(axis=1), filled.idxmax(axis=1)
    v, spreads = Verdict(), []
    for config in piv.index:
        sub = part[part["configuration"] == config]
        r = _err_ratio(_group(sub, "direction", worst[config]),
                       _group(sub, "direction", best[config]))  # fmt: skip
        spreads.append(interval_text(r, ".3g"))
        if math.isinf(filled.loc[config, worst[config]]):
            v.fact(config, True, f"{config}: nothing balanced towards {worst[config]}")
            continue
        x, lo, hi = r
        v.parts.append((config, x >= 2, lo >= 2 if x >= 2 else hi < 2,
                        f"{config}: {worst[config]} / {best[config]} {_iv(r, '.3g')}"))
    out = piv.assign(**{"best direction": best, "worst / best median error": spreads})
    return out.reset_index(), v.text()


def pmpc_vs_mpc_unpaired(mpc: pd.DataFrame, pmpc: pd.DataFrame, name: str
                         ) -> tuple[dict, str]:  # fmt: skip
    """PMPC's median error below MPC's and no more failures, on independent samples."""
    r, d = _err_ratio(pmpc, mpc), _fail_diff(pmpc, mpc)
    v = Verdict()
    v.below("error", r, 1, f"unpaired (each controller's cells are drawn apart), {len(pmpc)} "
            f"PMPC runs: median error PMPC / MPC {_iv(r, '.3g')}")  # fmt: skip
    v.below("failures", d, 0, f"P(failure) PMPC minus MPC {_iv(d)}")
    row = {"dataset": name, "pairing": "unpaired", "runs MPC": len(mpc), "runs PMPC": len(pmpc),
           "P(failure) MPC": rate_text(int(failed(mpc).sum()), len(mpc)),
           "P(failure) PMPC": rate_text(int(failed(pmpc).sum()), len(pmpc)),
           "P(failure) PMPC - MPC": _iv(d), "median error MPC": np.median(errors(mpc)),
           "median error PMPC": np.median(errors(pmpc)),
           "median error PMPC / MPC": _iv(r, ".3g")}  # fmt: skip
    return row, v.text()



BINDING_SHARE = 0.01
"""The angle barrier binds in a beta study when it is active at >= 1 % of the online nodes
(the mean over its runs at beta < 1); below that, beta cannot change much and the claim is
untestable there."""


def beta(frame: pd.DataFrame) -> tuple[pd.DataFrame, str]:
    part = frame[(frame["task"] == "setpoint") & (frame["controller"] == "pmpc")
                 & (frame["configuration"] == "rotated") & (frame["horizon"] == 20)
                 & (frame["factor"] == 4) & (frame["preset"] == "default")
                 & (frame["joint_noise"] == 0.0) & report_setpoints(frame)]  # fmt: skip
    if part["beta"].nunique() < 2:
        return pd.DataFrame(), "no beta study below the folder"
    verdicts, tables = [], []
    if "angle_barrier_active" not in part:
        part = part.assign(angle_barrier_active=math.nan)
    for (strategy, form), sub in part.groupby(["strategy", "pmpc_formulation"]):
        if sub["beta"].nunique() < 2:  # a headline run at beta 1 alone is no beta study
            continue
        t = summary(sub, ["beta"]).assign(strategy=strategy, formulation=form)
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
        figures = []
        at_one = sub[sub["beta"] == 1.0]
        for b in sorted(x for x in s.index if x != 1.0):
            other = sub[sub["beta"] == b]
            figures.append(f"beta {b:g}: P(failure) minus beta 1 "
                           f"{_iv(_fail_diff(other, at_one))}, median error / beta 1 "
                           f"{_iv(_paired_ratio(other, at_one), '.3g')}")  # fmt: skip
        verdicts.append(f"{name} (barrier active at {binding:.1%} of the nodes at beta < 1): "
                        f"beta < 1 fails more than beta = 1: {unstable}; beta > 1 no gain "
                        f"(error not 10 % lower, no fewer failures): {no_gain} "
                        f"({'; '.join(figures)})")  # fmt: skip
    return pd.concat(tables, ignore_index=True), "\n".join(verdicts)


def tables_iii_iv(frame: pd.DataFrame) -> tuple[pd.DataFrame, str]:
    rows = []
    for (task, controller), (pos, ang, solver) in REPORT_TABLES.items():
        sel = whole(frame)
        sel = sel[(sel["task"] == task) & (sel["controller"] == controller)
                  & (sel["configuration"] == "rotated") & (sel["horizon"] == 20)
                  & (sel["factor"] == 4) & (sel["beta"] == 1.0) & (sel["joint_noise"] == 0.0)
                  & (sel["pmpc_formulation"] == "pacro")]  # fmt: skip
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
        return t, "no headline run below the folder"
    ok = t[t["status"] == "ok"]
    within = int((ok["position error [m]"] <= ok["report position error [m]"]).sum())
    return t, (f"{within} of {len(t)} rows balance with a position error at or below the "
               f"report's")
