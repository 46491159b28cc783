"""Claims judged on sampled draws, with intervals; two strategies paired on the same cells."""

import math

import numpy as np
import pytest
from click.testing import CliRunner

from pacro.cli import main
from pacro.exceptions import OutputError
from pacro.experiments import ResultStore, setpoint_grid
from pacro.experiments.claims import check_claims, load_all, sample_of
from pacro.experiments.grid import sample_cells
from pacro.experiments.rates import (
    difference,
    median_ratio,
    paired_difference,
    ratio_of_medians,
    wilson,
)


def test_newcombe_difference_matches_the_published_example():
    # Newcombe (1998), Stat. Med. 17:873, example (a): 56/70 - 48/80, method 10.
    d, lo, hi = difference(56, 70, 48, 80)
    assert d == pytest.approx(0.2) and lo == pytest.approx(0.0524, abs=1e-4)
    assert hi == pytest.approx(0.3339, abs=1e-4)


def test_paired_difference_narrows_with_correlation_and_keeps_zero_inside_when_equal():
    # The same marginals, 10 of 40 events each: uncorrelated pairs against concordant ones.
    loose = paired_difference(0, 10, 10, 40)
    tight = paired_difference(9, 1, 1, 40)
    assert loose[0] == tight[0] == 0.0
    assert tight[2] - tight[1] < loose[2] - loose[1]
    assert loose[1] < 0 < loose[2]
    # No discordant pair and no event: the difference is 0, the interval still has width.
    d, lo, hi = paired_difference(0, 0, 0, 50)
    assert d == 0 and lo < 0 < hi and hi <= wilson(0, 50)[1] + 1e-12
    with pytest.raises(ValueError, match="exceed"):
        paired_difference(30, 30, 0, 50)


def test_median_ratios_are_seeded_and_cover_the_truth():
    rng = np.random.default_rng(3)
    a, b = rng.lognormal(0, 0.3, 200), rng.lognormal(np.log(2), 0.3, 200)
    r = ratio_of_medians(a, b)
    assert r == ratio_of_medians(a, b) and r[1] < 0.5 < r[2] < 0.65
    paired = median_ratio(a, a * 2)
    assert paired == pytest.approx((0.5, 0.5, 0.5))
    assert all(math.isnan(x) for x in ratio_of_medians([], b))


def test_a_folder_says_which_draw_it_holds():
    assert sample_of(["pacro sweep setpoints --out x"]) == (0, 0)
    assert sample_of(["pacro sweep setpoints --sample 160 --out x"]) == (160, 0)
    assert sample_of(["pacro sweep setpoints --sample=8 --sample-seed 3 --out x"]) == (8, 3)
    with pytest.raises(OutputError, match="several samples"):
        sample_of(["pacro sweep setpoints --sample 8", "pacro sweep setpoints --sample 9"])


def _write(root, name, specs, command, fell):
    store = ResultStore(root / name)
    store.check_writable()
    store.add_command(command)
    for spec in specs:
        f = fell(spec)
        store.write({**spec.grid_keys(), "key": spec.key, "label": spec.label,
                     "status": "fell" if f else "ok", "error": "", "fell": f,
                     "position_error_m": (2e-3 if spec.strategy == "baseline" else 1e-3)
                     * (1 + spec.horizon / 100), "angle_error_deg": 0.1,
                     "solver_time_s": 5.0 if spec.strategy == "baseline" else 0.5,
                     "deadline_misses": 0, "wall_time_s": 1.0})  # fmt: skip


def test_claims_are_judged_on_samples_and_the_strategies_paired(tmp_path):
    grid = setpoint_grid(controllers=("mpc", "pmpc"), strategies=("fast", "baseline"))
    drawn = sample_cells(grid, 20, seed=5)
    fast = [s for s in drawn if s.strategy == "fast"]
    base = [s for s in drawn if s.strategy == "baseline"]
    # The baseline falls on every standard H = 5 cell; fast never does.
    _write(tmp_path, "fast", fast, "pacro sweep setpoints --sample 20 --sample-seed 5",
           lambda s: False)
    _write(tmp_path, "base", base, "pacro sweep setpoints --sample 20 --sample-seed 5 "
           "--strategy baseline", lambda s: s.configuration == "standard" and s.horizon == 5)
    claims = {c.title: c for c in check_claims(load_all(tmp_path))}
    factor = claims["Factor 4 does not degrade the results"].verdict
    assert "MPC baseline, default preset, sampled 20 of 648, seed 5: " in factor
    assert "MPC fast, default preset, sampled 20 of 648, seed 5: " in factor
    assert "not resolved by the 95 % intervals" in factor
    versus = claims["pacro's fast strategy against the report's way (pacro's check)"]
    table = versus.table.set_index("controller")
    assert list(table["paired runs"]) == [20, 20]
    falls = sum(1 for s in base if s.configuration == "standard" and s.horizon == 5
                and s.controller == "mpc")  # fmt: skip
    assert falls > 0 and table.loc["mpc", "P(fall) fast"].startswith("0.00")
    # errors: fast is half the baseline's, in every pair
    assert table.loc["mpc", "median error fast / baseline"] == "0.5 [0.5, 0.5]"
    assert "solver time baseline / fast 10.0x" in versus.verdict
    result = CliRunner().invoke(main, ["sweep", "claims", str(tmp_path)])
    assert result.exit_code == 0, result.output
    page = (tmp_path / "README.md").read_text()
    assert "not measured" not in page and "incomplete" not in page
    assert "## 11. pacro's fast strategy against the report's way" in page
    glance = page.split("## The verdicts at a glance")[1].split("## 1.")[0]
    row = next(x for x in glance.splitlines() if x.startswith("| baseline, default preset"))
    assert "sampled 20 of 648, seed 5" in row and row.count("|") == 9  # dataset + 7 claims
