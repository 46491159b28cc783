"""The lab's two published figures as its evaluation script computes them, on its own model.

Run: python benchmarks/lab_script_figures.py --lab-repo PATH

PATH is a clone (or bare mirror) of ``Flo-Wo/IP2-Pendulum-Acrobatics`` (commit 79525aff).
Its ``src/wam/metafiles/rot_wam_pend.urdf`` is read with the pole set to 0.374 m, as in its
``plots_real_system.py``; the computation follows that script's description (no code of it is
used): the hinge angles that put the logged world direction into its pendulum base frame, the
tip of its model at them, then the hold's mean distance from the tip at (0, -1.3, 0, 1.3) and
the tracking's mean distance, on the reference's 8 ms base tiled 4 times, from the raw
reference. pacro's own computation of the same (``pacro log import``) is beside it. Writes
``benchmarks/results/lab_script_figures.{json,md}``.
"""

from __future__ import annotations

import argparse
import math
import re
import subprocess
import tempfile
from pathlib import Path

import numpy as np
import pinocchio as pin
from _record import record

from pacro.logs import ImportSettings, measure_log, read_log

DATA = Path(__file__).resolve().parents[2] / "shared" / "data" / "lab-real-wam"
URDF = "src/wam/metafiles/rot_wam_pend.urdf"
POLE = 0.374  # [m]


def lab_urdf(repo: Path) -> str:
    if (repo / URDF).is_file():
        text = (repo / URDF).read_text()
    else:
        text = subprocess.run(["git", "--git-dir", str(repo), "show", f"HEAD:{URDF}"],
                              check=True, capture_output=True, text=True).stdout
    mass = 2700 * math.pi * 0.005**2 * POLE  # its density and radius
    ixx = mass * (3 * 0.005**2 + POLE**2) / 12
    for key, value in (("pendulum_inertia_tensor_xx", ixx), ("pendulum_inertia_tensor_yy", ixx),
                       ("pendulum_inertia_tensor_zz", 0.5 * mass * 0.005**2),
                       ("pendulum_mass", mass), ("pendulum_length_full", POLE),
                       ("pendulum_length_half", POLE / 2)):  # fmt: skip
        text = text.replace(key, repr(value))
    return re.sub(r"<(visual|collision)>.*?</\1>", "", text, flags=re.S)  # no meshes needed


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lab-repo", type=Path, required=True)
    args = ap.parse_args()
    with tempfile.NamedTemporaryFile("w", suffix=".urdf") as f:
        f.write(lab_urdf(args.lab_repo))
        f.flush()
        model = pin.buildModelFromUrdf(f.name)
    data = model.createData()
    base = model.getFrameId("links/pendulum/base")
    tip_id = model.getFrameId("links/pendulum/pole_tip")

    def tip(q4: np.ndarray, d: np.ndarray) -> np.ndarray:
        pin.framesForwardKinematics(model, data, np.r_[q4, 0.0, 0.0])
        local = data.oMf[base].rotation.T @ d
        hinges = (-math.atan2(local[1], local[2]), math.atan2(local[0], math.hypot(*local[1:])))
        pin.framesForwardKinematics(model, data, np.r_[q4, hinges])
        return data.oMf[tip_id].translation.copy()

    pin.framesForwardKinematics(model, data, np.array([0.0, -1.3, 0.0, 1.3, 0.0, 0.0]))
    nominal = data.oMf[tip_id].translation.copy()
    hold = np.load(DATA / "stabilization" / "achieved_trajectory_vid1.npz")
    tips = np.array([tip(p[:4], p[4:]) for p in hold["pos"]])
    hold_m = float(np.linalg.norm(tips - nominal, axis=1).mean())
    track = np.load(DATA / "tracking" / "achieved_trajectory_looped.npz")
    ref = np.tile(np.load(DATA / "tracking" / "eight_trajectories.npz")["pos"][:, 0, :], (4, 1))
    t_ref = 0.008 * np.arange(ref.shape[0])
    tips = np.array([tip(p[:4], p[4:]) for p in track["pos"]])
    mask = t_ref <= track["ts"][-1]
    at = np.column_stack([np.interp(t_ref[mask], track["ts"], tips[:, i]) for i in range(3)])
    track_m = float(np.linalg.norm(at - ref[mask], axis=1).mean())
    ph = measure_log(read_log(DATA / "stabilization" / "achieved_trajectory_vid1.npz"))
    pt = measure_log(read_log(DATA / "tracking" / "achieved_trajectory_looped.npz"),
                     ImportSettings(reference=str(DATA / "tracking" / "eight_trajectories.npz"),
                                    loops=4))  # fmt: skip
    pub = ph.lab_figures["published"]
    rows = [{"figure": "hold", "published_m": pub["hold"], "lab_model_m": hold_m,
             "pacro_m": ph.lab_figures["hold_m"]},
            {"figure": "tracking", "published_m": pub["tracking"], "lab_model_m": track_m,
             "pacro_m": pt.lab_figures["tracking_m"]}]  # fmt: skip
    lines = ["| figure | published | the lab's model, its script's way | pacro's model, the same "
             "way | lab model / published |", "|---|---|---|---|---|"]
    lines += [f"| {r['figure']} | {r['published_m']:.4e} m | {r['lab_model_m']:.4e} m | "
              f"{r['pacro_m']:.4e} m | {r['lab_model_m'] / r['published_m']:.4g} |" for r in rows]
    md = "\n".join(["# The lab's figures, recomputed", "", *lines, "",
                    "The digits come back and the exponents are two decades off: the "
                    "published figures are the script's output divided by 100."])
    record("lab_script_figures", rows, md,
           "python benchmarks/lab_script_figures.py --lab-repo PATH")
    print(md)


if __name__ == "__main__":
    main()
