"""``index.html``: one self-contained page per run (summary, plots, video, settings)."""

from __future__ import annotations

import base64
import html
import json
import os
from pathlib import Path

from .._io import write_atomic
from .folder import load_run

_SUMMARY_ROWS = (
    ("task", "task"), ("position error [m]", "position_error_m"),
    ("angle error [deg]", "angle_error_deg"),
    ("position error, whole run [m]", "run_position_error_m"),
    ("angle error, whole run [deg]", "run_angle_error_deg"),
    ("outcome", "outcome"), ("fell", "fell"), ("reason", "reason"),
    ("solver time [s]", "solver_time_s"), ("solves", "solves"),
    ("per-solve median [s]", "solve_time_median_s"), ("per-solve max [s]", "solve_time_max_s"),
    ("iterations per solve", "iterations_mean"), ("deadline misses", "deadline_misses"),
    ("real-time factor", "real_time_factor"), ("preplan time [s]", "preplan_time_s"),
    ("wall time [s]", "wall_time_s"),
)  # fmt: skip

_SCRIPT = """
window.pacroErrors = [];
window.addEventListener("error", e => {
  window.pacroErrors.push(String(e.message));
  if (document.body) document.body.dataset.errors = String(window.pacroErrors.length);
});
document.addEventListener("DOMContentLoaded", () => {
  const v = document.querySelector("video");
  document.body.dataset.errors = String(window.pacroErrors.length);
  const state = s => { document.body.dataset.video = s; };
  if (!v) { state("none"); return; }
  state("loading");
  v.addEventListener("timeupdate", () => { if (v.currentTime > 0) state("playing"); });
  v.addEventListener("error", () => state("error"));
  v.muted = true;
  v.play().catch(err => state("blocked: " + err));
});
"""

_STYLE = """
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 1100px; color: #222; }
table { border-collapse: collapse; margin: 1em 0; }
td, th { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: left; }
img, video { max-width: 100%; display: block; margin: 0.5em 0; }
pre { background: #f5f5f5; padding: 1em; overflow-x: auto; }
.fell { color: #b00; font-weight: bold; }
"""


def _fmt(value) -> str:
    if isinstance(value, float):
        return f"{value:.4g}"
    return html.escape(str(value))


def _task(s: dict) -> str:
    """The task and its settings; a log's file by its name, not the machine's path."""
    settings = {k: (Path(v).name if k in ("log", "reference") and isinstance(v, str) else v)
                for k, v in s.get("task_settings", {}).items() if v is not None}  # fmt: skip
    return f"{s.get('task', '')} " + ", ".join(f"{k}={v}" for k, v in settings.items())


def _heading(s: dict, cfg: dict, duration: float) -> tuple[str, str]:
    """The page's title and its first line, for a simulated run or a real log."""
    task = _task(s).strip()
    mpc = cfg.get("mpc") or {}
    if not mpc:  # a real robot's log (pacro log import)
        log = s.get("log", {})
        return (f"pacro log: {task} - {cfg.get('configuration', '')}",
                f"{log.get('format', '')} log of {log.get('rows', '?')} rows, "
                f"{duration:.3g} s.")  # fmt: skip
    strategy = cfg.get("strategy") or mpc.get("strategy", "")
    return (f"pacro run: {task} - {cfg.get('controller', '')} ({strategy}), "
            f"{cfg.get('configuration', '')}",
            f"H = {mpc.get('horizon')}, f = {mpc.get('factor')}, preset "
            f"{cfg.get('preset')}, {duration:.3g} s simulated.")  # fmt: skip


def _setup_rows(cfg: dict) -> list[tuple[str, str]]:
    """Rows for the plant, the sensing and the estimator, where they differ from exact."""
    rows = []
    plant = {k: v for k, v in (cfg.get("plant") or {}).items()
             if v is not None and not (k == "torque_scale" and v == 1.0)
             and not (k == "torque_bias" and v == 0.0) and k != "sample"}  # fmt: skip
    rows.append(("plant", ", ".join(f"{k}={v}" for k, v in plant.items()) or "the planner's"))
    sample = (cfg.get("plant") or {}).get("sample")
    if sample:
        def four(key):
            return " / ".join(f"{v:.3g}" for v in sample[key])
        rows.append(("plant drawn", f"from {sample['source']}, seed {sample['seed']}: damping "
                     f"{four('damping')} N m s/rad, Coulomb {four('coulomb')} N m, armature "
                     f"{four('armature')} kg m^2, offset {four('offset')} N m, pendulum mass "
                     f"x{sample['pendulum_mass_scale']:.3f}"))  # fmt: skip
    sensing = cfg.get("sensing") or {}
    if sensing:
        markers = sensing.get("markers")
        parts = [f"joint noise {sensing.get('joint_noise', 0):g} rad"]
        if markers:
            parts.append(f"motion capture: {markers} markers at "
                         f"{sensing.get('pendulum_rate_hz') or 120:g} Hz, "
                         f"{1e3 * (sensing.get('pendulum_latency_s') or 0):g} ms late, "
                         f"{1e3 * (sensing.get('marker_noise') or 0):g} mm noise")  # fmt: skip
        elif sensing.get("pendulum_rate_hz"):
            parts.append(f"hinges read at {sensing['pendulum_rate_hz']:g} Hz")
        exact = not markers and not any(sensing.get(k) for k in (
            "joint_noise", "encoder_resolution", "velocity_filter_hz", "pendulum_rate_hz",
            "pendulum_latency_s", "estimator"))  # fmt: skip
        rows.append(("sensing", "exact state" if exact else "; ".join(parts)))
        estimator = sensing.get("estimator") or ("ekf" if markers else "none")
        if estimator != "none":
            rows.append(("estimator", f"{estimator}, friction modelled: "
                         f"{sensing.get('estimator_friction') or 'none'}, compensation "
                         f"{'on' if sensing.get('compensate_disturbance', True) else 'off'}"))
    dist = cfg.get("disturbances") or {}
    mpc = cfg.get("mpc") or {}
    delays = [f"actuation {dist.get('delay_steps', 0)} steps"] if dist else []
    if mpc:
        measured = "drawn from " + mpc["delay_distribution"] if mpc.get("delay_distribution") \
            else "measured"  # fmt: skip
        delays.append("computation " + (measured if mpc.get("measured_delay") else
                                        f"{mpc.get('compute_delay', 0)} steps"))
    if delays:
        rows.append(("delays", ", ".join(delays)))
    if dist.get("pushes"):
        rows.append(("pushes", str(len(dist["pushes"]))))
    return rows


def _data_uri(path: Path, mime: str) -> str:
    return f"data:{mime};base64," + base64.b64encode(path.read_bytes()).decode()


def _wall_clock_value(value) -> str:
    """A wall-clock figure: percentiles as p50 / p99 / max, counts by name, events listed."""
    if isinstance(value, dict):
        return ", ".join(f"{html.escape(str(k))} {_fmt(v)}" for k, v in value.items())
    if isinstance(value, list):
        return "<br>".join(html.escape(" ".join(map(str, e))) for e in value) or "none"
    return _fmt(value)


def write_run_page(folder: str | os.PathLike) -> Path:
    """Write ``FOLDER/index.html`` from the files of a run folder (all embedded).

    Raises:
        ModelFileError: Not a run folder.
    """
    run = load_run(folder)
    s = run.summary
    cfg = s.get("settings", {})
    title, lead = _heading(s, cfg, run.duration)
    rows = []
    for label, key in _SUMMARY_ROWS:
        value = _task(s) if key == "task" else s.get(key)
        if value is None or value == "":
            continue
        cls = ' class="fell"' if key == "fell" and value else ""
        rows.append(f"<tr><th>{label}</th><td{cls}>{_fmt(value)}</td></tr>")
    rows += [f"<tr><th>{label}</th><td>{html.escape(value)}</td></tr>"
             for label, value in _setup_rows(cfg)]  # fmt: skip
    parts = [f"<h1>{html.escape(title)}</h1>", f"<p>{html.escape(lead)}</p>",
             "<table>" + "".join(rows) + "</table>"]  # fmt: skip
    if isinstance(s.get("wall_clock"), dict):  # a wall-clock run (pacro robot --out)
        parts.append("<h2>Wall clock</h2><table>" + "".join(
            f"<tr><th>{html.escape(k)}</th><td>{_wall_clock_value(v)}</td></tr>"
            for k, v in s["wall_clock"].items()) + "</table>")  # fmt: skip
    video = run.folder / "run.mp4"
    if video.is_file():
        parts.append("<h2>Video</h2><video controls autoplay muted loop playsinline "
                     f'src="{_data_uri(video, "video/mp4")}"></video>')  # fmt: skip
    plots = sorted(run.folder.glob("*.png"))
    if plots:
        parts.append("<h2>Plots</h2>")
        parts += [f'<img alt="{html.escape(p.stem)}" src="{_data_uri(p, "image/png")}">'
                  for p in plots]  # fmt: skip
    parts.append("<h2>Settings</h2><pre>" + html.escape(json.dumps(cfg, indent=2)) + "</pre>")
    page = ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>{html.escape(title)}</title><style>{_STYLE}</style>"
            f"<script>{_SCRIPT}</script></head><body>\n" + "\n".join(parts)
            + "\n</body></html>\n")  # fmt: skip
    out = run.folder / "index.html"
    write_atomic(out, page)
    return out
