"""The rig sweep (issue 24): the lab's WAM conditions, latency and computation delay scanned.

``rig_grid``: under the ``lab`` preset (:data:`pacro.rig.RIG_PRESETS`), pendulum latency 0 to 20 ms
x {hold (distance 0), headline, circle, spiral} x {mpc, pmpc, lqr} x seeds; computation delay
0 to 10 steps on the headline; and experiment 1's 18 setpoints x 4 configurations at H 20, f 4
for the three controllers. Every preset value is an explicit field of each run's spec.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import fields

from ..control.delays import preset_delay
from ..models import REPORT_CONFIGURATIONS
from ..rig import get_preset, run_settings
from .grid import REPORT_SETPOINTS, RunSpec, _unique

RIG_LATENCIES: tuple[float, ...] = (0.0, 0.002, 0.004, 0.008, 0.012, 0.016, 0.02)  # [s]
RIG_COMPUTE_DELAYS: tuple[int, ...] = (0, 1, 2, 5, 10)  # [steps]
RIG_CONTROLLERS: tuple[str, ...] = ("mpc", "pmpc", "lqr")

def rig_fields(name: str = "lab") -> dict[str, object]:
    """The preset as RunSpec fields (each override under its setting's spec name)."""
    setting = {(s.group, s.field): s for s in run_settings()}
    own = {f.name for f in fields(RunSpec)}
    out: dict[str, object] = {}
    extra = []
    delay = preset_delay(get_preset(name).overrides)
    if delay is not None:
        out["compute_delay"] = delay
    for group, field, value in get_preset(name).overrides:
        if group == "mpc":
            continue
        if setting[(group, field)].spec in own:
            out[setting[(group, field)].spec] = value
        else:  # a setting without a field of its own, by its option name
            extra.append((setting[(group, field)].option, value))
    if extra:
        out["settings"] = tuple(extra)
    return out


def rig_tasks() -> dict[str, dict]:
    """The rig sweep's four tasks (hold, headline, circle, spiral) as RunSpec fields."""
    return {
        "hold": {"task": "setpoint", "direction": "x", "distance": 0.0, "orientation": -1},
        "headline": {"task": "setpoint", "direction": "x", "distance": 0.1, "orientation": -1},
        "circle": {"task": "circle", "plane": "xz", "radius": 0.1, "revolutions": 4},
        "spiral": {"task": "spiral", "plane": "xy", "radius": 0.1, "revolutions": 2,
                   "height": 0.12},
    }  # fmt: skip


def rig_grid(seeds: int = 3, controllers: Sequence[str] = RIG_CONTROLLERS,
             rig: str = "lab") -> list[RunSpec]:  # fmt: skip
    """The rig sweep's runs (see the module docstring)."""
    base = rig_fields(rig)
    specs: list[RunSpec] = []
    for seed in range(seeds):
        for latency in RIG_LATENCIES:
            for task in rig_tasks().values():
                for c in controllers:
                    specs.append(RunSpec(controller=c, **task, **{
                        **base, "pendulum_latency_s": latency, "noise_seed": seed}))
        for delay in RIG_COMPUTE_DELAYS:
            for c in controllers:
                specs.append(RunSpec(controller=c, **rig_tasks()["headline"], **{
                    **base, "compute_delay": delay, "noise_seed": seed}))
    for configuration in REPORT_CONFIGURATIONS:
        for d, dist, o in REPORT_SETPOINTS:
            for c in controllers:
                specs.append(RunSpec(controller=c, configuration=configuration,
                                     direction=d, distance=dist, orientation=o, **base))
    return _unique(specs)
