"""``index.html``: one self-contained page per run (summary, plots, video, settings)."""

from __future__ import annotations

import base64
import html
import json
import os
from pathlib import Path

from .._io import write_atomic
from .video import load_run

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


def _data_uri(path: Path, mime: str) -> str:
    return f"data:{mime};base64," + base64.b64encode(path.read_bytes()).decode()


def write_run_page(folder: str | os.PathLike) -> Path:
    """Write ``FOLDER/index.html`` from the files of a run folder (all embedded).

    Raises:
        ModelFileError: Not a run folder.
    """
    run = load_run(folder)
    s = run.summary
    task = f"{s.get('task', '')} " + ", ".join(f"{k}={v}" for k, v in
                                              s.get("task_settings", {}).items())  # fmt: skip
    cfg = s.get("settings", {})
    mpc = cfg.get("mpc", {})
    title = (f"pacro run: {task.strip()} - {cfg.get('controller', '')} "
             f"({mpc.get('strategy', '')}), {cfg.get('configuration', '')}")  # fmt: skip
    rows = []
    for label, key in _SUMMARY_ROWS:
        value = task if key == "task" else s.get(key)
        if value is None or value == "":
            continue
        cls = ' class="fell"' if key == "fell" and value else ""
        rows.append(f"<tr><th>{label}</th><td{cls}>{_fmt(value)}</td></tr>")
    parts = [f"<h1>{html.escape(title)}</h1>",
             f"<p>H = {mpc.get('horizon')}, f = {mpc.get('factor')}, preset "
             f"{html.escape(str(cfg.get('preset')))}, {run.duration:.3g} s simulated.</p>",
             "<table>" + "".join(rows) + "</table>"]  # fmt: skip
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
