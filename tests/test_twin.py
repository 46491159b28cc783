"""The twin of the lab's rig: the lab's plan, the twin's runs, figures, calibration, commands."""

import math

import numpy as np
import pytest
from click.testing import CliRunner

from pacro.cli import main
from pacro.exceptions import LogFileError, UnknownNameError
from pacro.experiments.twin import (
    CALIBRATION_LATENCIES,
    CALIBRATION_MARKER_NOISES,
    TwinUnknowns,
    calibration_grid,
    twin_ablation_grid,
    twin_grid,
    twin_spec,
)
from pacro.logs import EXAMPLES
from pacro.twin import compare_plans, lab_eight_plan, read_lab_plan
from pacro.twin.calibrate import score
from pacro.twin.statistics import FIGURES, RunFigures, compare, log_statistics


def test_pacros_plan_of_the_eight_is_the_labs_within_15_percent():
    ours = lab_eight_plan()
    theirs = read_lab_plan(EXAMPLES["eight"].plan)
    c = compare_plans(ours.us, theirs)
    assert c.nodes == len(theirs) == 8999 == len(ours.us)
    assert c.ratio <= 0.15, c
    assert c.ratio > 0.02  # not the same numbers: two solvers, two models


def test_the_comparison_and_the_reader_check_what_they_read(tmp_path):
    a = np.ones((5, 6))
    c = compare_plans(a, np.full((4, 4), 2.0))
    assert c.nodes == 4 and c.rms_theirs_nm == 2.0 and c.rms_difference_nm == 1.0
    assert c.ratio == 0.5 and c.per_joint_rms_difference_nm == (1.0,) * 4
    bad = tmp_path / "plan.npy"
    np.save(bad, np.ones((3, 2)))
    with pytest.raises(LogFileError, match="N x 4"):
        read_lab_plan(bad)
    np.save(bad, np.full((3, 4), np.nan))
    with pytest.raises(LogFileError, match="NaN"):
        read_lab_plan(bad)
    with pytest.raises(LogFileError):
        read_lab_plan(tmp_path / "missing.npy")
    lab = read_lab_plan(EXAMPLES["eight"].plan)
    assert lab[0, 0] == pytest.approx(-np.load(EXAMPLES["eight"].plan)[0, 0])  # J1 flipped


# -- the twin's runs, figures, calibration and commands -----------------------------------------


def test_a_twin_run_is_the_lab_rig_with_its_pendulum_posture_and_estimator():
    spec = twin_spec("hold", "lab-lqr", 3, pendulum_latency_s=0.002)
    config = spec.run_config()
    assert config.configuration == "lab" and config.controller == "lab-lqr"
    assert config.model.pendulum_length == 0.4675 and config.model.friction == "lab-wam"
    assert config.sensing.estimator == "luenberger" and config.sensing.seed == 3
    assert config.sensing.pendulum_latency_s == 0.002 and config.plant.uncertainty == "lab"
    assert twin_spec("eight", "pmpc", 0).run_config().sensing.estimator == "ekf"
    assert len(twin_grid(2, ("lab-lqr", "pmpc"))) == 8
    grid = calibration_grid(2)
    assert len(grid) == len(CALIBRATION_LATENCIES) * len(CALIBRATION_MARKER_NOISES)
    assert all(len(v) == 2 for v in grid.values())
    ablations = twin_ablation_grid(1, TwinUnknowns(0.002, 0.001))
    exact = ablations["exact state"][0].run_config()
    assert exact.sensing.exact and exact.plant.uncertainty == "lab"
    assert ablations["plant = the controller's model"][0].run_config().plant.uncertainty == \
        "none"  # fmt: skip
    with pytest.raises(UnknownNameError, match="hold, eight"):
        twin_spec("wave", "pmpc", 0)
    with pytest.raises(UnknownNameError, match="lab-lqr"):
        twin_spec("hold", "ppmc", 0)


def test_the_real_logs_figures_are_the_known_ones():
    hold = log_statistics("hold").values
    assert hold["tip_error_m"] == pytest.approx(5.03e-2, rel=0.01)
    assert hold["corr_j1_j3"] == pytest.approx(0.91, abs=0.01)
    assert hold["joint_std_j3_rad"] == pytest.approx(0.062, rel=0.02)
    assert 0.55 < 1 - hold["j1_moving_share"] < 0.65  # J1 sticks 60 % of the hold
    eight = log_statistics("eight").values
    assert eight["tip_error_m"] == pytest.approx(3.09e-2, rel=0.01)
    assert [round(eight[f"dtau_j{j}_nm"], 2) for j in range(1, 5)] == [0.63, 0.83, 0.23, 0.34]


def test_comparison_and_score_measure_the_distance_to_the_real_run():
    real = RunFigures(dict.fromkeys(FIGURES, 1.0) | {"corr_j1_j3": 0.9}, False, 40.0)
    same = compare(real, [real, real])
    assert same["matches"].all() and score(real, [real]) == 0.0
    double = RunFigures({k: 2.0 * v for k, v in real.values.items()} | {"corr_j1_j3": 0.9},
                        False, 40.0)  # fmt: skip
    assert compare(real, [double])["matches"].all()  # a factor 2 is the edge, still in
    assert score(real, [double]) == pytest.approx(math.log(2) * (len(FIGURES) - 1)
                                                  / len(FIGURES))  # fmt: skip
    far = RunFigures(real.values | {"tip_error_m": 2.01, "corr_j1_j3": 0.7}, False, 40.0)
    t = compare(real, [far]).set_index("figure")["matches"]
    assert not t["tip error [m]"] and not t["J1/J3 correlation [-]"]


def test_the_commands_refuse_unknown_names(tmp_path):
    r = CliRunner().invoke(main, ["twin", "--out", str(tmp_path / "t"), "--controller", "foo"])
    assert r.exit_code == 2 and "lab-lqr" in r.output and not (tmp_path / "t").exists()
    r = CliRunner().invoke(main, ["sweep", "twin", "--out", str(tmp_path / "s"), "--task", "x"])
    assert r.exit_code == 2 and "hold" in r.output and not (tmp_path / "s").exists()


def test_the_survival_grid_gives_each_seed_one_thing_the_controller_does_not_know():
    from pacro.experiments.survive import STRESS_CASES, stress_case, survival_grid, survival_spec

    grid = survival_grid()
    # 24 plants x 5 tasks x 3, and the lab's combination holding on the first 6 plants
    assert len(grid) == len({s.key for s in grid}) == 366
    lab = [s.run_config() for s in grid if s.estimator == "luenberger"]
    assert len(lab) == 6 and all(c.controller == "lqr" and c.sensing.estimator == "luenberger"
                                 for c in lab)  # fmt: skip
    assert all(s.distance == 0.0 for s in grid if s.estimator == "luenberger")
    assert all(c.plant.uncertainty == "lab" and c.model.friction == "lab-wam" for c in lab)
    assert len(survival_grid(3, controllers=("pmpc",))) == 15  # no LQR: no lab combination
    assert {stress_case(s) for s in range(12)} == set(STRESS_CASES) and len(STRESS_CASES) == 12
    unmodelled = survival_spec("hold", "pmpc", 3).run_config()  # 1.5x, absent from the model
    assert unmodelled.model.friction == "none" and unmodelled.plant.armature_scale == 1.5
    modelled = survival_spec("hold", "pmpc", 5).run_config()  # the rig's model, plant 1.5x
    assert modelled.model.friction == "lab-wam" and modelled.plant.armature_scale == 1.5
    eight = survival_spec("eight", "lqr", 0).run_config()
    assert eight.configuration == "lab" and eight.model.pendulum_length == 0.4675
    assert survival_spec("headline", "mpc", 10).run_config().sensing.marker_noise == 0.005
    fast = survival_spec("hold", "pmpc", 0, {"estimator_disturbance_rate": 200.0,
                                             "estimator_armature": 0.2}).run_config()
    assert fast.sensing.estimator_disturbance_rate == 200.0  # a tuning on every run
    assert fast.sensing.estimator_armature == 0.2
    with pytest.raises(UnknownNameError):
        survival_spec("hold", "pmpc", 0, {"plant_armature": 0.1})  # not the estimator's
    assert modelled.sensing.estimator_disturbance_rate is None
    with pytest.raises(UnknownNameError):
        survival_spec("hold", "lab-lqr", 0)


def test_the_survival_page_counts_failures_per_case_and_judges_the_goals():
    import pandas as pd

    from pacro.experiments.survive_page import survival_page

    rows = [{"task": "setpoint", "distance": 0.0, "controller": "pmpc", "noise_seed": s,
             "outcome": "fell" if s == 1 else "balanced", "run_position_error_m": 3e-3,
             "position_error_m": 3e-3, "provenance.git_commit": "abcdef12",
             **{f"torque_rate_nm.j{j}": 0.1 * j * (s + 1) for j in range(1, 5)}}
            for s in range(3)]  # fmt: skip
    lab = [{**rows[0], "controller": "lqr", "estimator": "luenberger", "noise_seed": s,
            "outcome": "fell" if s == 1 else "balanced", "run_position_error_m": 2e-3}
           for s in range(2)]  # fmt: skip
    page = survival_page(pd.DataFrame(rows + lab), ["pacro sweep survive --out x"])
    assert "balances the hold on the drawn plants, seeds 0-1 | 1 of 2 balance; whole-run tip " \
        "error [m] 0.002, fell | not met |" in page
    assert "5 runs (2 of them the lab's combination on the hold)" in page
    assert "| lqr | hold |" not in page  # the lab's combination stays out of the LQR's rows
    # the balanced seeds 0 and 2: J4's 0.4 and 1.2 N m per step, their median
    assert "| pmpc | hold | 1 of 3 | [0.06, 0.79] | 0.003 | 0.8 |" in page
    assert "| the drawn plant | 0 of 1 | - | - |" in page
    assert "| rotor inertia unmodelled (the draw's, 1x) | 1 of 1 |" in page
    assert "| pmpc: no fall or crash on any plant and task | 1 of 3 failed | not met |" in page
    assert "1 of 3 holds fail | not met" in page
