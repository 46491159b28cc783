"""pacro's controller and the robot stand-in as two processes on the wall clock (issue 34).

Run: python benchmarks/realtime.py [--duration 60] [--seeds 3] [--controllers lqr,mpc,pmpc]
[--tasks hold,headline,circle] [--load N] [--callbacks receive-thread|python-thread]
[--out benchmarks/results/realtime]  (resumable: a run folder with its row.json is reused)

``--load N`` runs N busy processes (normal priority, any core) beside both sides for the
whole measurement: what a loaded host does to the loops.

Per controller, task (hold, headline, circle looped) and seed: ``pacro robot`` and
``pacro serve`` under ``--rig lab``, each its own process (the robot started first, pinned to
core 0, the controller to core 1 where the machine has two), then the same run in process
(``pacro.control.run`` of the robot's resolved settings) for the tip error the simulation
predicts. Writes ``README.md`` (figures and the goals table) and ``realtime.json`` beside the
run folders (``runs/``: about 12 MB per run with every message's MCAP, not committed).
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from pacro._io import write_atomic
from pacro.control import load_settings, run
from pacro.experiments import host_probe_ms
from pacro.wire import CALLBACKS

ROOT = Path(__file__).resolve().parent.parent
TASKS = ("hold", "headline", "circle")
GOALS = {"tick_p99_ms": 0.5, "latency_p99_ms": 2.0, "missed_per_10k": 0.0, "estimator_ms": 0.2,
         "error_ratio": 0.2}


def _pinned(core: int) -> list[str]:
    return ["taskset", "-c", str(core)] if os.cpu_count() and os.cpu_count() > 1 and \
        subprocess.run(["which", "taskset"], capture_output=True).returncode == 0 else []


def _burn(until: float) -> None:  # pragma: no cover - a child process
    while time.monotonic() < until:
        sum(range(10000))


def one(controller: str, task: str, seed: int, duration: float, out: Path, port: int,
        callbacks: str = "receive-thread", solver_threads: int = 1) -> dict:  # fmt: skip
    """One pair of processes and the same run in process; reused when ``row.json`` exists."""
    if (out / "row.json").is_file():
        return json.loads((out / "row.json").read_text())
    row = _one(controller, task, seed, duration, out, port, callbacks, solver_threads)
    write_atomic(out / "row.json", json.dumps(row, indent=2))
    return row


def _legs(out: Path) -> dict:
    """Reading -> torque in three legs, per reading answered, on the machine's one clock."""
    dt = json.loads((out / "robot" / "summary.json").read_text())["settings"]["mpc"]["sim_dt"]
    with np.load(out / "robot" / "wall_clock.npz") as w, \
            np.load(out / "controller" / "controller.npz") as c:  # fmt: skip
        sent = w["sent"][np.round(c["t"] / dt).astype(int)]
        received, answered = c["received"], c["answered"]
    ok = np.isfinite(sent)

    def pct(x: np.ndarray) -> dict:
        return {"p50": float(np.median(x) * 1e3), "p99": float(np.percentile(x, 99) * 1e3)}

    return {"uplink_ms": pct((received - sent)[ok]),
            "controller_ms": pct((answered - received)[ok])}


def _one(controller: str, task: str, seed: int, duration: float, out: Path, port: int,
         callbacks: str, solver_threads: int) -> dict:  # fmt: skip
    common = ["--task", task, "--seed", str(seed), "--duration", str(duration), "--port",
              str(port), "--controller", controller, "--callbacks", callbacks]
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    robot = subprocess.Popen([*_pinned(0), sys.executable, "-m", "pacro.cli", "robot", *common,
                              "--out", str(out / "robot")], stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, text=True, env=env)
    while "listening" not in (line := robot.stdout.readline()):
        if not line and robot.poll() is not None:
            raise RuntimeError(f"robot did not start: {robot.stdout.read()}")
    serve = subprocess.Popen([*_pinned(1), sys.executable, "-m", "pacro.cli", "serve", *common,
                              "--out", str(out / "controller"), "--solver-threads",
                              str(solver_threads)], stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, text=True, env=env)
    r_out, _ = robot.communicate(timeout=duration + 300)
    s_out, _ = serve.communicate(timeout=120)
    write_atomic(out / "terminal.txt", r_out + "\n" + s_out)
    robot_json = json.loads((out / "robot" / "summary.json").read_text())
    served = json.loads((out / "controller" / "controller.json").read_text())
    task_obj, settings = load_settings(out / "robot" / "summary.json")
    sim = run(task_obj, settings)
    wall = robot_json["wall_clock"]
    return {"controller": controller, "task": task, "seed": seed, "outcome": wall["outcome"],
            "solves": served["solves"], "solve_ms": served["solve_ms"],
            "solver_threads": served.get("solver_threads"),
            "error_m": wall["run_position_error_m"],
            "sim_error_m": float(sim.metrics.run_position_error_m), "sim_outcome": sim.outcome,
            "missed_per_10k": wall["missed_per_10k"], "latency_ms": wall["latency_ms"],
            "robot_work_ms": wall["work_ms"], "tick_ms": served["tick_ms"],
            "estimator_ms": served["estimator_ms"], "safe_hold_share": wall["safe_hold_share"],
            "dropped_commands": {k: v for k, v in wall["dropped"].items() if k != "admitted"},
            "dropped_readings": served["dropped"], "skipped": served["skipped"],
            "middleware": {"robot": wall.get("middleware"),
                           "controller": served.get("middleware")}, **_legs(out)}


def page(rows: list[dict], command: str, probe: float, commit: str, load: int = 0,
         callbacks: str = "receive-thread") -> str:  # fmt: skip
    controllers = list(dict.fromkeys(r["controller"] for r in rows))
    tasks = list(dict.fromkeys(r["task"] for r in rows))
    lines = ["# Real time: the controller beside the robot stand-in, on the wall clock", "",
             f"Made by `{command}` at {commit}; host probe {probe:.3f} ms (calm ~0.10 ms). "
             "Under `--rig lab`. The robot stand-in pinned to core 0, the controller to core 1 "
             "(`taskset`), MPC's and PMPC's solver process beside it on core 1 at `nice` 10; "
             "the loops' threads ran under: " + ", ".join(
                 f"{side} {value}" for side, value in sorted({
                     (side, r["scheduling"][side]) for r in rows for side in r["scheduling"]}))
             + "; " + ", ".join(f"{side} {value}" for side, value in sorted({
                 (side, r["middleware"][side]) for r in rows for side in r["middleware"]}))
             + f". Received messages handed over on the {callbacks} (`--callbacks`); "
             + "Crocoddyl's threads in the solver process: " + ", ".join(sorted({
                 str(r.get("solver_threads")) for r in rows if r["solves"]})) + ". "
             + (f"**{load} busy processes** (normal priority, any core) ran beside both sides "
                "the whole time (`--load`): the issue's goals are for an idle machine. "
                if load else "")
             + "The circle is looped at the rig sweep's speed (4 turns "
             "per 6 s). In process: the same resolved settings by `pacro.control.run` (its "
             "computation delay drawn from the measured solve times). Reading -> torque is "
             "measured by the robot (reading sent, command received); its legs on the "
             "machine's one clock: uplink (sent -> the controller's receive callback) and the "
             "controller (callback -> torques sent: queue, estimator, policy, send); the rest "
             "is the way back.", "",
             "| controller | task | seed | outcome | tip error, wall clock [m] | in process [m] "
             "| tick p50 / p99 / max [ms] | reading -> torque p50 / p99 [ms] | uplink p50 / "
             "p99 [ms] | in the controller p50 / p99 [ms] | estimator p50 "
             "[ms] | solves p50 / p99 [ms] | missed per 10^4 | safe hold |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        t, lat, sv = r["tick_ms"], r["latency_ms"], r["solve_ms"]
        solves = f"{sv['p50']:.2f} / {sv['p99']:.2f}" if r["solves"] else "-"
        up, mine = r["uplink_ms"], r["controller_ms"]
        lines.append(f"| {r['controller']} | {r['task']} | {r['seed']} | {r['outcome']} | "
                     f"{r['error_m']:.3g} | {r['sim_error_m']:.3g} ({r['sim_outcome']}) | "
                     f"{t['p50']:.3f} / {t['p99']:.3f} / {t['max']:.2f} | {lat['p50']:.3f} / "
                     f"{lat['p99']:.3f} | {up['p50']:.3f} / {up['p99']:.3f} | "
                     f"{mine['p50']:.3f} / {mine['p99']:.3f} | "
                     f"{r['estimator_ms']['p50']:.3f} | {solves} | "
                     f"{r['missed_per_10k']:.1f} | {100 * r['safe_hold_share']:.2f} % |")
    goals = []
    for c in controllers:
        mine = [r for r in rows if r["controller"] == c]
        falls = sum(r["outcome"] != "balanced" for r in mine)
        tick = max(r["tick_ms"]["p99"] for r in mine)
        lat = max(r["latency_ms"]["p99"] for r in mine)
        missed = max(r["missed_per_10k"] for r in mine)
        goals += [(f"{c}: no fall", f"{falls} of {len(mine)} fell", falls == 0),
                  (f"{c}: tick p99 <= 0.5 ms", f"worst {tick:.3f} ms",
                   tick <= GOALS["tick_p99_ms"]),
                  (f"{c}: reading -> torque p99 <= 2 ms", f"worst {lat:.3f} ms",
                   lat <= GOALS["latency_p99_ms"]),
                  (f"{c}: 0 missed ticks per 10^4", f"worst {missed:.1f}", missed == 0)]
        for task in tasks:
            part = [r for r in mine if r["task"] == task]
            if not part:
                continue
            wall = np.mean([r["error_m"] for r in part])
            sim = np.mean([r["sim_error_m"] for r in part])
            d = abs(wall / sim - 1.0)
            goals.append((f"{c}, {task}: wall-clock tip error (mean of {len(part)} seeds) "
                          "within 20 % of the in-process simulation",
                          f"{wall:.3g} m against {sim:.3g} m ({100 * d:.0f} %)",
                          d <= GOALS["error_ratio"]))
        head = [r for r in mine if r["task"] == "headline" and r["solves"]]
        if head:
            med = float(np.median([r["solve_ms"]["p50"] for r in head]))
            goals.append((f"{c}: headline solve median <= 0.7 ms (H 20, f 4)", f"{med:.3f} ms",
                          med <= 0.7))
    est = float(np.median([r["estimator_ms"]["p50"] for r in rows]))
    goals.append(("estimator median <= 0.2 ms per step", f"{est:.3f} ms",
                  est <= GOALS["estimator_ms"]))
    lines += ["", "## Goals (issue 34, item 5)", "", "| goal | measured | verdict |",
              "|---|---|---|",
              *(f"| {g} | {m} | {'met' if ok else 'not met'} |" for g, m, ok in goals), ""]
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--controllers", default="lqr,mpc,pmpc")
    ap.add_argument("--tasks", default=",".join(TASKS))
    ap.add_argument("--load", type=int, default=0)
    ap.add_argument("--callbacks", choices=CALLBACKS, default=CALLBACKS[0])
    ap.add_argument("--solver-threads", type=int, default=1)
    ap.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "results" / "realtime")
    a = ap.parse_args()
    tasks = a.tasks.split(",")
    if not set(tasks) <= set(TASKS) or a.load < 0:
        ap.error(f"--tasks: some of {', '.join(TASKS)}; --load: a count >= 0")
    probe = host_probe_ms()
    commit = subprocess.run(["git", "rev-parse", "--short=8", "HEAD"], capture_output=True,
                            text=True, cwd=ROOT).stdout.strip() or "-"
    rows = []
    burners = [mp.get_context("spawn").Process(target=_burn, args=(time.monotonic() + 1e6,),
                                               daemon=True) for _ in range(a.load)]  # fmt: skip
    for b in burners:
        b.start()
    try:
        for controller in a.controllers.split(","):
            for task in tasks:
                for seed in range(a.seeds):
                    folder = a.out / "runs" / f"{controller}-{task}-{seed}"
                    rows.append(one(controller, task, seed, a.duration, folder,
                                    7447 + len(rows), a.callbacks,
                                    a.solver_threads))  # fmt: skip
                    time.sleep(0.5)
    finally:
        for b in burners:
            b.kill()
    command = "python benchmarks/realtime.py" + "".join(
        f" --{name} {value}" for name, value, default in (
            ("duration", f"{a.duration:g}", "60"), ("seeds", str(a.seeds), "3"),
            ("controllers", a.controllers, "lqr,mpc,pmpc"), ("tasks", a.tasks, ",".join(TASKS)),
            ("load", str(a.load), "0"), ("callbacks", a.callbacks, CALLBACKS[0]),
            ("solver-threads", str(a.solver_threads), "1"),
            ("out", str(a.out.relative_to(ROOT)) if a.out.is_relative_to(ROOT) else str(a.out),
             "benchmarks/results/realtime")) if value != default)
    for row in rows:  # what each side's loop ran under, from its own record
        folder = a.out / "runs" / f"{row['controller']}-{row['task']}-{row['seed']}"
        robot = json.loads((folder / "robot" / "summary.json").read_text())["wall_clock"]
        served = json.loads((folder / "controller" / "controller.json").read_text())
        row["scheduling"] = {"robot": robot.get("scheduling"),
                             "controller": served.get("scheduling")}
    write_atomic(a.out / "realtime.json", json.dumps(rows, indent=2))
    write_atomic(a.out / "README.md", page(rows, command, probe, commit, a.load, a.callbacks))
    print(f"wrote {a.out / 'README.md'}")


if __name__ == "__main__":
    main()
