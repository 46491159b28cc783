"""Claims: experiment 1's datasets hold only the report's setpoints; the held-out grid apart."""

import pandas as pd

from pacro.experiments.claims import _exp1, _holdout
from pacro.experiments.grid import REPORT_SETPOINTS, holdout_setpoints


def _rows(tasks, outcome="balanced"):
    return [{"key": f"{d}{dist}{o}", "task": "setpoint", "controller": "mpc", "strategy": "fast",
             "preset": "default", "configuration": "rotated", "horizon": 20, "factor": 4,
             "beta": 1.0, "joint_noise": 0.0, "pmpc_formulation": "pacro", "direction": d,
             "distance": dist, "orientation": o, "status": "ok", "outcome": outcome,
             "position_error_m": 0.1 if outcome == "missed" else 1e-3, "angle_error_deg": 0.1}
            for d, dist, o in tasks]  # fmt: skip


def test_experiment_1_excludes_held_out_setpoints_and_the_holdout_summary_counts_them():
    frame = pd.DataFrame(_rows(REPORT_SETPOINTS) + _rows(holdout_setpoints(), "missed"))
    assert len(_exp1(frame, "mpc", "fast", "default")) == 18
    # 18 held-out runs are no whole grid (288 per controller), but they are a sampled draw
    assert _holdout(frame)[1] == "no held-out run below the folder"
    table, verdict = _holdout(frame.assign(sample=18, sample_seed=2))
    assert int(table["runs"].sum()) == 18 and int(table["missed"].sum()) == 18
    assert "sampled, seed 2, fast mpc: 0 failures and 18 missed of 18 runs" in verdict
