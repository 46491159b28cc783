"""The real WAM's logs beside pacro's simulation of the same tasks: one page.

Run: python benchmarks/real.py [--jobs 2]

1. Imports the lab's two logs (``pacro log import``): the lab's figures computed its way, and
   pacro's own (the reference relative to the nominal tip, its start in the log estimated).
2. Compares the logged torques with the model's (``pacro validate-log``) and identifies
   friction, armature and offsets on the tracking log, tested on the hold
   (``pacro identify``): ``results/real/params.json``.
3. Simulates both tasks under ``--rig lab`` with the rig's pendulum and the identified
   parameters in the plant, from each log's first sample, by PMPC, MPC and LQR (the CLI
   commands are on the page). Run folders go to ``results/real/runs/`` (not committed; the
   script reuses a folder whose summary exists).
4. Writes ``results/real/README.md`` with tip traces and torques, real beside simulated.
"""

from __future__ import annotations

import argparse
import json
import shlex
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

from pacro._io import write_atomic
from pacro.logs import EXAMPLES, ImportSettings, measure_log, read_log
from pacro.logs.dynamics import compare
from pacro.logs.identify import identify, residual_by_motion, residual_rms
from pacro.models import LAB_PENDULUM

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "benchmarks" / "results" / "real"
HOLD = EXAMPLES["hold"].log  # the lab's logs, shipped with pacro (pacro.logs.examples)
TRACK = EXAMPLES["eight"].log
REF = EXAMPLES["eight"].reference
CONTROLLERS = ("pmpc", "mpc", "lqr")
NOISY = "lqr-1cm"  # the LQR again with the rig's expected marker error (rig.md: up to 1 cm)
RUNS = (*CONTROLLERS, NOISY)
SAMPLE = 0.008  # the rig's control period: torque rates are per 8 ms sample [s]
PENDULUM = (f"--pendulum-length {LAB_PENDULUM['pendulum_length']} --pendulum-mass "
            f"{LAB_PENDULUM['pendulum_mass']} --pendulum-radius {LAB_PENDULUM['pendulum_radius']}")


def rel(path: Path) -> str:
    try:
        return str(path.relative_to(ROOT))
    except ValueError:
        return str(Path("..") / path.relative_to(ROOT.parent))


def sim_commands(params: Path) -> dict[tuple[str, str], str]:
    # --friction: the identified armature also in the planner's model (the lab's planner had
    # it too; with it in the plant only PMPC falls within 2 s of the hold); the planner
    # models no damping or Coulomb friction. --plant-friction: the plant gets the file's
    # damping and Coulomb friction too (without it the rig preset's own identified friction
    # wins in the plant, as in this page's versions before issue 33).
    common = (f"--config lab --rig lab {PENDULUM} --friction {rel(params)} "
              f"--plant-friction {rel(params)}")
    cmds = {}
    for ctl in CONTROLLERS:
        cmds["hold", ctl] = (f"pacro run-setpoint --distance 0 --duration 40 {common} "
                             f"--controller {ctl} --start-from example:hold")
        cmds["tracking", ctl] = (f"pacro run-trajectory --reference example:eight --format "
                                 f"lab-wam --loops 4 {common} --controller {ctl} "
                                 f"--start-from example:eight")
    for task in ("hold", "tracking"):
        cmds[task, NOISY] = cmds[task, "lqr"] + " --marker-noise 0.01"
    return cmds


def _same_code(folder: Path) -> bool:
    """The folder's run was made by this code (a preset's meaning changes with the code)."""
    from pacro._provenance import provenance

    here = provenance()
    try:
        made = json.loads((folder / "summary.json").read_text())["provenance"]
    except (OSError, ValueError, KeyError):
        return False
    return not here["git_dirty"] and made.get("fingerprint") == here["fingerprint"]


def run_sim(cmd: str, folder: Path) -> dict:
    # A folder is reused only for the command that made it, at this code version.
    made_by = folder / "command.txt"
    fresh = (folder / "summary.json").is_file() and made_by.is_file() and \
        made_by.read_text() == cmd and _same_code(folder)  # fmt: skip
    if not fresh:
        args = shlex.split(cmd) + ["--out", str(folder), "--no-plots"]
        done = subprocess.run(args, cwd=ROOT, stdout=subprocess.DEVNULL)
        if done.returncode not in (0, 1):  # 1: the run fell, its data are saved
            raise RuntimeError(f"{cmd}: exit {done.returncode}")
        made_by.write_text(cmd)
    summary = json.loads((folder / "summary.json").read_text())
    with np.load(folder / "run.npz") as data:
        arrays = {k: data[k] for k in ("t", "tau", "tip", "tip_target", "angle_deg")}
    return {"summary": summary, **arrays}


def friction_text(sims: dict) -> str:
    """Which friction each simulated plant and planner had, read from the runs' summaries."""
    seen: dict[tuple, list[str]] = {}
    for (task, ctl), s in sorted(sims.items()):
        st = s["summary"]["settings"]
        key = (st["plant"]["friction"] or st["model"]["friction"] or "none",
               st["model"]["friction"] or "none")
        seen.setdefault(key, []).append(f"{task} {ctl}")
    parts = [f"plant friction `{p}`, planner's model `{m}`: {', '.join(runs)}"
             for (p, m), runs in seen.items()]
    return "As the runs' summaries record it: " + "; ".join(parts) + "."


def per_sample_rate(t: np.ndarray, tau: np.ndarray) -> list[float]:
    """Mean |delta tau| per 8 ms: a simulation's torques taken every 8 ms, as the rig sent them
    (the real log's rate is per logged sample, as the lab published it)."""
    step = max(1, int(round(SAMPLE / float(t[1] - t[0]))))
    return np.abs(np.diff(tau[::step], axis=0)).mean(axis=0).tolist()


def open_loop_divergence(log, run, friction: str, limit: float = 0.05) -> float:
    """Seconds until MuJoCo, fed the logged torques open loop from the log's first sample,
    puts the tip ``limit`` m from the logged tip (what a rollout-based fit such as
    ``mujoco.sysid`` has to work with on a closed-loop log of an unstable pole)."""
    import mujoco

    from pacro.logs import LogModel
    from pacro.models import load_mujoco

    m = load_mujoco(LogModel(friction=friction).params())
    d = mujoco.MjData(m)
    d.qpos[:] = run.record.q[0]
    d.qvel[:4] = log.v[0]
    tip = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "pendulum_tip")
    dt = m.opt.timestep
    for k in range(int(log.duration / dt)):
        t = k * dt
        d.ctrl[:] = [np.interp(t, log.t, log.tau[:, j]) for j in range(4)]
        mujoco.mj_step(m, d)
        logged = [np.interp(t + dt, log.t, run.record.tip[:, i]) for i in range(3)]
        if np.linalg.norm(d.site_xpos[tip] - logged) > limit:
            return t + dt
    return log.duration


def fig_path(name: str) -> Path:
    return OUT / f"{name}.png"


def plot_task(task: str, real, sims: dict) -> list[str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = []
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.8))
    rec = real.record
    for ax, (a, b) in zip(axes, ((0, 1), (0, 2)), strict=True):
        target = rec.tip_target - real.nominal_tip
        ax.plot(target[:, a], target[:, b], "k--", lw=0.8, label="reference")
        tip = rec.tip - real.nominal_tip
        ax.plot(tip[:, a], tip[:, b], lw=0.7, label="real (lab LQR)")
        for ctl, s in sims.items():
            p0 = s["tip_target"][0]
            ax.plot(s["tip"][:, a] - p0[a], s["tip"][:, b] - p0[b], lw=0.7, label=f"sim {ctl}")
        ax.set_xlabel(f"{'xyz'[a]} - nominal [m]")
        ax.set_ylabel(f"{'xyz'[b]} - nominal [m]")
        ax.set_aspect("equal", adjustable="datalim")
    axes[0].legend(fontsize=8)
    fig.suptitle(f"{task}: tip, pacro's world, relative to the nominal tip")
    fig.tight_layout()
    names.append(_save(fig, f"{task}_tip"))
    fig, axes = plt.subplots(4, 1, figsize=(10, 8), sharex=True)
    for j, ax in enumerate(axes):
        ax.plot(rec.t, rec.tau[:, j], lw=0.6, label="real (lab LQR)")
        for ctl, s in sims.items():
            ax.plot(s["t"], s["tau"][:, j], lw=0.6, label=f"sim {ctl}")
        ax.set_ylabel(f"tau{j + 1} [N m]")
    axes[0].legend(fontsize=7, ncol=4)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(f"{task}: arm torques (pacro's joint convention)")
    fig.tight_layout()
    names.append(_save(fig, f"{task}_torques"))
    return names


def _save(fig, name: str) -> str:
    import io

    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    plt.close(fig)
    write_atomic(fig_path(name), buf.getvalue())
    return f"{name}.png"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2, help="simulations at a time")
    args = ap.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    hold_log, track_log = read_log(HOLD), read_log(TRACK)
    hold = measure_log(hold_log)
    track = measure_log(track_log, ImportSettings(reference=str(REF)))
    lab4 = measure_log(track_log, ImportSettings(reference=str(REF), loops=4))
    ident = identify([track_log])
    params = OUT / "params.json"
    tests = {}
    for name, fr in (("none", "none"), ("identified", "identified"), ("params.json", ident.params)):
        tests[name] = {"hold": residual_rms(hold_log, fr),
                       "tracking": residual_rms(track_log, fr)}
    held_out = {k: {"rms_nm": v["hold"][0], "per_joint_nm": list(v["hold"][1])}
                for k, v in tests.items()}  # fmt: skip
    write_atomic(params, ident.document(tests={"example:hold": held_out}))
    comparisons = {(task, fr): compare(log, friction=fr)
                   for task, log in (("hold", hold_log), ("tracking", track_log))
                   for fr in ("none", "identified", str(params))}  # fmt: skip
    cmds = sim_commands(params)
    runs = OUT / "runs"
    with ThreadPoolExecutor(args.jobs) as pool:
        futures = {key: pool.submit(run_sim, cmd, runs / f"{key[0]}_{key[1]}")
                   for key, cmd in cmds.items()}  # fmt: skip
        sims = {key: f.result() for key, f in futures.items()}
    from pacro.logs import check_corrections

    corrections = check_corrections([track_log])
    diverge = {task: open_loop_divergence(log, run, str(params)) for task, log, run in
               (("hold", hold_log, hold), ("tracking", track_log, track))}  # fmt: skip
    split = {name: residual_by_motion(hold_log, fr) for name, fr in
             (("none", "none"), ("params.json", ident.params))}  # fmt: skip
    write_page(hold, track, lab4, ident, tests, comparisons, cmds, sims, params, split, diverge,
               corrections)  # fmt: skip
    print(f"wrote {OUT / 'README.md'}")


FIGURES_MISSED = ("not met: both are 100x the published figures, as the lab's script itself "
                  "gives (explained below)")


def goal_lines(hold, track, sims, tests) -> list[str]:
    pub = hold.lab_figures["published"]
    within = [abs(hold.lab_figures["hold_m"] / pub["hold"] - 1) <= 0.05,
              abs(track.lab_figures["tracking_m"] / pub["tracking"] - 1) <= 0.05]
    base, mine = tests["none"]["hold"][0], tests["params.json"]["hold"][0]
    rows = ["| goal | figure | verdict |", "|---|---|---|",
            f"| the lab's two figures within 5 % | hold {hold.lab_figures['hold_m']:.4e} m, "
            f"tracking {track.lab_figures['tracking_m']:.4e} m, against {pub['hold']:.4e} and "
            f"{pub['tracking']:.4e} m | {'met' if all(within) else FIGURES_MISSED} |",
            f"| identified model: held-out RMS residual 2x below the default model's | "
            f"{base:.3g} -> {mine:.3g} N m ({base / mine:.2f}x) | "
            f"{'met' if base / mine >= 2 else 'not met: sticking joints (below)'} |"]
    for ctl in CONTROLLERS:
        m = sims["tracking", ctl]["summary"]
        err = m["run_position_error_m"]
        verdict = ("fell" if m["fell"] else "met, and the stretch (< 3.63e-3 m)" if err < 3.633e-3
                   else "met" if err < 3.227e-2 else "not met")  # fmt: skip
        rows.append(f"| simulated tracking of the lab's eight below the real LQR's 3.23e-2 m, "
                    f"{ctl} | {err:.3g} m | {verdict} |")
    return rows


def _versions(sims) -> str:
    """The simulations' code version (commit and package fingerprint), as one sentence."""
    made = [s["summary"].get("provenance", {}) for s in sims.values()]
    commits = sorted({str(p.get("git_commit", "?"))[:8] for p in made})
    prints = sorted({str(p.get("fingerprint", "?")) for p in made})
    return (f" Simulations at code version {', '.join(commits)} (package fingerprint "
            f"{', '.join(prints)}).")


def _row(name: str, err, run_err, tilt, ranges, rates) -> str:
    rng = " / ".join(f"{lo:.3g}..{hi:.3g}" for lo, hi in ranges)
    return (f"| {name} | {err:.4g} | {run_err:.4g} | {tilt:.3g} | {rng} | "
            + " / ".join(f"{r:.3g}" for r in rates) + " |")


def write_page(hold, track, lab4, ident, tests, comparisons, cmds, sims, params, split,
               diverge, corrections) -> None:  # fmt: skip
    from pacro.logs.corrections import format_corrections
    from pacro.logs.identify import BLOCK_S, BOOTSTRAP

    pub = hold.lab_figures["published"]
    q = hold.log.q
    drift = " / ".join(f"{v:.3f}" for v in q.std(axis=0)) + " rad"
    corr13 = float(np.corrcoef(q[:, 0], q[:, 2])[0, 1])
    pivot_std = " / ".join(f"{v:.3f}" for v in hold.record.pivot.std(axis=0))
    lines = [
        "<!-- produced by `python benchmarks/real.py` -->", "",
        "# The real WAM's logs beside pacro's simulation", "",
        "The lab's logs (shipped with pacro: `example:hold`, `example:eight`; CC BY 4.0, "
        "Wolf, Klink, Ploeger, TU "
        "Darmstadt 2023) read by `pacro log import`, checked with `pacro validate-log`, "
        "identified with `pacro identify`, and the same tasks simulated under `--rig lab`."
        + _versions(sims), "",
        "## Goals", "",
        *goal_lines(hold, track, sims, tests), "",
        "## The lab's two figures", "",
        "| figure | published | pacro, computed the lab's way | pacro's own figure |",
        "|---|---|---|---|",
        f"| hold, mean tip error over 40 s | {pub['hold']:.4e} m | "
        f"{hold.lab_figures['hold_m']:.4e} m | {hold.run_position_error_m:.4e} m |",
        f"| tracking, mean tip error | {pub['tracking']:.4e} m | "
        f"{lab4.lab_figures['tracking_m']:.4e} m ({lab4.lab_figures['tracking_samples']} "
        f"samples, 48 s) | {track.position_error_m:.4e} m (reference from "
        f"{track.reference_start_s:.2f} s, {track.loops} plays) |", "",
        "Neither published figure is reproduced within 5 %; both are off by exactly a factor "
        "of 100 in the same direction, while their digits come back:",
        "- **Hold.** The lab's script, on its own model, prints 4.9225e-02 m "
        "(`python benchmarks/lab_script_figures.py`); pacro's kinematics give "
        f"{hold.lab_figures['hold_m']:.4e} m (pacro's hinges sit 2.25 cm higher above the "
        "wrist than the lab model's). The report's 4.9225e-4 m is the script's 4.9225e-2 with "
        "the exponent changed by two.",
        "- **Tracking.** The script prints 3.2270e+00 m; pacro's kinematics placed in the lab's "
        f"world give {lab4.lab_figures['tracking_m']:.4e} m. The report's 3.2270e-2 m is again "
        "the script's digits two decades down. The figure itself measures nothing: the script "
        "compares the tip (at z = 3.2 m in the lab's world) with reference offsets that start "
        "at (0, 0, 0). Measured against the nominal tip plus the reference, started where it "
        f"fits (t = {track.reference_start_s:.2f} s) and played as long as the log runs "
        f"({track.loops} times), the real LQR tracked the eight at "
        f"{track.position_error_m:.3g} m.",
        "- **Frames.** The logged J1 turns the other way from pacro's (pacro follows the "
        "report's files, J1 about -z; Barrett and the lab, +z) and the lab's world is "
        "pacro's rotated +90 deg about z. With both mapped (`pacro.models.CONVENTIONS"
        "['lab-wam']`) pacro's forward kinematics equal the lab model's exactly (tested), "
        "the torque ranges match the lab's published ones (J1's sign flipped), and the pivot's "
        "acceleration follows g x the pole's lean on the same axes (table below). Without them "
        "it does not, and the naive tip wanders: that was the puzzle. The tip does wander on "
        f"the rig: the hold's real tip error is {hold.run_position_error_m:.3g} m because the "
        f"arm drifts (joint std J1..J4 {drift}; J1 and J3 correlate {corr13:.2f}) and its tip "
        f"with it (pivot std x, y, z {pivot_std} m), with the pole balanced (mean tilt "
        f"{hold.run_angle_error_deg:.2f} deg).", "",
        "## Real beside simulated", "",
        "Simulated under `--rig lab` with the rig's pendulum (hinges to tip 0.4675 m, 0.103 kg) "
        "and `params.json` (`--friction` and `--plant-friction`: damping, Coulomb friction and "
        "armature in the plant, the armature also in the planner's model, which cannot take "
        "friction), from each log's first sample. " + friction_text(sims) + " The tip error "
        "is over each run's window: the real hold's whole log, the real tracking while the "
        "reference plays, a simulated hold's last 0.6 s (as "
        "every setpoint) and a simulated tracking's whole run. Torque rates: per logged sample "
        "(about 8 ms) for the real runs, every 8 ms for the simulated ones. The last row of "
        "each table runs the LQR again with 1 cm of marker noise, the error the lab expected "
        "on the real system (the preset has its simulations' 1 mm).", "",
    ]  # fmt: skip
    for task, real in (("hold", hold), ("tracking", track)):
        lines += [f"### {task}", "",
                  "| run | tip error [m] | whole-run tip error [m] | mean tilt [deg] | "
                  "torque range J1..J4 [N m] | mean abs delta tau per 8 ms J1..J4 [N m] |",
                  "|---|---|---|---|---|---|",
                  _row("real (lab's LQR)", real.position_error_m, real.run_position_error_m,
                       real.angle_error_deg, real.torque_range_nm, real.torque_rate_nm)]
        for ctl in RUNS:
            s = sims[task, ctl]
            m = s["summary"]
            tau = s["tau"]
            status = " (fell)" if m["fell"] else ""
            label = "lqr, 1 cm marker noise" if ctl == NOISY else ctl
            lines.append(_row(f"sim {label}{status}", m["position_error_m"],
                              m["run_position_error_m"], float(np.mean(s["angle_deg"])),
                              list(zip(tau.min(axis=0), tau.max(axis=0), strict=True)),
                              per_sample_rate(s["t"], tau)))  # fmt: skip
        names = plot_task(task, real, {c: sims[task, c] for c in CONTROLLERS})
        lines += ["", *[f"![{n}]({n})" for n in names], "", "Commands:", "",
                  *[f"- `{cmds[task, c]}`" for c in RUNS], ""]  # fmt: skip
    lines += ["## The model against the arm (`pacro validate-log`)", "",
              "RMS of logged - model torque per joint [N m]; 4 Hz zero-lag low-pass.", "",
              "| log | friction in the model | J1 | J2 | J3 | J4 | all | gravity in the logged "
              "torques | frames: M, R^2 |", "|---|---|---|---|---|---|---|---|---|"]
    for (task, fr), c in comparisons.items():
        (a, b), (c2, d) = c.lean_gain
        label = "params.json" if fr.endswith(".json") else fr
        lines.append(f"| {task} | {label} | " + " | ".join(f"{j.rms_residual_nm:.3g}"
                     for j in c.joints) + f" | {c.rms_residual_nm:.3g} | "
                     f"{'included' if c.gravity_included else 'not included'} | "
                     f"[[{a:.2f}, {b:.2f}], [{c2:.2f}, {d:.2f}]], {c.lean_r2:.2f} |")
    base = tests["none"]["hold"][0]
    mine = tests["params.json"]["hold"][0]
    lines += ["", "## Identification (`pacro identify`, fitted on the tracking log)", "",
              f"95 % intervals: moving-block bootstrap, {BOOTSTRAP} refits, {BLOCK_S:g} s "
              "blocks.", "", "| parameter | J1 | J2 | J3 | J4 |", "|---|---|---|---|---|"]
    for name in ("damping", "coulomb", "armature", "offset"):
        cells = [f"{v:.3g} [{lo:.3g}, {hi:.3g}]" for v, (lo, hi) in
                 zip(getattr(ident.params, name), ident.ci95[name], strict=True)]
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    lines += ["", "Held-out test on the hold log, RMS residual over all joints: "
              f"pacro's model without friction {base:.3g} N m, with the lab's identified "
              f"friction {tests['identified']['hold'][0]:.3g} N m, with `params.json` "
              f"{mine:.3g} N m: {base / mine:.2f}x below the model without friction "
              f"(goal 2x: {'met' if base / mine >= 2 else 'not met'}). On the fitted "
              f"tracking log: {tests['none']['tracking'][0]:.3g} -> "
              f"{tests['params.json']['tracking'][0]:.3g} N m.", "",
              "Where the held-out residual stays: the hold's samples split by whether the "
              "joint moves (|v| > 0.05 rad/s) or sticks. A sticking joint's torque can be "
              "anything within its static friction, which no function of the velocity "
              "tells.", "",
              "| joint | share moving | moving: none -> params.json [N m] | "
              "still: none -> params.json [N m] |", "|---|---|---|---|"]
    for j in range(4):
        (mn, sn, share), (mp, sp, _) = split["none"][j], split["params.json"][j]
        lines.append(f"| J{j + 1} | {share:.2f} | {mn:.3g} -> {mp:.3g} ({mn / mp:.2f}x) | "
                     f"{sn:.3g} -> {sp:.3g} ({sn / sp:.2f}x) |")
    lines += ["A mount or payload correction (`pacro identify --corrections`: a base tilt and "
              "a wrist payload beside the joint parameters, 5-fold block cross-validation), "
              + format_corrections(corrections).removeprefix("corrections: ") + ".", ""]
    lines += ["Why a regression on the logged motion and not a rollout fit (`mujoco.sysid`): "
              "fed the logged torques open loop from the log's first sample, MuJoCo with "
              "`params.json` puts the tip 5 cm from the logged one after "
              f"{diverge['hold']:.2f} s (hold) and {diverge['tracking']:.2f} s (tracking); the "
              "logs are closed loop around an unstable pole.", ""]
    write_atomic(OUT / "README.md", "\n".join(lines) + "\n")


if __name__ == "__main__":
    sys.exit(main())
