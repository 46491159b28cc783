"""Experiments: grids, records, executors (local processes, Dask), resume, faults, report."""

import json
import os

import pandas as pd
import pytest
import sweep_fns  # noqa: I001  (tests/ is on sys.path)
from click.testing import CliRunner

from pacro.cli import main
from pacro.control import run
from pacro.exceptions import OutputError, ParameterError, UnknownNameError
from pacro.experiments import (
    REPORT_SETPOINTS,
    LocalExecutor,
    ResultStore,
    RunSpec,
    execute,
    path_grid,
    plan_sweep,
    run_sweep,
    setpoint_grid,
    write_report,
)

DURATION = 0.3  # [s]: short runs; the figures are still the real controller's
TASKS = (("x", 0.1, -1), ("y", 0.05, 1))


def _specs(**kw):
    return setpoint_grid(controllers=("mpc",), configurations=("rotated",), tasks=TASKS,
                         horizons=(20,), factors=(4,), duration=DURATION, **kw)  # fmt: skip


def _sweep(tmp_path, executor, fn=execute, specs=None):
    store = ResultStore(tmp_path)
    plan = plan_sweep(specs or _specs(), store)
    records = list(run_sweep(plan, store, executor, fn))
    return store, plan, {r["direction"]: r for r in records}


# -- grids ------------------------------------------------------------------------------------


def test_report_grids_have_the_reports_sizes():
    assert len(REPORT_SETPOINTS) == 18
    exp1 = setpoint_grid()
    assert len(exp1) == 648 and len({s.key for s in exp1}) == 648
    assert {s.controller for s in exp1} == {"mpc"} and {s.strategy for s in exp1} == {"fast"}
    beta = setpoint_grid(controllers=("pmpc",), configurations=("rotated",), horizons=(20,),
                         factors=(4,), betas=(0.8, 1.0, 1.2, 1.4))  # fmt: skip
    assert len(beta) == 72
    # beta scales PMPC's bound only: MPC runs are not repeated per beta
    assert len(setpoint_grid(betas=(0.8, 1.0))) == 648
    paths = path_grid()
    assert len(paths) == 3 * 3 * 4 * 2
    assert {s.task for s in paths} == {"circle", "spiral", "figure-eight"}
    assert all(s.height == 0.12 for s in paths if s.task == "spiral")
    # a list that repeats a value does not repeat the run
    assert len(setpoint_grid(horizons=(20, 20), factors=(4,), configurations=("rotated",))) == 18


def test_run_spec_validates_and_keys_are_stable():
    a = RunSpec(direction="x", distance=0.1, orientation=-1)
    assert a.key == RunSpec(direction="x", distance=0.1, orientation=-1).key
    assert a.key != RunSpec(direction="x", distance=0.1, orientation=1).key
    assert a.label == "(x, 0.1, -1)"
    with pytest.raises(UnknownNameError, match="standard, standard-angled"):
        RunSpec(configuration="upside-down", direction="x", distance=0.1, orientation=-1)
    with pytest.raises(ParameterError, match="horizon"):
        RunSpec(horizon=0, direction="x", distance=0.1, orientation=-1)
    with pytest.raises(ParameterError):
        RunSpec(direction="x")  # distance and orientation missing
    with pytest.raises(ParameterError):
        RunSpec(task="circle", plane="xz", radius=-0.1, revolutions=4)


# -- local executor: determinism, resume, faults ------------------------------------------------


def test_sweep_run_is_bit_identical_to_a_run_alone_and_resume_skips(tmp_path):
    store, plan, recs = _sweep(tmp_path, LocalExecutor(2))
    assert len(plan.pending) == 2 and set(recs) == {"x", "y"}
    spec = next(s for s in plan.specs if s.direction == "x")
    alone = run(spec.build_task(), spec.run_config()).summary()
    for name in ("position_error_m", "angle_error_deg", "iterations_mean", "solves"):
        assert recs["x"][name] == alone[name], name
    assert recs["x"]["status"] == "ok" and recs["x"]["error"] == ""
    assert recs["x"]["settings.mpc.horizon"] == 20  # the run's own settings, flattened
    # resume: nothing left to run; a rerun of one missing record runs only that one
    assert plan_sweep(plan.specs, store).pending == ()
    store.path(spec).unlink()
    assert plan_sweep(plan.specs, store).pending == (spec,)
    assert not list(tmp_path.glob("records/.*.tmp"))


def test_a_raising_run_is_recorded_and_the_others_complete(tmp_path):
    _, _, recs = _sweep(tmp_path, LocalExecutor(2), sweep_fns.raising)
    assert recs["y"]["status"] == "failed" and "forced failure" in recs["y"]["error"]
    assert recs["x"]["status"] == "ok" and recs["x"]["position_error_m"] > 0


def test_runs_fork_from_a_server_that_computed_the_provenance_once():
    from pacro._provenance import provenance

    out = list(LocalExecutor(1).map(sweep_fns.provenance_state, _specs()[:2]))
    assert [r["cached"] for _, r in out] == [True, True]  # no run pays for git and hashing
    assert {r["fingerprint"] for _, r in out} == {provenance()["fingerprint"]}


def test_a_dying_worker_is_recorded_and_the_sweep_goes_on(tmp_path):
    _, _, recs = _sweep(tmp_path, LocalExecutor(1), sweep_fns.segfaulting)
    assert recs["y"]["status"] == "failed"
    assert "worker process died" in recs["y"]["error"] and "-11" in recs["y"]["error"]
    assert recs["x"]["status"] == "ok"
    store = ResultStore(tmp_path)
    assert len(plan_sweep(_specs(), store).pending) == 0
    assert len(plan_sweep(_specs(), store, retry_failed=True).pending) == 1


def test_execute_records_a_run_that_raises():
    spec = RunSpec(task="circle", plane="xz", radius=5.0, revolutions=4, duration=DURATION)
    record = execute(spec)  # a 5 m circle: out of reach, refused before any planning
    assert record["status"] == "failed" and record["error"].startswith("UnreachableTargetError")
    assert record["provenance.fingerprint"]
    assert record["key"] == spec.key and record["task"] == "circle"
    assert 0 < record["host_probe_ms"] < 1e3  # the host's speed just before the run


def test_a_runs_warnings_go_into_its_record_not_onto_the_sweeps_terminal(capfd):
    import logging

    # the standard configuration stretched: 5 mm beyond the reach, run with a warning
    spec = RunSpec(task="setpoint", configuration="standard", controller="mpc", direction="x",
                   distance=0.15, orientation=-1, duration=0.1, horizon=5, factor=1)
    record = execute(spec)
    assert record["status"] == "ok"
    assert record["warnings"].startswith("target 1.264 m from the first joint")
    assert "beyond the reach" not in capfd.readouterr().err
    assert logging.getLogger("pacro").propagate  # as it was
    assert execute(RunSpec(task="setpoint", direction="x", distance=0.1, orientation=-1,
                           duration=0.1, horizon=5, factor=1))["warnings"] == ""


def test_host_probe_times_a_fixed_workload():
    from pacro.experiments.probe import host_probe_ms

    small, large = host_probe_ms(repeats=15, size=1000), host_probe_ms(repeats=15, size=10**6)
    assert 0 < small < large  # a thousand times the work: no clock is that noisy


# -- Dask ---------------------------------------------------------------------------------------


# The ``cluster`` fixture (a 2-worker LocalCluster on loopback) lives in conftest.py.


def test_dask_cluster_matches_local_results(tmp_path, cluster):
    from pacro.experiments import DaskExecutor

    executor = DaskExecutor(cluster.scheduler_address)
    try:
        _, _, on_dask = _sweep(tmp_path / "dask", executor)
    finally:
        executor.close()
    _, _, local = _sweep(tmp_path / "local", LocalExecutor(2))
    for d in ("x", "y"):
        for name in ("status", "position_error_m", "angle_error_deg", "solves"):
            assert on_dask[d][name] == local[d][name], (d, name)


def test_dask_survives_a_killed_worker(tmp_path, cluster):
    from pacro.experiments import DaskExecutor

    executor = DaskExecutor(cluster.scheduler_address)
    try:
        _, _, recs = _sweep(tmp_path, executor, sweep_fns.segfaulting)
    finally:
        executor.close()
    assert recs["y"]["status"] == "failed" and "worker died" in recs["y"]["error"]
    assert recs["x"]["status"] == "ok"


def test_cli_sweep_on_a_scheduler_writes_the_same_table(tmp_path, cluster):
    args = ["sweep", "setpoints", "--controller", "mpc", "--config", "rotated", "--task",
            "x,0.1,-1", "--horizon", "20", "--factor", "4", "--duration", str(DURATION),
            "--no-progress"]  # fmt: skip
    on_dask = CliRunner().invoke(main, [*args, "--scheduler", cluster.scheduler_address,
                                        "--out", str(tmp_path / "d")])  # fmt: skip
    assert on_dask.exit_code == 0, on_dask.output
    local = CliRunner().invoke(main, [*args, "--out", str(tmp_path / "l")])
    assert local.exit_code == 0, local.output
    columns = ["key", "status", "position_error_m", "angle_error_deg", "solves"]
    d = pd.read_parquet(tmp_path / "d" / "results.parquet")[columns]
    loc = pd.read_parquet(tmp_path / "l" / "results.parquet")[columns]
    pd.testing.assert_frame_equal(d, loc)


def test_unreachable_scheduler_is_a_one_line_input_error(tmp_path):
    result = CliRunner().invoke(main, ["sweep", "setpoints", "--config", "rotated", "--task",
                                       "x,0.1,-1", "--horizon", "20", "--factor", "4",
                                       "--out", str(tmp_path / "o"), "--scheduler",
                                       "tcp://127.0.0.1:9"])  # fmt: skip
    assert result.exit_code == 2, result.output
    assert "scheduler" in result.output and "Traceback" not in result.output


# -- report and CLI -----------------------------------------------------------------------------


def test_cli_sweep_writes_tables_report_and_resumes(tmp_path):
    out = tmp_path / "sweep"
    args = ["sweep", "setpoints", "--controller", "mpc,pmpc", "--config", "rotated",
            "--task", "x,0.1,-1", "--horizon", "20", "--factor", "4", "--duration",
            str(DURATION), "--workers", "2", "--no-progress", "--out", str(out)]  # fmt: skip
    result = CliRunner().invoke(main, args)
    assert result.exit_code == 0, result.output
    frame = pd.read_parquet(out / "results.parquet")
    assert len(frame) == 2 and set(frame["controller"]) == {"mpc", "pmpc"}
    for column in ("task", "configuration", "controller", "strategy", "preset", "direction",
                   "distance", "orientation", "plane", "horizon", "factor", "beta",
                   "position_error_m", "angle_error_deg", "fell", "status", "error",
                   "solver_time_s", "deadline_misses", "real_time_factor", "wall_time_s",
                   "solve_time_p95_s", "iterations_mean"):  # fmt: skip
        assert column in frame.columns, column
    csv = pd.read_csv(out / "results.csv")
    assert list(csv["key"]) == list(frame["key"])
    report = (out / "report.md").read_text()
    assert "## Falls per cell" in report and "pacro sweep setpoints" in report
    assert (out / "figures" / "setpoint_mpc_fast_default_beta1.png").stat().st_size > 1000
    again = CliRunner().invoke(main, args)
    assert again.exit_code == 0 and "2 already recorded, 0 to run" in again.output
    # the report rebuilds from the records alone
    (out / "report.md").unlink()
    assert CliRunner().invoke(main, ["sweep", "report", str(out)]).exit_code == 0
    assert (out / "report.md").read_text() == report


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--config", "rotated,upside-down"], "upside-down"),
        (["--task", "w,0.1,-1"], "DIRECTION,DISTANCE,ORIENTATION"),
        (["--horizon", "20,x"], "integers"),
        (["--beta", "0"], "must be > 0"),
        (["--strategy", "slow"], "fast, baseline"),
        (["--workers", "2", "--scheduler", "tcp://127.0.0.1:9"], "not both"),
    ],
)
def test_cli_sweep_bad_input_exits_2_before_any_run(tmp_path, args, message):
    out = tmp_path / "o"
    result = CliRunner().invoke(main, ["sweep", "setpoints", "--out", str(out), *args])
    assert result.exit_code == 2, result.output
    assert message in result.output and "Traceback" not in result.output
    assert not (out / "records").exists() or not list((out / "records").iterdir())


def test_cli_sweep_unwritable_out_and_empty_report(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    result = CliRunner().invoke(main, ["sweep", "setpoints", "--config", "rotated", "--task",
                                       "x,0.1,-1", "--out", str(blocker / "sub")])  # fmt: skip
    assert result.exit_code == 2 and "error:" in result.output
    empty = CliRunner().invoke(main, ["sweep", "report", str(tmp_path / "nothing")])
    assert empty.exit_code == 2 and "no run records" in empty.output
    with pytest.raises(OutputError):
        ResultStore(tmp_path / "nothing").load()


def test_report_marks_falls_and_counts_them(tmp_path):
    store = ResultStore(tmp_path)
    store.check_writable()
    specs = _specs()
    for spec, fell in zip(specs, (False, True), strict=True):
        store.write({**spec.grid_keys(), "key": spec.key, "label": spec.label,
                     "status": "fell" if fell else "ok", "error": "", "fell": fell,
                     "position_error_m": 1e-3, "angle_error_deg": 0.1, "solver_time_s": 0.5,
                     "deadline_misses": 0, "wall_time_s": 1.0})  # fmt: skip
    write_report(store)
    text = (tmp_path / "report.md").read_text()
    assert "2 runs: 1 ok, 1 fell, 0 failed." in text
    row = next(line for line in text.splitlines() if line.startswith("| rotated") and
               "0.001" in line)  # fmt: skip
    cells = [c.strip() for c in row.strip("|").split("|")]
    # runs, P(fall) with its Wilson interval (1 of 2: 0.0945 to 0.9055), falls
    assert cells[3:6] == ["2", "0.50 [0.09, 0.91]", "1"]
    assert json.loads(store.path(specs[0]).read_text())["status"] == "ok"
    assert os.path.getsize(tmp_path / "results.parquet") > 0


def _fake(store, spec, status, error_m):
    store.write({**spec.grid_keys(), "key": spec.key, "label": spec.label, "status": status,
                 "error": "", "fell": status == "fell", "position_error_m": error_m,
                 "angle_error_deg": 0.1, "solver_time_s": 0.5, "deadline_misses": 0,
                 "wall_time_s": 1.0})  # fmt: skip


def test_claims_are_judged_on_complete_grids_only(tmp_path):
    from pacro.experiments import check_claims, load_all

    store = ResultStore(tmp_path / "exp1")
    store.check_writable()
    for spec in setpoint_grid():  # synthetic records: f = 4 never falls, standard always does
        fell = spec.configuration == "standard" or (spec.factor == 1 and spec.direction == "x")
        _fake(store, spec, "fell" if fell else "ok", 1e-3 / spec.factor)
    partial = ResultStore(tmp_path / "baseline")
    partial.check_writable()
    for spec in setpoint_grid(strategies=("baseline",))[:10]:
        _fake(partial, spec, "ok", 1e-3)
    claims = {c.title: c for c in check_claims(load_all(tmp_path))}
    factor = claims["Factor 4 does not degrade the results"]
    assert factor.verdict.startswith("MPC fast, default preset, whole grid (648 runs): holds")
    assert "baseline" not in factor.verdict  # 10 of 648 runs: not a dataset
    poor = claims["The standard configuration is poor (near a singularity)"].verdict
    # nothing balanced in standard: the worst error; all 162 fell: resolved
    assert "MPC fast, default preset, whole grid (648 runs): holds" in poor
    assert "P(failure) standard minus " in poor
    beta = claims["beta < 1 is unstable, beta > 1 brings no gain"].verdict
    assert beta == "no beta study below the folder"
    result = CliRunner().invoke(main, ["sweep", "claims", str(tmp_path)])
    assert result.exit_code == 0, result.output
    assert "## 1. Factor 4 does not degrade the results" in (tmp_path / "README.md").read_text()


def test_cli_sweep_paths_runs_a_short_circle(tmp_path):
    out = tmp_path / "paths"
    result = CliRunner().invoke(main, ["sweep", "paths", "--shape", "circle", "--plane", "xz",
                                       "--controller", "mpc", "--config", "rotated",
                                       "--duration", str(DURATION), "--no-progress", "--out",
                                       str(out)])  # fmt: skip
    assert result.exit_code == 0, result.output
    frame = pd.read_csv(out / "results.csv")
    assert list(frame["task"]) == ["circle"] and list(frame["revolutions"]) == [4]
    assert "## Paths" in (out / "report.md").read_text()
    bad = CliRunner().invoke(main, ["sweep", "paths", "--shape", "square", "--out", str(out)])
    assert bad.exit_code == 2 and "circle, spiral, figure-eight" in bad.output


def test_saved_runs_get_pages_that_the_report_links(tmp_path):
    out = tmp_path / "s"
    result = CliRunner().invoke(main, ["sweep", "setpoints", "--controller", "mpc", "--config",
                                       "rotated", "--task", "x,0.1,-1", "--horizon", "20",
                                       "--factor", "4", "--duration", str(DURATION),
                                       "--save-runs", "--no-progress", "--out", str(out)])
    assert result.exit_code == 0, result.output
    key = pd.read_csv(out / "results.csv")["key"][0]
    assert (out / "runs" / key / "index.html").is_file()
    assert f"(runs/{key}/index.html)" in (out / "report.md").read_text()
    # --save-runs changes where, not what: the recorded command is the plain one
    assert "--save-runs" not in (out / "commands.txt").read_text()


def test_robustness_grid_varies_one_factor_at_a_time():
    from pacro.experiments import BASE_TASKS, robustness_grid
    from pacro.experiments.robustness import factor_of

    grid = robustness_grid()
    assert len(grid) == len(BASE_TASKS) * 34 + 4 and len({s.key for s in grid}) == len(grid)
    factors = [factor_of(s.grid_keys()) for s in grid]
    assert factors.count(("nominal", "")) == len(BASE_TASKS)
    assert ("plant_pendulum_mass", 0.4) in factors and ("delay_steps", 4) in factors
    assert factors.count(("plant_friction+plant_pendulum_mass", "identified, 0.55")) == 2
    heavy = next(s for s in grid if s.plant_pendulum_mass == 0.6)
    config = heavy.run_config()
    assert config.plant.pendulum_mass == 0.6 and config.model.pendulum_mass is None


def test_push_search_bisects_the_largest_recovered_impulse(tmp_path):
    from pacro.experiments import PushResult, push_search

    store = ResultStore(tmp_path)
    store.check_writable()
    results = [r for r in push_search(store, LocalExecutor(2), high=0.4, iterations=7,
                                      fn=sweep_fns.push_threshold)  # fmt: skip
               if isinstance(r, PushResult)]
    assert len(results) == 4 * 4  # tasks x directions
    for r in results:
        limit = 0.13 if r.axis == "x" else 0.05
        assert r.recovered <= limit < r.failed and r.failed - r.recovered <= 0.4 / 2**7 + 1e-9
    # a rerun finds every bisection step recorded and runs nothing new
    again = list(push_search(store, LocalExecutor(2), high=0.4, iterations=7,
                             fn=sweep_fns.push_threshold))  # fmt: skip
    assert all(isinstance(r, PushResult) for r in again)


def test_workers_do_not_rerun_the_callers_main_script(monkeypatch):
    import sys
    import types

    from pacro.experiments.executors import _main_not_rerun

    fake = types.ModuleType("__main__")
    fake.__file__ = "/nowhere/pacro"
    monkeypatch.setitem(sys.modules, "__main__", fake)
    with _main_not_rerun():
        assert not hasattr(sys.modules["__main__"], "__file__")
    assert fake.__file__ == "/nowhere/pacro"


def _fake_sweep(folder, strategy, statuses, misses, probes=None):
    import json as _json

    (folder / "records").mkdir(parents=True)
    for i, (status, miss) in enumerate(zip(statuses, misses, strict=True)):
        rec = {"task": "setpoint", "controller": "mpc", "configuration": "rotated",
               "horizon": 20, "factor": 4 if i < 2 else 1, "direction": "x", "distance": 0.1,
               "orientation": 1 if i % 2 else -1, "beta": 1.0, "preset": "default",
               "strategy": strategy, "status": status, "deadline_misses": miss,
               "solver_time_s": 1.0 if strategy == "fast" else 10.0, "key": f"{strategy}{i}"}
        if probes is not None:
            rec["host_probe_ms"] = probes[i]
        (folder / "records" / f"{strategy}{i}.json").write_text(_json.dumps(rec))


def test_compare_reports_the_host_probe_of_runs_with_misses(tmp_path):
    from pacro.experiments import compare, comparison_markdown

    _fake_sweep(tmp_path / "a", "fast", ["ok"] * 4, [0, 3, 0, 5], [0.2, 0.5, 0.3, 0.7])
    _fake_sweep(tmp_path / "b", "baseline", ["ok"] * 4, [9] * 4)
    c = compare(tmp_path / "a", tmp_path / "b")
    assert c.probe_ms == pytest.approx((0.4, 0.6))
    assert "0.400 ms median over fast's runs, 0.600 ms over those with misses" in (
        comparison_markdown(c))
    _fake_sweep(tmp_path / "old", "fast", ["ok"] * 4, [0, 3, 0, 5])  # records before the probe
    assert "host probe" not in comparison_markdown(compare(tmp_path / "old", tmp_path / "b"))


def test_compare_matches_runs_and_counts_cells(tmp_path):
    from pacro.experiments import compare

    _fake_sweep(tmp_path / "a", "fast", ["fell", "ok", "ok", "ok"], [0, 3, 0, 0])
    _fake_sweep(tmp_path / "b", "baseline", ["ok", "ok", "fell", "fell"], [9, 9, 9, 9])
    c = compare(tmp_path / "a", tmp_path / "b")
    assert (c.name_a, c.name_b, c.runs, c.unmatched) == ("fast", "baseline", 4, 0)
    f4 = c.cells[c.cells["factor"] == 4].iloc[0]
    assert (f4.falls_a, f4.falls_b, f4.a_only, f4.misses_a, f4.runs_missing_a) == (1, 0, 1, 3, 1)
    assert list(c.worse_cells["factor"]) == [4]
    assert c.solver_ratio == pytest.approx(10.0)
    # per controller, paired: 1 fall against 2, no run where both fell
    row = c.summary.iloc[0]
    assert (row.runs, row.falls_a, row.falls_b) == (4, 1, 2)
    assert row.falls_difference[0] == pytest.approx(-0.25)
    assert row.falls_difference[1] < -0.25 < row.falls_difference[2]
    result = CliRunner().invoke(main, ["sweep", "compare", str(tmp_path / "a"),
                                       str(tmp_path / "b"), "--out", str(tmp_path / "c.md")])
    assert result.exit_code == 0, result.output
    text = (tmp_path / "c.md").read_text()
    assert "worse" not in text.split("\n")[0] and "1 of 2" in text and "(10.0x)" in text


def test_two_sweeps_of_one_strategy_are_told_apart_by_their_code_versions(tmp_path):
    import json as _json

    from pacro.experiments.compare import compare, summary_table

    for side, commit, statuses in (("new", "a" * 40, ["ok"] * 4),
                                   ("old", "b" * 40, ["fell", "fell", "fell", "ok"])):
        _fake_sweep(tmp_path / side / "survive", "fast", statuses, [0] * 4)
        for f in (tmp_path / side / "survive" / "records").iterdir():
            rec = _json.loads(f.read_text())
            f.write_text(_json.dumps({**rec, "provenance.git_commit": commit}))
    c = compare(tmp_path / "new" / "survive", tmp_path / "old" / "survive")
    assert (c.name_a, c.name_b) == ("aaaaaaaa", "bbbbbbbb")
    row = summary_table(c).iloc[0]  # each side its own column, not one over the other
    assert row["P(fall) aaaaaaaa"].startswith("0.00") and row["P(fall) bbbbbbbb"].startswith(
        "0.75")  # fmt: skip


def test_compare_rejects_folders_without_common_runs(tmp_path):
    _fake_sweep(tmp_path / "a", "fast", ["ok"], [0])
    result = CliRunner().invoke(main, ["sweep", "compare", str(tmp_path / "a"),
                                       str(tmp_path / "missing")])
    assert result.exit_code == 2 and "no run records" in result.output
    assert "Traceback" not in result.output


def test_expectations_are_computed_from_the_tables():
    from pacro.experiments.robustness import expectations

    levels = pd.DataFrame({
        "label": ["a"] * 4, "controller": ["pmpc"] * 4, "strategy": ["fast"] * 4,
        "factor": ["pendulum_latency_s", "pendulum_latency_s", "joint_noise", "joint_noise"],
        "level": ["0.004", "0.008", "0.001", "0.003"], "ok": [False, False, True, False],
        "position_error_m": [0.1] * 4, "angle_error_deg": [1.0] * 4})  # fmt: skip
    delay = pd.DataFrame({"label": ["a"], "controller": ["pmpc"], "strategy": ["fast"],
                          "largest delay survived [steps]": [2]})  # fmt: skip
    goal = pd.DataFrame({"met": [True, False]})
    lines = expectations({"levels": levels, "delay": delay, "goal": goal})
    text = "\n".join(lines)
    assert "1 of 2 runs balance within" in text
    assert "2 simulation steps (4 ms) late" in text
    assert "4 ms old" in text and "every task fall" in text
    assert "noise up to 0.001 rad (1 of 2 runs balance)" in text
    levels.loc[0, "ok"] = True
    assert "Pendulum latency: 1 of 2 runs balance (up to 4 ms)" in "\n".join(
        expectations({"levels": levels, "delay": delay, "goal": goal}))


def test_compare_reports_a_malformed_record_in_one_line(tmp_path):
    _fake_sweep(tmp_path / "a", "fast", ["ok"], [0])
    _fake_sweep(tmp_path / "b", "baseline", ["ok"], [0])
    (tmp_path / "b" / "records" / "broken.json").write_text("{not json")
    result = CliRunner().invoke(main, ["sweep", "compare", str(tmp_path / "a"),
                                       str(tmp_path / "b")])
    assert result.exit_code == 2 and "broken.json: not a run record" in result.output
    assert "Traceback" not in result.output and len(result.output.strip().splitlines()) == 1
    assert not (tmp_path / "a" / "comparison.md").exists()


def test_runs_of_another_estimator_are_not_paired_with_each_other(tmp_path):
    import json as _json

    from pacro.experiments.compare import compare

    for side, statuses in (("new", ["ok"] * 4), ("old", ["fell"] * 4)):
        _fake_sweep(tmp_path / side, "fast", statuses, [0] * 4)
        for f in (tmp_path / side / "records").iterdir():
            rec = _json.loads(f.read_text())
            estimator = "luenberger" if side == "new" and rec["key"] == "fast3" else "ekf"
            f.write_text(_json.dumps({**rec, "estimator": estimator,
                                      "provenance.git_commit": side[0] * 40}))
    c = compare(tmp_path / "new", tmp_path / "old")
    # the lab's observer's run has no partner: 3 pairs, and 1 + 1 runs unpaired
    assert c.summary.iloc[0].runs == 3 and c.unmatched == 2


def test_sigterm_of_a_benchmark_leaves_no_process_behind(tmp_path):
    import signal
    import subprocess
    import sys
    import time

    import psutil

    proc = subprocess.Popen([sys.executable, "-m", "pacro.cli", "benchmark", "speed",
                             "--horizons", "5", "--factors", "1", "--no-extra", "--out",
                             str(tmp_path)], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)  # fmt: skip
    me = psutil.Process(proc.pid)
    deadline, family = time.monotonic() + 120, []
    # the resource tracker, the forkserver (done preloading pacro) and a run it forked
    while time.monotonic() < deadline and len(family) < 3:
        family = me.children(recursive=True)
        time.sleep(0.2)
    assert len(family) >= 3, "no run started"
    proc.send_signal(signal.SIGTERM)
    assert proc.wait(timeout=60) != 0
    gone, alive = psutil.wait_procs(family, timeout=3)  # a run left to itself lasts seconds
    assert not alive, [' '.join(p.cmdline())[:160] for p in alive]
