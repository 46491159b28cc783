"""Computation delay: fixed, measured on the wall clock, or drawn from measured solve times."""

import json

import numpy as np
import pytest
from click.testing import CliRunner

from pacro.cli import main
from pacro.control import RunConfig, SetpointTask, resolve_run, run
from pacro.control.delays import (
    DelayDraws,
    distribution_key,
    distribution_names,
    parse_compute_delay,
    preset_delay,
    steps_of,
)
from pacro.exceptions import ParameterError
from pacro.rig import LAB, get_preset


def test_the_committed_distributions_are_quantiles_of_measured_solves():
    assert set(distribution_names()) == {"pmpc/setpoint", "pmpc/path", "mpc/setpoint",
                                         "mpc/path"}  # fmt: skip
    for key in distribution_names():
        q = DelayDraws(key, 0).quantiles
        assert q.size == 101 and np.all(np.diff(q) >= 0) and 1e-4 < q[50] < 0.05


def test_draws_replay_per_seed_and_follow_the_distribution():
    a, b, c = DelayDraws("pmpc/setpoint", 3), DelayDraws("pmpc/setpoint", 3), \
        DelayDraws("pmpc/setpoint", 4)  # fmt: skip
    xs = [a.draw() for _ in range(2000)]
    assert xs == [b.draw() for _ in range(2000)]
    assert xs[:50] != [c.draw() for _ in range(50)]
    a.reset()
    assert a.draw() == xs[0]
    q = a.quantiles
    assert np.median(xs) == pytest.approx(q[50], rel=0.1)
    assert min(xs) >= q[0] and max(xs) <= q[-1]


def test_parsing_and_steps():
    assert parse_compute_delay("drawn").source == "drawn"
    assert parse_compute_delay("measured").measured and parse_compute_delay(3).steps == 3
    for bad in ("-1", "soon", 1.5, True):
        with pytest.raises(ParameterError):
            parse_compute_delay(bad)
    assert steps_of(0.0031, 0.002, 1, 76) == 2 and steps_of(1.0, 0.002, 1, 76) == 76
    assert steps_of(0.0001, 0.002, 1, 76) == 1
    assert preset_delay(LAB.overrides) == "drawn"
    assert distribution_key("pmpc", "circle") == "pmpc/path" and distribution_key("lqr", "x") == ""


def test_the_rig_draws_its_delay_and_records_which():
    config = get_preset("lab").apply(RunConfig(duration=0.3))
    settings = resolve_run(SetpointTask("x", 0.1, -1), config)
    assert settings.mpc.measured_delay and settings.mpc.delay_source == "drawn"
    assert settings.mpc.delay_distribution == "pmpc/setpoint"
    assert settings.mpc.delay_seed == config.sensing.seed


def test_a_drawn_delay_replays_bit_for_bit_and_differs_from_a_fixed_one():
    from dataclasses import replace

    base = RunConfig(duration=0.4)
    drawn = replace(base, mpc=replace(base.mpc, measured_delay=True, delay_source="drawn"))
    task = SetpointTask("x", 0.1, -1)
    first, second = run(task, drawn), run(task, drawn)
    np.testing.assert_array_equal(first.record.tau, second.record.tau)
    fixed = run(task, replace(base, mpc=replace(base.mpc, compute_delay=1)))
    assert not np.array_equal(first.record.tau, fixed.record.tau)


def test_the_cli_takes_drawn_and_refuses_nonsense(tmp_path):
    ok = CliRunner().invoke(main, ["run-setpoint", "--compute-delay", "drawn", "--duration",
                                   "0.1", "--show-settings"])  # fmt: skip
    assert ok.exit_code == 0, ok.output
    mpc = json.loads(ok.output)["settings"]["mpc"]
    assert mpc["delay_source"] == "drawn" and mpc["delay_distribution"] == "pmpc/setpoint"
    bad = CliRunner().invoke(main, ["run-setpoint", "--compute-delay", "later"])
    assert bad.exit_code == 2 and "drawn" in bad.output
    fixed = CliRunner().invoke(main, ["run-setpoint", "--rig", "lab", "--compute-delay", "2",
                                      "--show-settings"])  # fmt: skip
    mpc = json.loads(fixed.output)["settings"]["mpc"]
    assert mpc["compute_delay"] == 2 and not mpc["measured_delay"]  # the option given wins


def test_a_store_with_fixed_and_drawn_delays_writes_its_tables(tmp_path):
    from pacro.experiments import ResultStore, RunSpec
    from pacro.experiments.record import failed_record

    store = ResultStore(tmp_path / "s")
    for delay in (1, "drawn"):
        spec = RunSpec(direction="x", distance=0.1, orientation=-1, compute_delay=delay)
        store.write(failed_record(spec, "test", 0.0, 0.5))
    frame = store.load()
    assert sorted(frame["compute_delay"]) == ["1", "drawn"]
    assert all(p.is_file() for p in store.write_tables(frame))  # parquet: one type a column
