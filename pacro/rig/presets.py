"""Named rig presets: what a real setup gives the controller, as settings overrides.

``lab``: the lab's WAM (``rig.md``): the pole seen by 4 markers at 120 Hz with 1 mm of noise
and 2 ms of latency (:data:`LAB_FRAME_LATENCY`, calibrated), 5e-4 rad of joint noise, a plant
drawn per seed from what is known of the real arm (``--plant-uncertainty lab``: its
identified damping, Coulomb friction, armature and offsets within their 95 % intervals,
stated ranges for the rest; the controller never sees it), torques one step late, each
solve's computation delay drawn from the measured solve times (``--compute-delay drawn``:
replayable), the EKF with the lab's published friction in its model (its own knowledge:
another identification than the plant's; the planner has none) and tuned to the noise the lab
expected (5e-4 rad, 1e-3 m), whatever the plant's sensors then do. The controller's model
(planner and estimator) is the identified arm's nominal one (``--friction lab-wam``: its
rotor inertia; the damping and Coulomb friction the planner cannot model), the plant's draw
lies around it. A preset keeps the task's configuration and pendulum; every option given
beside it wins.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from .._registry import lookup


@dataclass(frozen=True)
class RigPreset:
    """A named setup: values of settings fields, by the run configuration's group.

    Attributes:
        name: The preset's name (``--rig NAME``).
        overrides: ``(group, field, value)``: ``group`` a field of the run configuration
            (``model``, ``plant``, ``sensing``, ``disturbances``, ``mpc``), ``field`` one of
            its dataclass's fields.
    """

    name: str
    overrides: tuple[tuple[str, str, object], ...]

    def apply(self, config, keep: frozenset[tuple[str, str]] = frozenset()):
        """``config`` (any dataclass with these groups) with the overrides not in ``keep``."""
        groups: dict[str, dict[str, object]] = {}
        for group, name, value in self.overrides:
            if (group, name) not in keep:
                groups.setdefault(group, {})[name] = value
        return replace(config, **{g: replace(getattr(config, g), **values)
                                  for g, values in groups.items()})  # fmt: skip


LAB_FRAME_LATENCY = 0.002
"""The lab rig's motion-capture frame latency [s]. Never measured on the rig: calibrated on the
real hold log by ``pacro twin`` (``benchmarks/results/twin``: of 0, 2, 4 and 8 ms, 2 ms made
the lab's controller and observer look most like the real hold). The preset assumed 8 ms
before; the judge set's rig slice keeps 8 ms frozen."""

LAB = RigPreset("lab", (
    ("sensing", "markers", 4), ("sensing", "pendulum_rate_hz", 120.0),
    ("sensing", "marker_noise", 1e-3), ("sensing", "pendulum_latency_s", LAB_FRAME_LATENCY),
    ("sensing", "joint_noise", 5e-4), ("plant", "uncertainty", "lab"),
    ("disturbances", "delay_steps", 1), ("mpc", "measured_delay", True),
    ("mpc", "delay_source", "drawn"),
    ("sensing", "estimator", "ekf"), ("sensing", "estimator_friction", "identified"),
    ("sensing", "estimator_joint_noise", 5e-4), ("sensing", "estimator_marker_noise", 1e-3),
    ("model", "friction", "lab-wam"),
))  # fmt: skip

RIG_PRESETS: dict[str, RigPreset] = {LAB.name: LAB}
"""The presets by name."""


def get_preset(name: str) -> RigPreset:
    """The preset ``name``.

    Raises:
        UnknownNameError: No such preset (lists them).
    """
    return lookup(RIG_PRESETS, "rig", name)
