"""The twin of the lab's rig: pacro's plan of the lab's eight beside the lab's logged one."""

import numpy as np
import pytest

from pacro.exceptions import LogFileError
from pacro.logs import EXAMPLES
from pacro.twin import compare_plans, lab_eight_plan, read_lab_plan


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
