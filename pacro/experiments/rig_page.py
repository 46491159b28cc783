"""The rig sweep's page: the lab's conditions per task and controller, against issue 24's goals.

Reads the records of ``pacro sweep rig`` (:func:`~pacro.experiments.rig.rig_grid`) and writes
``README.md`` beside them: the goals with the figure that judges each, the latency scan, the
computation-delay scan, experiment 1 under the preset, the estimator's own errors and cost,
and where the lab's hardware controller (``lqr``) beats MPC and where not.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd

from .outcomes import with_outcomes
from .rig import RIG_COMPUTE_DELAYS, RIG_LATENCIES, rig_fields
from .store import ResultStore

GOALS = {  # name -> bound; the report's exact-state figures and the lab's LQR in simulation
    "hold_error_m": 5.8e-4, "hold_tilt_deg": 0.2, "headline_m": 7.07e-3, "circle_m": 6.32e-3,
    "spiral_m": 6.77e-3, "exp1_failures": 15, "torque_rate_nm": 1.0,
    "estimator_angle_deg": 0.05, "estimator_ms": 0.2,
}  # fmt: skip
_FAIL = ("fell", "crashed", "failed")
SINGULAR_HINGES = {"human-like": 88.8}
"""Configurations whose second hinge sits near 90 deg [deg] (hinge angles near singular)."""
_TASKS = ("hold", "headline", "circle", "spiral")
_JOINTS = [f"torque_rate_nm.j{i}" for i in range(1, 5)]


def _task_name(row: pd.Series) -> str:
    if row["task"] != "setpoint":
        return str(row["task"])
    if row["configuration"] != "rotated" or row["direction"] != "x" or row["orientation"] != -1:
        return "exp1"
    return {0.0: "hold", 0.1: "headline"}.get(float(row["distance"]), "exp1")


def rig_frame(store: ResultStore) -> pd.DataFrame:
    """The records with their outcome, a task name and the rig condition they belong to."""
    return derive(with_outcomes(store.load()))


def derive(frame: pd.DataFrame) -> pd.DataFrame:
    """The columns the page groups by: task name, preset latency and delay, max torque rate."""
    if frame.empty:
        return frame
    base = rig_fields()
    frame = frame.assign(name=frame.apply(_task_name, axis=1))
    frame["preset_latency"] = np.isclose(frame["pendulum_latency_s"].astype(float),
                                         float(base["pendulum_latency_s"]))  # fmt: skip
    frame["preset_delay"] = frame["compute_delay"].astype(str) == str(base["compute_delay"])
    frame["max_torque_rate"] = frame[_JOINTS].astype(float).max(axis=1)
    return frame


def _cell(part: pd.DataFrame, column: str = "run_position_error_m") -> str:
    if part.empty:
        return "-"
    bad = int(part["outcome"].isin(_FAIL).sum())
    mean = part[column].astype(float).mean()
    return f"{mean:.2e} ({bad}/{len(part)} failed)" if bad else f"{mean:.2e}"


def _pivot(rows: str, values: list, controllers: list[str],
           column: str = "position_error_m") -> str:  # fmt: skip
    lines = [f"| {rows} | " + " | ".join(controllers) + " |",
             "|---|" + "---|" * len(controllers)]  # fmt: skip
    for value, part in values:
        cells = [_cell(part[part["controller"] == c], column) for c in controllers]
        lines.append(f"| {value} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _verdict(value: float, bound: float) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "not measured"
    return "met" if value <= bound else "not met"


def goal_rows(frame: pd.DataFrame) -> list[tuple[str, str, str, str]]:
    """(goal, bound, measured, verdict) for every goal the sweep can judge."""
    at = frame[frame["preset_latency"] & frame["preset_delay"]]
    rows = []
    for c in ("pmpc", "mpc", "lqr"):
        mine = at[at["controller"] == c]
        if mine.empty:
            continue
        hold = mine[mine["name"] == "hold"]
        if not hold.empty:
            err = hold["run_position_error_m"].astype(float).mean()
            tilt = hold["run_angle_error_deg"].astype(float).mean() \
                if "run_angle_error_deg" in hold else float("nan")  # fmt: skip
            rows.append((f"{c}: hold, whole-run tip error (mean of {len(hold)} seeds)",
                         f"<= {GOALS['hold_error_m']:.2e} m", f"{err:.2e} m",
                         _verdict(err, GOALS["hold_error_m"])))  # fmt: skip
            rows.append((f"{c}: hold, whole-run mean tilt", f"<= {GOALS['hold_tilt_deg']} deg",
                         f"{tilt:.3f} deg", _verdict(tilt, GOALS["hold_tilt_deg"])))  # fmt: skip
        for name, key, column in (("headline", "headline_m", "position_error_m"),
                                  ("circle", "circle_m", "position_error_m"),
                                  ("spiral", "spiral_m", "position_error_m")):  # fmt: skip
            part = mine[mine["name"] == name]
            if part.empty:
                continue
            err = part[column].astype(float).mean()
            bad = int(part["outcome"].isin(_FAIL).sum())
            rows.append((f"{c}: {name}, tip error (report's window; mean of {len(part)})",
                         f"<= {GOALS[key]:.2e} m, no fall or crash",
                         f"{err:.2e} m, {bad} failed",
                         "met" if err <= GOALS[key] and not bad else "not met"))  # fmt: skip
        rates = mine[mine["name"].isin(_TASKS)]["max_torque_rate"].astype(float)
        if not rates.empty:
            rows.append((f"{c}: smooth, max over tasks and joints of mean abs dtau",
                         f"<= {GOALS['torque_rate_nm']} N m/step", f"{rates.max():.2f} N m/step",
                         _verdict(rates.max(), GOALS["torque_rate_nm"])))  # fmt: skip
    late = frame[(frame["controller"] == "pmpc") & (frame["name"] == "headline")
                 & np.isclose(frame["pendulum_latency_s"].astype(float), 0.02)
                 & frame["preset_delay"]]  # fmt: skip
    if not late.empty:
        err = late["position_error_m"].astype(float).mean()
        bad = int(late["outcome"].isin(_FAIL).sum())
        rows.append((f"pmpc: headline at 20 ms latency (mean of {len(late)})",
                     f"<= {GOALS['headline_m']:.2e} m", f"{err:.2e} m, {bad} failed",
                     "met" if err <= GOALS["headline_m"] and not bad else "not met"))  # fmt: skip
    exp1 = at[(at["task"] == "setpoint") & (at["noise_seed"] == 0)
              & (at["distance"].astype(float) > 0)]  # fmt: skip
    two = exp1[exp1["controller"].isin(["mpc", "pmpc"])]
    if not two.empty:
        bad = int(two["outcome"].isin(_FAIL).sum())
        rows.append((f"experiment 1 under the preset: falls + crashes, mpc and pmpc "
                     f"({len(two)} runs)", f"<= {GOALS['exp1_failures']}", str(bad),
                     _verdict(float(bad), GOALS["exp1_failures"])))  # fmt: skip
    est = at[at["estimator_angle_rms_deg"].notna()] if "estimator_angle_rms_deg" in at else at[:0]
    if not est.empty:
        ok = est[~est["outcome"].isin(_FAIL)]
        cost = est["estimator_step_median_ms"].astype(float).median()
        probe = est["host_probe_ms"].astype(float).median()
        bound = f"<= {GOALS['estimator_angle_deg']} deg"
        if "estimator_direction_rms_deg" in ok and ok["estimator_direction_rms_deg"].notna().all():
            e = ok["estimator_direction_rms_deg"].astype(float)
            rows.append((f"estimator: pole direction RMS error, per axis (mean of {len(ok)} "
                         "runs that did not fail)", bound, f"{e.mean():.3f} deg",
                         _verdict(e.mean(), GOALS["estimator_angle_deg"])))  # fmt: skip
        else:  # records from before the direction metric: hinge angles, singular ones apart
            regular = ok[~ok["configuration"].isin(SINGULAR_HINGES)]
            e = regular["estimator_angle_rms_deg"].astype(float)
            rows.append((f"estimator: hinge angle RMS error (mean of {len(regular)} runs that "
                         "did not fail, configurations with regular hinge angles)", bound,
                         f"{e.mean():.3f} deg", _verdict(e.mean(), GOALS["estimator_angle_deg"])))
            for conf in sorted(set(ok["configuration"]) & set(SINGULAR_HINGES)):
                e = ok[ok["configuration"] == conf]["estimator_angle_rms_deg"].astype(float)
                rows.append((f"estimator, {conf}: hinge angle RMS error (mean, median of "
                             f"{len(e)}; the second hinge at {SINGULAR_HINGES[conf]} deg, where "
                             "the first is ill-defined: not an error of the pole's direction)",
                             bound, f"{e.mean():.3f}, {e.median():.3f} deg",
                             "not judged on hinge angles"))  # fmt: skip
        rows.append(("estimator: median cost per 2 ms step (median of runs; host probe "
                     f"{probe:.2f} ms)", f"<= {GOALS['estimator_ms']} ms", f"{cost:.3f} ms",
                     _verdict(cost, GOALS["estimator_ms"])))  # fmt: skip
    return rows


def _lqr_lines(frame: pd.DataFrame) -> list[str]:
    at = frame[frame["preset_latency"] & frame["preset_delay"] & frame["name"].isin(_TASKS)]
    out = []
    for name in _TASKS:
        part = at[at["name"] == name]
        by = {c: part[part["controller"] == c] for c in ("mpc", "pmpc", "lqr")}
        mpcs = [c for c in ("mpc", "pmpc") if not by[c].empty]
        if by["lqr"].empty or not mpcs:
            continue
        column = "run_position_error_m" if name == "hold" else "position_error_m"
        err = {c: p[column].astype(float).mean() for c, p in by.items() if not p.empty}
        bad = {c: int(p["outcome"].isin(_FAIL).sum()) for c, p in by.items() if not p.empty}
        best = min(mpcs, key=lambda c: (bad[c], err[c]))
        beats = (bad[best], err[best]) < (bad["lqr"], err["lqr"])
        out.append(f"- {name}: {best} {err[best]:.2e} m ({bad[best]} failed) against lqr "
                   f"{err['lqr']:.2e} m ({bad['lqr']} failed): "
                   + ("MPC beats the lab's controller." if beats
                      else "the lab's controller is at least as good."))  # fmt: skip
    return out


def _estimator_table(frame: pd.DataFrame) -> str:
    at = frame[frame["preset_latency"] & frame["preset_delay"] & frame["name"].isin(_TASKS)]
    lines = ["| task | controller | hinge angle RMS [deg] | pole direction RMS [deg] | "
             "hinge rate RMS [deg/s] | median cost [ms/step] | runs |",
             "|---|---|---|---|---|---|---|"]  # fmt: skip
    for name in _TASKS:
        for c in ("mpc", "pmpc", "lqr"):
            p = at[(at["name"] == name) & (at["controller"] == c)]
            if p.empty or "estimator_angle_rms_deg" not in p:
                continue
            direction = (p["estimator_direction_rms_deg"].astype(float).mean()
                         if "estimator_direction_rms_deg" in p else float("nan"))
            shown = "-" if math.isnan(direction) else f"{direction:.3f}"
            lines.append(f"| {name} | {c} | {p['estimator_angle_rms_deg'].astype(float).mean():.3f}"
                         f" | {shown}"
                         f" | {p['estimator_rate_rms_deg_s'].astype(float).mean():.2f} | "
                         f"{p['estimator_step_median_ms'].astype(float).median():.3f} | "
                         f"{len(p)} |")  # fmt: skip
    return "\n".join(lines)


def _preset_text() -> str:
    """The preset's conditions, from the preset itself (the page never restates them)."""
    base = rig_fields()
    extra = dict(base.get("settings", ()))
    return (f"Preset `--rig lab`: {base['markers']} markers at {base['pendulum_rate_hz']:g} Hz, "
            f"{1e3 * base['marker_noise']:g} mm marker noise, "
            f"{1e3 * base['pendulum_latency_s']:g} ms frame latency, {base['joint_noise']:g} rad "
            f"joint noise, the plant drawn per seed (`--plant-uncertainty "
            f"{extra.get('plant_uncertainty')}`), the controller's model `--friction "
            f"{extra.get('friction')}`, torques {base['delay_steps']} step(s) late, computation "
            f"delay {base['compute_delay']}, the estimator `{base['estimator']}` (with the "
            f"{base['estimator_friction']} friction in its model) and its disturbance "
            "compensation.")


def render_rig_page(frame: pd.DataFrame, commands: list[str]) -> str:
    """The page's Markdown from the sweep's records."""
    controllers = [c for c in ("mpc", "pmpc", "lqr") if c in set(frame["controller"])]
    fps = frame["provenance.fingerprint"].fillna("unknown").value_counts()
    probe = frame["host_probe_ms"].astype(float)
    out = ["# The lab's rig in simulation (`pacro sweep rig`)", "",
           "Made by: " + "; ".join(f"`{c}`" for c in commands) + ".", "",
           f"{len(frame)} runs. Code fingerprint(s): "
           + ", ".join(f"`{k}` ({v})" for k, v in fps.items())
           + f". Host probe median {probe.median():.3f} ms (calm host ~0.10 ms).", "",
           _preset_text(), "Judged on the true state. Tip errors: the report's window "
           "(setpoints: last 0.6 s; paths: whole run), hold: whole run.",
           "", "## Goals (issue 24)", "", "| goal | bound | measured | verdict |",
           "|---|---|---|---|"]  # fmt: skip
    out += [f"| {g} | {b} | {m} | {v} |" for g, b, m, v in goal_rows(frame)]
    base = rig_fields()
    out += ["", f"## Latency scan (computation delay {base['compute_delay']})", "",
            "Mean tip error over seeds (hold: whole run; others: the report's window); "
            "failures (fell, crashed, failed) counted.", ""]
    scan = frame[frame["preset_delay"] & frame["name"].isin(_TASKS)]
    for name in _TASKS:
        part = scan[scan["name"] == name]
        if part.empty:
            continue
        values = [(f"{1e3 * lat:g} ms", part[np.isclose(part["pendulum_latency_s"].astype(float),
                                                        lat)]) for lat in RIG_LATENCIES]
        column = "run_position_error_m" if name == "hold" else "position_error_m"
        out += [f"### {name}", "", _pivot("latency", values, controllers, column), ""]
    head = frame[(frame["name"] == "headline") & frame["preset_latency"]]
    if not head.empty:
        values = [(f"{d} steps", head[head["compute_delay"].astype(str) == str(d)])
                  for d in RIG_COMPUTE_DELAYS]  # fmt: skip
        out += [f"## Computation delay (headline, {1e3 * base['pendulum_latency_s']:g} ms "
                "latency)", "",
                _pivot("delay", values, controllers), ""]
    exp1 = frame[frame["preset_latency"] & frame["preset_delay"] & (frame["task"] == "setpoint")
                 & (frame["noise_seed"] == 0) & (frame["distance"].astype(float) > 0)]  # fmt: skip
    if not exp1.empty:
        lines = ["| configuration | " + " | ".join(controllers) + " |",
                 "|---|" + "---|" * len(controllers)]  # fmt: skip
        for conf in sorted(set(exp1["configuration"])):
            cells = []
            for c in controllers:
                p = exp1[(exp1["configuration"] == conf) & (exp1["controller"] == c)]
                counts = p["outcome"].value_counts()
                cells.append(", ".join(f"{k} {counts[k]}" for k in
                                       ("balanced", "missed", "crashed", "fell", "failed")
                                       if k in counts))  # fmt: skip
            lines.append(f"| {conf} | " + " | ".join(cells) + " |")
        out += ["## Experiment 1 under the preset (18 setpoints, H 20, f 4, seed 0)", "",
                *lines, ""]
    out += ["## The estimator (preset conditions)", "",
            "Errors of the estimate the controller read, against MuJoCo's truth, over each run;"
            " cost: wall time of the estimator's work per 2 ms step. The pole direction's error"
            " (per axis, free of the hinges' parametrisation) is recorded by runs made since it"
            " was added; '-' where the records predate it.", "",
            _estimator_table(frame), "", "## MPC against the lab's hardware controller", "",
            *(_lqr_lines(frame) or ["(no lqr rows)"]), ""]
    return "\n".join(out)


def write_rig_page(store: ResultStore) -> Path | None:
    """Write ``README.md`` of a rig sweep folder (None when it holds no records)."""
    frame = rig_frame(store)
    if frame.empty:
        return None
    path = Path(store.root) / "README.md"
    path.write_text(render_rig_page(frame, store.commands()) + "\n")
    return path
