"""Evaluation: replicas under noise, Wilson intervals, the report's PMPC, held-out grid, claims."""

import json
import math

import numpy as np
import pandas as pd
import pytest
from click.testing import CliRunner

from pacro.cli import main
from pacro.control import MpcSettings, RunConfig, SetpointTask, run
from pacro.control.run import resolve_run
from pacro.exceptions import UnknownNameError
from pacro.experiments import ResultStore, setpoint_grid
from pacro.experiments.claims import BINDING_SHARE, _beta
from pacro.experiments.grid import REPLICA_NOISE, _reach_check, holdout_grid, holdout_setpoints
from pacro.experiments.rates import per_10k, rate_text, wilson

SHORT = 0.4  # [s]


# -- Wilson intervals ---------------------------------------------------------------------------
def test_wilson_interval_matches_the_closed_form_and_stays_in_0_1():
    lo, hi = wilson(1, 2)
    assert lo == pytest.approx(0.09453, abs=1e-4) and hi == pytest.approx(0.90547, abs=1e-4)
    lo, hi = wilson(0, 54)
    assert lo == 0.0 and hi == pytest.approx(0.0664, abs=1e-3)  # not empty at 0 of n
    assert wilson(54, 54)[1] == 1.0 and wilson(54, 54)[0] > 0.9
    assert all(math.isnan(v) for v in wilson(0, 0))
    widths = [np.subtract(*wilson(n // 4, n)[::-1]) for n in (4, 40, 400)]
    assert widths[0] > widths[1] > widths[2]  # more replicas, a narrower interval
    with pytest.raises(ValueError):
        wilson(3, 2)
    assert rate_text(1, 2) == "0.50 [0.09, 0.91]" and rate_text(0, 0) == "-"
    assert per_10k(3, 30000) == pytest.approx(1.0) and math.isnan(per_10k(1, 0))


# -- replicas -----------------------------------------------------------------------------------
def test_replicas_are_seeded_noisy_copies_of_each_point():
    exact = setpoint_grid(controllers=("mpc", "pmpc"), configurations=("rotated",),
                          tasks=(("x", 0.1, -1),), horizons=(20,), factors=(4,))  # fmt: skip
    reps = setpoint_grid(controllers=("mpc", "pmpc"), configurations=("rotated",),
                         tasks=(("x", 0.1, -1),), horizons=(20,), factors=(4,), replicas=3)
    assert len(exact) == 2 and len(reps) == 6 and len({s.key for s in reps}) == 6
    assert {(s.joint_noise, s.noise_seed) for s in reps} == {(REPLICA_NOISE, k) for k in range(3)}
    assert all(s.run_config().sensing.seed == s.noise_seed for s in reps)
    # The exact-state grid keeps the keys it had before replicas existed.
    assert all(s.joint_noise == 0 and s.noise_seed == 0 for s in exact)
    assert exact[0].key == type(exact[0])(**{**exact[0].__dict__}).key


def test_a_replica_is_a_different_draw_and_reproducible():
    spec = setpoint_grid(controllers=("mpc",), configurations=("rotated",),
                         tasks=(("x", 0.1, -1),), horizons=(10,), factors=(2,),
                         replicas=2, duration=SHORT)  # fmt: skip
    a, b = (run(s.build_task(), s.run_config()) for s in spec)
    again = run(spec[0].build_task(), spec[0].run_config())
    np.testing.assert_array_equal(a.record.tau, again.record.tau)
    assert not np.array_equal(a.record.tau, b.record.tau)


# -- the report's PMPC formulation and the barrier's share ----------------------------------------
def test_report_formulation_keeps_only_the_barrier_on_the_tilt():
    task = SetpointTask("x", 0.1, -1)
    ours = resolve_run(task, RunConfig())
    report = resolve_run(task, RunConfig(mpc=MpcSettings(pmpc_formulation="report")))
    w, wr = ours.mpc.problem.weights, report.mpc.problem.weights
    assert w.upright > 0 and w.terminal_upright > 0 and w.terminal_plan > 0
    assert (wr.upright, wr.terminal_upright, wr.terminal_plan) == (0.0, 0.0, 0.0)
    assert wr.angle_barrier == w.angle_barrier > 0 and wr.yaw == w.yaw
    assert report.mpc.pmpc_formulation == "report" and ours.mpc.pmpc_formulation == "pacro"
    mpc = resolve_run(task, RunConfig(controller="mpc",
                                      mpc=MpcSettings(pmpc_formulation="report")))
    assert mpc.mpc.pmpc_formulation == "pacro" and mpc.mpc.problem.weights.upright > 0
    with pytest.raises(UnknownNameError, match="pacro, report"):
        MpcSettings(pmpc_formulation="paper")


def test_the_report_formulation_builds_no_upright_cost():
    from pacro.control import prepare

    p = prepare(SetpointTask(), RunConfig(duration=SHORT,
                                          mpc=MpcSettings(pmpc_formulation="report")))
    names = set(p.controller.problem.runningModels[0].differential.costs.costs.todict())
    assert "upright" not in names and {"yaw", "angle_barrier"} <= names
    terminal = set(p.controller.problem.terminalModel.differential.costs.costs.todict())
    assert "upright" not in terminal and "plan" not in terminal


def test_barrier_share_grows_as_beta_tightens_and_is_nan_for_mpc():
    task = SetpointTask("x", 0.1, -1)
    shares = [run(task, RunConfig(duration=SHORT, mpc=MpcSettings(angle_beta=b)))
              .metrics.angle_barrier_active for b in (0.3, 3.0)]  # fmt: skip
    assert 0 <= shares[1] < shares[0] <= 1
    m = run(task, RunConfig(controller="mpc", duration=SHORT)).metrics
    assert math.isnan(m.angle_barrier_active) and math.isnan(m.plan_angle_deg)


def test_pmpc_reports_the_plans_tilt_over_the_same_window():
    r = run(SetpointTask(), RunConfig(duration=SHORT))
    window = r.preplan.angle_deg[: r.record.t.size][-r.metrics.window_steps:]
    assert r.metrics.plan_angle_deg == pytest.approx(np.abs(window).mean())


def test_cli_runs_the_report_formulation_and_replays_it(tmp_path):
    out = CliRunner().invoke(main, ["run-setpoint", "--pmpc-formulation", "report", "--beta",
                                    "0.8", "--duration", "0.3", "--show-settings"])
    assert out.exit_code == 0, out.output
    shown = json.loads(out.output)["settings"]
    assert shown["mpc"]["pmpc_formulation"] == "report" and shown["mpc"]["angle_beta"] == 0.8
    path = tmp_path / "s.json"
    path.write_text(out.output)
    again = CliRunner().invoke(main, ["run-setpoint", "--settings", str(path), "--horizon", "10",
                                      "--show-settings"])  # fmt: skip
    replayed = json.loads(again.output)["settings"]["mpc"]
    assert replayed["pmpc_formulation"] == "report" and replayed["angle_beta"] == 0.8
    assert replayed["horizon"] == 10 and replayed["problem"]["weights"]["upright"] == 0.0
    bad = CliRunner().invoke(main, ["sweep", "setpoints", "--pmpc-formulation", "paper",
                                    "--out", str(tmp_path / "o")])  # fmt: skip
    assert bad.exit_code == 2 and "pacro, report" in bad.output
    assert not (tmp_path / "o").exists()


# -- held-out grid ------------------------------------------------------------------------------
def test_holdout_targets_are_reachable_from_their_configuration():
    grid = holdout_grid()
    assert len(grid) == 576 and len({s.key for s in grid}) == 576
    free = holdout_setpoints()
    for c in ("standard", "rotated", "human-like", "standard-angled"):
        tip, base, reach = _reach_check(c, "default")
        tasks = holdout_setpoints(configuration=c)
        assert len(tasks) == 18 and tasks == holdout_setpoints(configuration=c)
        for d, dist, _ in tasks:
            u = np.array([float(v) for v in d.split("/")])
            assert np.linalg.norm(tip + dist * u / np.linalg.norm(u) - base) <= reach
        # The draws kept are the seeded stream's, in order: the unconditioned ones where
        # every draw is reachable.
        kept = [t for t in free if t in tasks]
        assert kept == [t for t in tasks if t in free]
    # The stretched standard configuration cannot reach upwards: its set differs.
    assert holdout_setpoints(configuration="standard") != holdout_setpoints(
        configuration="rotated")


# -- records of older versions, claims ---------------------------------------------------------
def test_records_made_before_a_setting_existed_load_with_its_default(tmp_path):
    store = ResultStore(tmp_path)
    spec = setpoint_grid(configurations=("rotated",), tasks=(("x", 0.1, -1),), horizons=(20,),
                         factors=(4,))[0]  # fmt: skip
    record = {k: v for k, v in spec.grid_keys().items()
              if k not in ("pmpc_formulation", "noise_seed")}  # fmt: skip
    record.update(key=spec.key, label=spec.label, status="ok", error="")
    store.records_dir.mkdir(parents=True)
    store.path(spec).write_text(json.dumps(record))
    frame = store.load()
    assert frame.loc[0, "pmpc_formulation"] == "pacro" and frame.loc[0, "noise_seed"] == 0


def _beta_frame(share: float, falls_at_low: int) -> pd.DataFrame:
    rows = []
    from pacro.experiments import REPORT_SETPOINTS

    for beta in (0.8, 1.0, 1.2):
        for i, (d, dist, o) in enumerate(REPORT_SETPOINTS):
            fell = beta == 0.8 and i < falls_at_low
            rows.append({"key": f"{beta}-{i}", "task": "setpoint", "controller": "pmpc",
                         "direction": d, "distance": dist, "orientation": o,
                         "configuration": "rotated", "horizon": 20, "factor": 4,
                         "preset": "default", "joint_noise": 0.0, "strategy": "fast",
                         "pmpc_formulation": "report", "beta": beta,
                         "status": "fell" if fell else "ok", "outcome": "fell" if fell
                         else "balanced", "position_error_m": 1e-3, "angle_error_deg": 1.0,
                         "angle_barrier_active": share})  # fmt: skip
    return pd.DataFrame(rows)


def test_the_beta_claim_is_judged_only_where_the_barrier_binds():
    _, verdict = _beta(_beta_frame(BINDING_SHARE / 10, 3))
    assert "untestable" in verdict
    _, verdict = _beta(_beta_frame(0.2, 3))
    assert "fails more than beta = 1: True" in verdict
    _, verdict = _beta(_beta_frame(0.2, 0))
    assert "fails more than beta = 1: False" in verdict
