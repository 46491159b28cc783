"""Named rig presets: what a real setup gives the controller, as run options.

``lab``: the lab's WAM (``rig.md``): the pole seen by 4 markers at 120 Hz with 1 mm of noise
and 8 ms of latency, 5e-4 rad of joint noise, the identified damping and Coulomb friction in
the plant only, torques one step late, one step of computation delay, the EKF with the
identified friction in its model (as the lab's observer; the planner has none). A preset keeps
the task's configuration and pendulum; every option given beside it wins.
"""

from __future__ import annotations

from ..exceptions import UnknownNameError

RIG_PRESETS: tuple[str, ...] = ("lab",)

_LAB = {  # run option -> value (the names of the run-* options)
    "markers": 4, "pendulum_rate": 120.0, "marker_noise": 1e-3, "pendulum_latency": 0.008,
    "joint_noise": 5e-4, "plant_friction": "identified", "delay_steps": 1, "compute_delay": 1,
    "estimator": "ekf", "estimator_friction": "identified",
}  # fmt: skip


def rig_options(name: str) -> dict[str, object]:
    """The run options a rig preset sets (``run-*`` option names, values)."""
    if name not in RIG_PRESETS:
        raise UnknownNameError("rig", name, RIG_PRESETS)
    return dict(_LAB)
