"""Where the torque chatter of the default circle comes from, with and without the smooth presets.

Run: python benchmarks/chatter.py
Per weight set (the report's tracking weights, pacro's smooth preset): the mean |delta tau| per
2 ms step at the solve instants (the step where a new solve's first torque replaces the
previous one) and between solves.
"""

from __future__ import annotations

import numpy as np
from _record import record

from pacro.control import CircleTask, CostWeights, RunConfig, run


def main() -> None:
    rows = []
    for label, weights in (("report's tracking weights", CostWeights.tracking()),
                           ("smooth preset (default)", CostWeights.smooth_tracking())):  # fmt: skip
        config = RunConfig(weights=weights, preplan_weights=weights)
        result = run(CircleTask(), config)
        dtau = np.abs(np.diff(result.record.tau, axis=0))
        f = config.mpc.factor
        at_solve = dtau[f - 1 :: f].mean(axis=0)  # tau[k+1] - tau[k] where k + 1 is a solve
        between = np.delete(dtau, np.s_[f - 1 :: f], axis=0).mean(axis=0)
        rows.append({"weights": label, "at_solves_nm": at_solve.tolist(),
                     "between_solves_nm": between.tolist(),
                     "position_error_m": result.metrics.position_error_m})  # fmt: skip
    lines = ["| weights | mean abs delta tau at solves J1..J4 [N m] | between solves [N m] | "
             "error [m] |", "|---|---|---|---|"]  # fmt: skip
    for r in rows:
        fmt = " / ".join
        lines.append(f"| {r['weights']} | {fmt(f'{v:.2f}' for v in r['at_solves_nm'])} | "
                     f"{fmt(f'{v:.2f}' for v in r['between_solves_nm'])} | "
                     f"{r['position_error_m']:.2e} |")
    md = ("Default circle (rotated, PMPC, H 20, f 4, default preset), the same weights for the "
          "MPC and its offline plan.\n\n" + "\n".join(lines))  # fmt: skip
    record("chatter", rows, md, "python benchmarks/chatter.py")
    print(md)


if __name__ == "__main__":
    main()
