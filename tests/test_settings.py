"""Strategies resolve every setting once; records store the resolution and replay from it."""

import dataclasses
import json

import crocoddyl
import numpy as np
import pytest
from click.testing import CliRunner
from wam_factory import rotated_factory

from pacro.cli import main
from pacro.control import (
    CircleTask,
    MpcSettings,
    RunConfig,
    SetpointTask,
    load_settings,
    resolve,
    resolve_run,
    run,
    settings_from,
    settings_record,
)
from pacro.control.strategy import CROCODDYL_LINE_SEARCH, CROCODDYL_STOP_THRESHOLD
from pacro.exceptions import ParameterError


def _nones(obj, path=""):
    """Paths of the None fields of a dataclass tree."""
    found = []
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        if value is None:
            found.append(path + f.name)
        elif dataclasses.is_dataclass(value):
            found += _nones(value, f"{path}{f.name}.")
    return found


@pytest.mark.parametrize("strategy", ["fast", "baseline"])
@pytest.mark.parametrize("controller", ["pmpc", "mpc"])
@pytest.mark.parametrize("kind", ["setpoint", "path"])
@pytest.mark.parametrize(("horizon", "factor"), [(5, 1), (20, 4)])
def test_resolution_leaves_nothing_to_a_default(strategy, controller, kind, horizon, factor):
    r = resolve(MpcSettings(horizon=horizon, factor=factor, strategy=strategy), controller, kind)
    assert _nones(r.mpc) == []
    assert (r.preplan is None) == (controller == "mpc")
    if r.preplan is not None:
        assert _nones(r.preplan_problem) == []
    assert r.mpc.solver.iterations_rule  # the cap says why


def test_explicit_defaults_are_crocoddyls():
    factory = rotated_factory()
    problem, _ = factory.build(3, 0.008)
    solver = crocoddyl.SolverBoxFDDP(problem)
    assert solver.th_stop == CROCODDYL_STOP_THRESHOLD
    assert tuple(solver.alphas) == CROCODDYL_LINE_SEARCH


def test_user_settings_win_and_are_validated_there():
    r = resolve(MpcSettings(max_iterations=7, feedback=True, stop_threshold=1e-6,
                            line_search=(1.0, 0.25), tail_nodes=3), "mpc", "setpoint")
    s = r.mpc.solver
    assert (s.max_iterations, s.iterations_rule, s.stop_threshold) == (7, "given", 1e-6)
    assert s.line_search == (1.0, 0.25) and r.mpc.feedback and r.mpc.tail_nodes == 3
    with pytest.raises(ParameterError, match="line_search"):
        MpcSettings(line_search=(2.0,))
    with pytest.raises(ParameterError, match="stop_threshold"):
        MpcSettings(stop_threshold=-1.0)


def test_resolved_settings_round_trip_through_json():
    for task, controller in ((SetpointTask(), "pmpc"), (CircleTask(), "mpc")):
        settings = resolve_run(task, RunConfig(controller=controller, duration=0.5))
        text = json.dumps(settings_record(task, settings), default=float)
        task2, settings2 = settings_from(json.loads(text))
        assert task2 == task and settings2 == settings


def test_a_run_replays_from_its_summary_and_its_sweep_record(tmp_path):
    from pacro.experiments.record import flatten

    for task, controller, strategy in ((SetpointTask("y", 0.05, 1), "mpc", "fast"),
                                       (SetpointTask(), "pmpc", "baseline"),
                                       (CircleTask(omega=1), "pmpc", "fast")):  # fmt: skip
        config = RunConfig(controller=controller, duration=0.3,
                           mpc=MpcSettings(horizon=10, factor=2, strategy=strategy))
        first = run(task, config)
        summary = json.loads(json.dumps(first.summary(), default=float))
        for source in (summary, flatten(summary)):
            again = run(*settings_from(source))
            assert again.settings == first.settings
            assert again.metrics.position_error_m == first.metrics.position_error_m
            np.testing.assert_array_equal(again.record.tau, first.record.tau)


def test_show_settings_prints_what_settings_replays(tmp_path):
    shown = CliRunner().invoke(main, ["run-setpoint", "--controller", "mpc", "--horizon", "10",
                                      "--factor", "2", "--duration", "0.3", "--show-settings"])
    assert shown.exit_code == 0, shown.output
    record = json.loads(shown.output)
    assert record["settings"]["mpc"]["solver"]["max_iterations"] == 6
    assert not (tmp_path / "out").exists()
    path = tmp_path / "settings.json"
    path.write_text(shown.output)
    direct = CliRunner().invoke(main, ["run-setpoint", "--controller", "mpc", "--horizon", "10",
                                       "--factor", "2", "--duration", "0.3"])
    replayed = CliRunner().invoke(main, ["run-setpoint", "--settings", str(path)])
    assert replayed.exit_code == 0 and direct.exit_code == 0
    assert _figures(replayed.output) == _figures(direct.output)


def _figures(text: str) -> list[str]:
    """The printed lines that do not depend on the clock."""
    return [line for line in text.splitlines()
            if line.split("  ")[0] in ("task", "controller", "fell", "torque rate J1..J4")
            or "error" in line]  # fmt: skip


def test_command_line_options_override_the_settings_file(tmp_path):
    path = tmp_path / "s.json"
    path.write_text(CliRunner().invoke(main, ["run-setpoint", "--controller", "mpc",
                                              "--duration", "0.3", "--show-settings"]).output)
    shorter = json.loads(CliRunner().invoke(main, ["run-setpoint", "--settings", str(path),
                                                   "--duration", "0.2", "--show-settings"]).output)
    assert shorter["settings"]["duration"] == 0.2 and shorter["settings"]["controller"] == "mpc"
    # H changes what the strategy decides: it resolves again (H 5 f 4 fits 20 iterations)
    h5 = json.loads(CliRunner().invoke(main, ["run-setpoint", "--settings", str(path),
                                              "--horizon", "5", "--show-settings"]).output)
    assert h5["settings"]["mpc"]["horizon"] == 5
    assert h5["settings"]["mpc"]["solver"]["max_iterations"] == 20
    other_task = json.loads(CliRunner().invoke(main, ["run-setpoint", "--settings", str(path),
                                                      "--direction", "z",
                                                      "--show-settings"]).output)
    assert other_task["task_settings"]["direction"] == "z"
    wrong = CliRunner().invoke(main, ["run-circle", "--settings", str(path)])
    assert wrong.exit_code == 2 and "setpoint" in wrong.output


@pytest.mark.parametrize("content", ["not json", "[1, 2]", '{"task": "setpoint"}',
                                     '{"task": "warp", "settings": {"a": 1}}'])
def test_bad_settings_files_are_one_line_errors(tmp_path, content):
    path = tmp_path / "bad.json"
    path.write_text(content)
    result = CliRunner().invoke(main, ["run-setpoint", "--settings", str(path)])
    assert result.exit_code == 2 and result.output.count("\n") == 1, result.output
    missing = CliRunner().invoke(main, ["run-setpoint", "--settings", str(tmp_path / "no.json")])
    assert missing.exit_code == 2 and "no.json" in missing.output


def test_an_older_record_resolves_again_unless_it_used_a_removed_option():
    task = SetpointTask()
    request = dataclasses.asdict(RunConfig(controller="mpc", duration=0.3))
    request["mpc"].update(deadline_guard=False, warm_start=None, feedback_scaling=None)
    old = {"task": "setpoint", "task_settings": {"direction": "x", "distance": 0.1,
                                                 "orientation": -1}, "settings": request}
    _, settings = settings_from(old)
    assert settings == resolve_run(task, RunConfig(controller="mpc", duration=0.3))
    request["mpc"]["deadline_guard"] = True
    with pytest.raises(ParameterError, match="deadline_guard"):
        settings_from(old)


def test_load_settings_reads_a_summary_file(tmp_path):
    result = run(SetpointTask(), RunConfig(controller="mpc", duration=0.1))
    path = tmp_path / "summary.json"
    path.write_text(json.dumps(result.summary(), default=float))
    task, settings = load_settings(path)
    assert task == SetpointTask() and settings == result.settings


def test_threads_change_the_time_not_the_numbers():
    import os

    task = SetpointTask()
    one = run(task, RunConfig(duration=0.3, mpc=MpcSettings(threads=1)))
    two = run(task, RunConfig(duration=0.3, mpc=MpcSettings(threads=2)))
    np.testing.assert_array_equal(one.record.tau, two.record.tau)
    assert one.settings.mpc.problem.threads == 1
    assert two.settings.mpc.problem.threads == min(2, len(os.sched_getaffinity(0)))


def test_a_pinned_process_resolves_and_runs_one_thread():
    import os

    cores = os.sched_getaffinity(0)
    try:
        os.sched_setaffinity(0, {max(cores)})
        settings = resolve_run(SetpointTask(), RunConfig(duration=0.1))
        assert settings.mpc.problem.threads == 1
        from pacro.control import prepare

        wide = dataclasses.replace(settings, mpc=dataclasses.replace(
            settings.mpc, problem=dataclasses.replace(settings.mpc.problem, threads=2)))
        prepared = prepare(SetpointTask(), wide)  # a record made on two cores, replayed on one
        assert prepared.config.mpc.problem.threads == 1
        assert prepared.controller.problem.nthreads == 1
    finally:
        os.sched_setaffinity(0, cores)
