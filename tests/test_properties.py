"""Property tests over random model parameters: pairs always validate, perturbations are caught."""

import re

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pacro.models import TORQUE_LIMITS, PendulumParams, WamParams, generate
from pacro.validate import BUILTIN_FRAMES, ModelPair, ValidationSettings, validate_pair

QUICK = ValidationSettings(samples=40, seed=2, rollout_time=0.2)
FIELDS = settings(max_examples=12, deadline=None, derandomize=True,
                  suppress_health_check=[HealthCheck.too_slow])  # fmt: skip

params = st.builds(
    lambda mount, length, mass, radius, limits, damping, friction, armature: WamParams(
        mount=mount, torque_limits=TORQUE_LIMITS[limits], damping=damping, friction=friction,
        armature=armature, pendulum=PendulumParams(length=length, mass=mass, radius=radius)),
    mount=st.sampled_from(["standard", "rotated"]),
    length=st.floats(0.1, 0.8),
    mass=st.floats(0.05, 3.0),
    radius=st.floats(0.003, 0.05),
    limits=st.sampled_from(sorted(TORQUE_LIMITS)),
    damping=st.tuples(*[st.floats(0.0, 3.0)] * 4),
    friction=st.tuples(*[st.floats(0.0, 3.0)] * 4),
    armature=st.tuples(*[st.floats(0.0, 0.5)] * 4),
)  # fmt: skip


def _pair(urdf: str, mjcf: str) -> ModelPair:
    return ModelPair.load(urdf, mjcf, is_text=True, frames=BUILTIN_FRAMES)


@FIELDS
@given(p=params)
def test_generated_pair_always_validates(p):
    files = generate(p)
    report = validate_pair(_pair(files.urdf, files.mjcf), QUICK)
    assert report.passed, report.diagnosis
    assert report.discrepancies == ()


@FIELDS
@given(p=params, which=st.integers(0, 4), factor=st.sampled_from([0.97, 0.995, 1.003, 1.05]))
def test_a_perturbed_body_mass_is_always_caught_and_named(p, which, factor):
    files = generate(p)
    bodies = re.findall(r'<body name="([^"]+)"[^>]*>\s*<inertial[^>]*mass="([^"]+)"', files.mjcf)
    moving = [(b, m) for b, m in bodies if float(m) > 0]
    body, mass = moving[which % len(moving)]
    new = f'{float(mass) * factor!r}'
    mjcf = files.mjcf.replace(f'mass="{mass}"', f'mass="{new}"', 1)
    report = validate_pair(_pair(files.urdf, mjcf), QUICK)
    assert not report.passed
    assert report.discrepancies[0].item == body and report.discrepancies[0].quantity == (
        "body mass"), report.diagnosis


@pytest.mark.parametrize("attribute", ["damping", "armature"])
@FIELDS
@given(p=params, joint=st.sampled_from(["shoulder_yaw", "shoulder_pitch", "shoulder_roll",
                                         "elbow"]), delta=st.floats(0.01, 1.0))  # fmt: skip
def test_a_perturbed_joint_parameter_is_always_caught_and_named(p, joint, delta, attribute):
    files = generate(p)
    pattern = rf'(<joint name="{joint}"[^>]*?){attribute}="([^"]+)"'
    found = re.search(pattern, files.mjcf)
    if found is None:  # zero values are not written: add the attribute
        mjcf = files.mjcf.replace(f'<joint name="{joint}"', f'<joint name="{joint}" '
                                  f'{attribute}="{delta!r}"', 1)  # fmt: skip
    else:
        mjcf = re.sub(pattern, lambda m: f'{m[1]}{attribute}="{float(m[2]) + delta!r}"',
                      files.mjcf, count=1)  # fmt: skip
    report = validate_pair(_pair(files.urdf, mjcf), QUICK)
    assert not report.passed
    assert (attribute, joint) in [(d.quantity, d.item) for d in report.discrepancies]
