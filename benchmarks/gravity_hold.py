"""The model's gravity torques at the real arm's hold posture beside the torques it logged.

Run: python benchmarks/gravity_hold.py [--log PATH]
(default: the lab's 40 s stabilisation log, shipped with pacro as example:hold; public
repository Flo-Wo/IP2-Pendulum-Acrobatics, CC BY 4.0).

The arm holds still there with the pendulum upright. Assumptions, stated on the page:
- the logged ``torques`` are the whole joint torques the motors were commanded; the WAM's own
  gravity compensation is not added on top (if it were, a hold would log about zero mean
  torque, not the 13.6 N m seen on J2);
- joint friction averages out over the hold (the joints oscillate about the posture: mean
  velocities are reported), and the pendulum's balancing motion averages to zero;
- the pendulum assembly hangs on the flange's vertical line (the pendulum is upright), so only
  its total mass matters: the lab's model of the rig (``src/wam/without_sensors_sites/
  rot_wam_pend_0.374.xml`` of the same repository) gives 0.150 kg at the flange, pendulum base
  0.0423, rotating axis 0.0174, pole mount 0.0239 and pole 0.0793 kg: 0.313 kg.
The posture is the log's mean; the models are pacro's standard mount (there the pendulum is
upright at zero hinge angles). Writes ``benchmarks/results/gravity_hold.md``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
from _record import record

from pacro.logs import EXAMPLES
from pacro.models import PendulumParams, load_pinocchio, preset_params

DEFAULT_LOG = EXAMPLES["hold"].log
RIG_ASSEMBLY_KG = 0.150 + 0.0423 + 0.0174 + 0.0239 + 0.0793
REAL_POLE = PendulumParams(length=0.374, mass=0.0793)


def _gravity(params, q: np.ndarray, extra_kg: float = 0.0) -> np.ndarray:
    """Gravity torques J1..J4 [N m], with ``extra_kg`` at the flange (the ``ee`` frame)."""
    model = load_pinocchio(params)
    if extra_kg:
        frame = model.frames[model.getFrameId("ee")]
        model.appendBodyToJoint(frame.parentJoint, pin.Inertia.FromSphere(extra_kg, 1e-3),
                                frame.placement)  # fmt: skip
    full = np.zeros(model.nq)
    full[:4] = q
    return pin.computeGeneralizedGravity(model, model.createData(), full)[:4]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--log", type=Path, default=DEFAULT_LOG)
    args = parser.parse_args()
    try:
        log = np.load(args.log)
        q_log, tau_log, v_log = log["pos"][:, :4], log["torques"], log["vel"]
    except (OSError, KeyError, ValueError) as e:
        print(f"error: cannot read the log {args.log}: {e}", file=sys.stderr)
        return 2
    q = q_log.mean(axis=0)
    tau, tau_std = tau_log.mean(axis=0), tau_log.std(axis=0)
    tau_se = tau_std / np.sqrt(len(tau_log))  # samples are correlated: a lower bound
    direction = log["pos"][:, 4:7].mean(axis=0)
    tilt = float(np.degrees(np.arccos(direction[2] / np.linalg.norm(direction))))
    rig_extra = RIG_ASSEMBLY_KG - REAL_POLE.mass  # the rest of the assembly, at the flange
    cases = [
        ("pacro default (inertials mapped), its 0.5 kg pendulum",
         _gravity(preset_params("default", "standard"), q)),
        ("pacro default (inertials mapped), the rig's assembly (0.313 kg)",
         _gravity(preset_params("default", "standard", pendulum=REAL_POLE), q, rig_extra)),
        ("before the mapping (spec values in pacro's frames), 0.5 kg pendulum",
         _gravity(preset_params("default", "standard", spec_frames_unmapped=True), q)),
        ("before the mapping, the rig's assembly",
         _gravity(preset_params("default", "standard", spec_frames_unmapped=True,
                                pendulum=REAL_POLE), q, rig_extra)),
        ("the report preset (its files), 0.5 kg pendulum",
         _gravity(preset_params("report", "standard"), q)),
    ]  # fmt: skip
    rows = [{"model": name, "gravity_nm": g.tolist(),
             "error_pct": (100 * (g / tau - 1)).tolist()} for name, g in cases]  # fmt: skip
    lines = [
        f"Hold posture (mean of {len(q_log)} samples over {log['ts'][-1] - log['ts'][0]:.1f} s): "
        f"q = ({', '.join(f'{v:.4f}' for v in q)}) rad, pendulum {tilt:.2f} deg from vertical; "
        f"mean |joint velocity| {', '.join(f'{v:.3f}' for v in np.abs(v_log).mean(axis=0))} "
        "rad/s.",
        "",
        "| | J1 [N m] | J2 [N m] | J3 [N m] | J4 [N m] | J2 vs log | J4 vs log |",
        "|---|---|---|---|---|---|---|",
        "| logged mean torque (std; standard error) | "
        + " | ".join(f"{t:.3f} ({s:.2f}; {e:.3f})" for t, s, e in zip(tau, tau_std, tau_se,
                                                                      strict=True))
        + " | | |",
    ]  # fmt: skip
    for r in rows:
        g, err = r["gravity_nm"], r["error_pct"]
        lines.append(f"| {r['model']} | " + " | ".join(f"{v:.3f}" for v in g)
                     + f" | {err[1]:+.1f} % | {err[3]:+.1f} % |")  # fmt: skip
    lines += [
        "",
        "Assumed: the logged torques are the whole commanded joint torques (no gravity "
        "compensation of the WAM's own on top: a hold would then log about zero mean torque); "
        "friction and the balancing motion average out over the hold; the pendulum assembly "
        f"({RIG_ASSEMBLY_KG:.3f} kg in the lab's model of the rig) hangs on the flange's "
        "vertical line, so only its mass matters. J1 and J3 carry no gravity torque at this "
        "posture; their logged means are the balancing controller's.",
    ]
    record("gravity_hold", rows, "\n".join(lines),
           "python benchmarks/gravity_hold.py" + (f" --log {args.log}" if args.log !=
                                                   DEFAULT_LOG else ""))  # fmt: skip
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
