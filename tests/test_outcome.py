"""One rule for how a run ended: fell, crashed (the report's rule), missed, balanced."""

import math

import pandas as pd
import pytest
from click.testing import CliRunner

from pacro.cli import main
from pacro.control import RunConfig, SetpointTask, classify, run
from pacro.experiments.outcomes import outcomes
from pacro.runs import CRASH_TILT_DEG, MISS_ERROR_M


@pytest.mark.parametrize(("fell", "kind", "tilt", "error", "expected"), [
    (True, "setpoint", 0.1, 0.001, "fell"),
    (False, "setpoint", CRASH_TILT_DEG + 0.1, 0.001, "crashed"),
    (False, "setpoint", CRASH_TILT_DEG, 0.001, "balanced"),
    (False, "path", 30.0, 0.001, "balanced"),  # a path tilts as part of its motion
    (False, "setpoint", 1.0, MISS_ERROR_M + 1e-6, "missed"),
    (False, "path", 30.0, 0.2, "missed"),
    (False, "setpoint", math.nan, 0.001, "crashed"),
    (False, "setpoint", 1.0, math.nan, "missed"),
])  # fmt: skip
def test_the_rule(fell, kind, tilt, error, expected):
    assert classify(fell, kind, tilt, error) == expected


def test_a_run_reports_its_outcome_and_its_whole_run_error():
    result = run(SetpointTask(), RunConfig(duration=1.5))
    summary = result.summary()
    assert summary["outcome"] == result.outcome == "balanced"
    # the whole run includes the approach: larger than the last 0.6 s
    assert summary["run_position_error_m"] > summary["position_error_m"] > 0


def test_old_records_get_the_same_outcomes():
    frame = pd.DataFrame([
        {"task": "setpoint", "status": "ok", "angle_error_deg": 12.0, "position_error_m": 0.01},
        {"task": "setpoint", "status": "ok", "angle_error_deg": 1.0, "position_error_m": 0.18},
        {"task": "circle", "status": "ok", "angle_error_deg": 12.0, "position_error_m": 0.01},
        {"task": "setpoint", "status": "fell", "angle_error_deg": 50.0, "position_error_m": 0.3},
        {"task": "setpoint", "status": "failed", "angle_error_deg": None,
         "position_error_m": None},
        {"task": "setpoint", "status": "ok", "outcome": "balanced", "angle_error_deg": 1.0,
         "position_error_m": 0.001},
    ])  # fmt: skip
    assert list(outcomes(frame)) == ["crashed", "missed", "balanced", "fell", "failed",
                                     "balanced"]  # fmt: skip


@pytest.mark.parametrize(("forced", "code"), [("crashed", 1), ("missed", 0), ("balanced", 0)])
def test_exit_codes_follow_the_outcome(monkeypatch, forced, code):
    import importlib

    run_module = importlib.import_module("pacro.control.run")  # the module, not the function
    monkeypatch.setattr(run_module, "classify", lambda *args: forced)
    result = CliRunner().invoke(main, ["run-setpoint", "--controller", "mpc", "--duration",
                                       "0.05"])  # fmt: skip
    assert result.exit_code == code, result.output
    assert f"outcome                       {forced}" in result.output


def test_setpoints_step_along_any_unit_vector():
    import numpy as np

    from pacro.control import setpoint
    from pacro.exceptions import ParameterError, UnknownNameError

    p0 = np.array([0.1, 0.2, 0.3])
    along = setpoint(p0, "0.6/0.0/0.8", 0.1, 1, 0.01, 0.002).p[-1]
    np.testing.assert_allclose(along, p0 + [0.06, 0.0, 0.08])
    np.testing.assert_array_equal(setpoint(p0, "z", 0.1, -1, 0.01, 0.002).p[-1],
                                  p0 + [0.0, 0.0, -0.1])  # the report's axes, exactly
    with pytest.raises(ParameterError, match="unit vector"):
        setpoint(p0, "1/1/0", 0.1, 1, 0.01, 0.002)
    with pytest.raises(UnknownNameError, match="ux/uy/uz"):
        setpoint(p0, "up", 0.1, 1, 0.01, 0.002)


def test_the_holdout_grid_is_seeded_and_has_its_size():
    import numpy as np

    from pacro.experiments import setpoint_grid
    from pacro.experiments.grid import holdout_setpoints

    tasks = holdout_setpoints()
    assert tasks == holdout_setpoints() and len(tasks) == 18
    assert tasks != holdout_setpoints(seed=1)
    for d, dist, o in tasks:
        assert abs(np.linalg.norm([float(v) for v in d.split("/")]) - 1) < 1e-5
        assert 0.03 <= dist <= 0.18 and o == 1
    grid = setpoint_grid(controllers=("mpc", "pmpc"), tasks=tasks, horizons=(10, 20),
                         factors=(2, 4))  # fmt: skip
    assert len(grid) == 576 and len({s.key for s in grid}) == 576


def test_cli_holdout_grid_and_vector_tasks(tmp_path):
    both = CliRunner().invoke(main, ["sweep", "setpoints", "--grid", "holdout", "--task",
                                     "x,0.1,-1", "--out", str(tmp_path / "o")])  # fmt: skip
    assert both.exit_code == 2 and "not both" in both.output
    bad = CliRunner().invoke(main, ["sweep", "setpoints", "--task", "1/1/0,0.1,1", "--out",
                                    str(tmp_path / "o")])  # fmt: skip
    assert bad.exit_code == 2 and "unit vector" in bad.output
