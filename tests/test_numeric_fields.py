"""Every float field of the parameter classes rejects what is not a finite number by name."""

import dataclasses

import pytest

from pacro.control import MpcSettings, RunConfig, SolveCost
from pacro.control.barriers import LogBarrier
from pacro.control.preplan import PreplanSettings
from pacro.control.problem import CostWeights, ProblemSettings
from pacro.envs.wam import RewardWeights
from pacro.exceptions import ParameterError
from pacro.models import WamParams
from pacro.models.options import ModelOptions
from pacro.rig import PlantSettings, SensingSettings
from pacro.validate.report import Tolerances, ValidationSettings

CLASSES = [MpcSettings, SolveCost, RunConfig, ProblemSettings, CostWeights, PreplanSettings,
           PlantSettings, SensingSettings, ModelOptions, Tolerances, ValidationSettings,
           RewardWeights, WamParams]  # fmt: skip
FLOAT_FIELDS = [(cls, f.name) for cls in CLASSES for f in dataclasses.fields(cls)
                if type(getattr(cls(), f.name)) is float]  # fmt: skip


def test_the_scan_finds_the_fields():
    assert len(FLOAT_FIELDS) > 40
    assert (MpcSettings, "angle_margin") in FLOAT_FIELDS


@pytest.mark.parametrize(("cls", "name"), FLOAT_FIELDS,
                         ids=[f"{c.__name__}.{n}" for c, n in FLOAT_FIELDS])  # fmt: skip
@pytest.mark.parametrize("value", ["0.1", None, True, float("nan")])
def test_float_fields_reject_non_numbers(cls, name, value):
    with pytest.raises(ParameterError, match=name.split("_")[0]):
        dataclasses.replace(cls(), **{name: value})


@pytest.mark.parametrize("value", ["1", None, float("inf")])
def test_log_barrier_beta_is_checked(value):
    with pytest.raises(ParameterError, match="beta"):
        LogBarrier(lower=[-1.0], upper=[1.0], beta=value)
