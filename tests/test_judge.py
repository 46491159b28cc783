"""The judge: the pre-registered set, the paired verdict, a planted regression, bad input."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
import sweep_fns  # noqa: I001  (tests/ is on sys.path)
from click.testing import CliRunner

from pacro.cli import main
from pacro.experiments import LocalExecutor, RunSpec, plan_sweep, run_sweep
from pacro.experiments.judge import (
    JudgeInputError,
    JudgeSet,
    Thresholds,
    judge,
    load_judge_set,
    load_thresholds,
    mcnemar_p,
    median_ratio,
    prepare_folder,
    verdict_markdown,
)


def test_the_pre_registered_set_and_thresholds_load_and_say_why():
    s = load_judge_set()
    assert {k: len(v) for k, v in s.slices.items()} == {"exp1": 72, "falls": 77,
                                                         "holdout": 32, "rig": 45,
                                                         "mismatch": 36}  # fmt: skip
    assert all(s.why.values())
    assert {(x.controller, x.configuration, x.horizon, x.factor) for x in s.slices["exp1"]} \
        == {(c, g, h, f) for c in ("mpc", "pmpc") for g in ("standard", "standard-angled",
            "rotated", "human-like") for h in (5, 10, 20) for f in (1, 2, 4)}  # fmt: skip
    rig = s.slices["rig"]
    assert {x.controller for x in rig} == {"mpc", "pmpc", "lqr"}
    assert {x.noise_seed for x in rig} == {0, 1, 2} and all(x.markers == 4 for x in rig)
    assert sum(x.task == "reference" for x in rig) == 9
    # the rig is the drawn plant and the controller's nominal model, the eight's too
    assert all(("plant_uncertainty", "lab") in x.settings and ("friction", "lab-wam")
               in x.settings for x in rig)  # fmt: skip
    mismatch = s.slices["mismatch"]
    assert sum(("friction", "none") in x.settings for x in mismatch) == 9
    assert sum(x.plant_pendulum_mass == 0.6 for x in mismatch) == 9
    assert len(s.specs()) == len({x.key for x in s.specs()})  # each run once
    assert all(x.strategy == "baseline" for x in s.specs(["exp1"], "baseline"))
    t = load_thresholds()
    assert t.net_failures == 2 and set(t.why) >= {"net_failures", "error_ratio", "mcnemar_p"}


def test_the_statistics():
    assert mcnemar_p(0, 0) == 1.0
    assert mcnemar_p(5, 0) == pytest.approx(1 / 32)
    assert mcnemar_p(0, 5) == 1.0
    med, lo, hi = median_ratio(np.full(20, 2.0), np.ones(20), 500, 0)
    assert (med, lo, hi) == (2.0, 2.0, 2.0)
    a = np.random.default_rng(1).uniform(0.9, 1.1, 200)
    med, lo, hi = median_ratio(a, np.ones(200), 2000, 0)
    assert lo < 1.0 < hi and lo < med < hi


def _judge_folder(path, judge_set, fn=None):
    store = prepare_folder(path, judge_set, "fast")
    plan = plan_sweep(judge_set.specs(), store)
    records = list(run_sweep(plan, store, LocalExecutor(2), fn) if fn else
                   run_sweep(plan, store, LocalExecutor(2)))  # fmt: skip
    return records


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    specs = [RunSpec(controller="mpc", configuration="rotated", direction=d, distance=0.1,
                     orientation=o, duration=1.5) for d in "xyz" for o in (-1, 1)]  # fmt: skip
    judge_set = JudgeSet.of({"small": specs}, {"small": "six short MPC setpoints"})
    root = tmp_path_factory.mktemp("judge")
    _judge_folder(root / "ref", judge_set)
    return judge_set, root


def test_a_rerun_of_the_same_code_is_judged_the_same(small):
    judge_set, root = small
    _judge_folder(root / "again", judge_set)
    v = judge(root / "ref", root / "again", judge_set, load_thresholds())
    assert v.verdict == "same" and not v.regression
    (s,) = v.slices
    assert (s.runs, s.paired, s.identical) == (6, 6, 6)
    assert s.error_ratio[:2] == (1.0, 1.0)
    assert v.line().startswith("judge: same (6 of 6 paired runs identical")


def test_a_planted_regression_is_caught(small):
    judge_set, root = small
    _judge_folder(root / "weak", judge_set, sweep_fns.weakened)
    v = judge(root / "ref", root / "weak", judge_set, load_thresholds())
    assert v.regression, v.line()
    assert "regression" in v.line() and "small:" in v.line()
    page = verdict_markdown(v, "pacro judge ...")
    assert "| small | 6 | 6 |" in page


def test_the_thresholds_decide_from_the_pairs():
    t = Thresholds()
    idx = [f"k{i}" for i in range(40)]
    ref = pd.DataFrame({"status": "ok", "outcome": "balanced", "position_error_m": 1e-3,
                        "angle_error_deg": 0.1}, index=idx)  # fmt: skip
    from pacro.experiments.judge import _slice_verdict

    new = ref.copy()
    new.loc[idx[:2], ["status", "outcome"]] = ["fell", "fell"]  # two new falls: 5 % of 40
    assert _slice_verdict("s", 40, ref, new, t).regressions
    new = ref.copy()
    new.loc[idx[:1], ["status", "outcome"]] = ["fell", "fell"]  # one: noise
    assert not _slice_verdict("s", 40, ref, new, t).regressions
    new = ref.copy()
    new["position_error_m"] = 1.05e-3  # 5 % worse: within 10 %
    assert not _slice_verdict("s", 40, ref, new, t).regressions
    new["position_error_m"] = 1.3e-3
    assert "tip error" in _slice_verdict("s", 40, ref, new, t).regressions[0]


def test_bad_input_is_a_one_line_error_before_any_run(small, tmp_path):
    judge_set, root = small
    bad = CliRunner().invoke(main, ["judge", "--out", str(tmp_path / "x"), "--slice", "nope"])
    assert bad.exit_code == 2 and "valid choices: exp1, falls, holdout, rig" in bad.output
    bad = CliRunner().invoke(main, ["judge", "--out", str(tmp_path / "x"), "--against",
                                    str(root / "ref")])  # a reference of another set
    assert bad.exit_code == 2 and "not of this set" in bad.output, bad.output
    assert not (tmp_path / "x").exists()  # nothing written, nothing run
    bad = CliRunner().invoke(main, ["judge", "--out", str(tmp_path / "x"), "--against",
                                    str(tmp_path)])  # not a judge folder
    assert bad.exit_code == 2 and "not a judge folder" in bad.output
    mixed = root / "mixed"
    mixed.mkdir()
    (mixed / "judge.json").write_text((root / "ref" / "judge.json").read_text())
    (mixed / "records").mkdir()
    for i, f in enumerate(sorted((root / "ref" / "records").glob("*.json"))):
        rec = json.loads(f.read_text())
        rec["provenance.fingerprint"] = f"v{i % 2}"
        (mixed / "records" / f.name).write_text(json.dumps(rec))
    with pytest.raises(JudgeInputError, match="several code versions"):
        judge(mixed, root / "ref", judge_set, load_thresholds())
    with pytest.raises(JudgeInputError, match="another set|holds the judge"):
        prepare_folder(root / "ref", load_judge_set(), "fast")


def test_a_sample_is_stratified_seeded_and_the_same_for_every_strategy():
    from collections import Counter

    from pacro.experiments import setpoint_grid
    from pacro.experiments.grid import sample_cells

    both = setpoint_grid(controllers=("mpc", "pmpc"), strategies=("fast", "baseline"))
    s = sample_cells(both, 160, seed=3)
    assert Counter((x.controller, x.strategy) for x in s) == {
        ("mpc", "fast"): 160, ("mpc", "baseline"): 160, ("pmpc", "fast"): 160,
        ("pmpc", "baseline"): 160}  # fmt: skip
    strata = Counter((x.configuration, x.horizon, x.factor) for x in s
                     if x.controller == "mpc" and x.strategy == "fast")  # fmt: skip
    assert len(strata) == 36 and set(strata.values()) == {4, 5}  # 160 over 36 strata
    cells = lambda specs: {(x.controller, x.configuration, x.horizon, x.factor, x.label)  # noqa: E731
                           for x in specs}  # fmt: skip
    fast = sample_cells(setpoint_grid(controllers=("mpc", "pmpc")), 160, seed=3)
    assert cells(fast) == cells(s)  # a separate sweep of one strategy draws the same cells
    assert cells(sample_cells(both, 160, seed=4)) != cells(s)
    assert sample_cells(both, 160, seed=3) == s
