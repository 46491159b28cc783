"""Options of the ``run-*`` commands for the model, the plant, the sensors and disturbances."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import click

_FLOAT = click.FloatRange(min=0, min_open=True)
EXTRA_NAMES = (
    "pendulum_length", "pendulum_mass", "pendulum_radius", "torque_limits", "friction",
    "plant_pendulum_mass", "plant_pendulum_length", "plant_friction", "plant_armature",
    "torque_scale", "torque_bias", "joint_noise", "encoder_resolution", "velocity_filter",
    "pendulum_rate", "pendulum_latency", "seed", "delay_steps", "pushes", "markers",
    "marker_noise", "marker_noise_law", "marker_dropout", "estimator", "estimator_friction",
    "compensate_disturbance",
)  # fmt: skip


EXTRA_FIELDS: dict[str, tuple[str, str]] = {
    "pendulum_length": ("model", "pendulum_length"),
    "pendulum_mass": ("model", "pendulum_mass"),
    "pendulum_radius": ("model", "pendulum_radius"),
    "torque_limits": ("model", "torque_limits"),
    "friction": ("model", "friction"),
    "plant_pendulum_mass": ("plant", "pendulum_mass"),
    "plant_pendulum_length": ("plant", "pendulum_length"),
    "plant_friction": ("plant", "friction"),
    "plant_armature": ("plant", "armature"),
    "torque_scale": ("plant", "torque_scale"),
    "torque_bias": ("plant", "torque_bias"),
    "joint_noise": ("sensing", "joint_noise"),
    "encoder_resolution": ("sensing", "encoder_resolution"),
    "velocity_filter": ("sensing", "velocity_filter_hz"),
    "pendulum_rate": ("sensing", "pendulum_rate_hz"),
    "pendulum_latency": ("sensing", "pendulum_latency_s"),
    "seed": ("sensing", "seed"),
    "delay_steps": ("disturbances", "delay_steps"),
    "pushes": ("disturbances", "pushes"),
    "markers": ("sensing", "markers"),
    "marker_noise": ("sensing", "marker_noise"),
    "marker_noise_law": ("sensing", "marker_noise_law"),
    "marker_dropout": ("sensing", "marker_dropout"),
    "estimator": ("sensing", "estimator"),
    "estimator_friction": ("sensing", "estimator_friction"),
    "compensate_disturbance": ("sensing", "compensate_disturbance"),
}
"""Each option of :func:`plant_options` -> (RunConfig field, field of that dataclass)."""
assert set(EXTRA_FIELDS) == set(EXTRA_NAMES)


def plant_options(func: Callable[..., Any]) -> Callable[..., Any]:
    """Model options (planner and plant alike), plant mismatch, sensing, delay and pushes."""
    from ..models import TORQUE_LIMITS

    opts = [
        click.option("--pendulum-length", type=_FLOAT, default=None, help="Pendulum length [m]."),
        click.option("--pendulum-mass", type=_FLOAT, default=None, help="Pendulum mass [kg]."),
        click.option("--pendulum-radius", type=_FLOAT, default=None,
                     help="Pendulum radius [m]."),
        click.option("--torque-limits", type=click.Choice(sorted(TORQUE_LIMITS)), default=None,
                     help="Source of the J1..J4 torque limits [default: the preset's]."),
        click.option("--friction", default=None, metavar="NAME|PARAMS.json",
                     help="Joint friction of planner and plant: none, identified or a file of "
                          "pacro identify [default: the preset's]."),
        click.option("--plant-pendulum-mass", type=float, default=None,
                     help="Plant only: pendulum mass [kg]."),
        click.option("--plant-pendulum-length", type=float, default=None,
                     help="Plant only: pendulum length [m]."),
        click.option("--plant-friction", default=None,
                     metavar="NAME|PARAMS.json",
                     help="Plant only: none, identified or a pacro identify file (friction "
                          "and armature)."),
        click.option("--plant-armature", type=float, default=None,
                     help="Plant only: rotor inertia per arm joint [kg m^2]."),
        click.option("--torque-scale", type=float, default=1.0, show_default=True,
                     help="Applied torque = scale x commanded + bias."),
        click.option("--torque-bias", type=float, default=0.0, show_default=True,
                     help="Torque offset on every arm joint [N m]."),
        click.option("--joint-noise", type=float, default=0.0, show_default=True,
                     help="Encoder noise (std) [rad]."),
        click.option("--encoder-resolution", type=float, default=0.0, show_default=True,
                     help="Encoder quantisation step [rad]."),
        click.option("--velocity-filter", type=float, default=None,
                     help="Velocities from positions, low-pass cutoff [Hz]."),
        click.option("--pendulum-rate", type=float, default=None,
                     help="Pendulum measured at this rate [Hz] (motion capture)."),
        click.option("--pendulum-latency", type=float, default=0.0, show_default=True,
                     help="Age of the pendulum measurement [s]."),
        click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True,
                     help="Seed of the sensor noise."),
        click.option("--markers", type=click.IntRange(min=2), default=None,
                     help="Motion capture of the pole with N markers (rate and latency: "
                          "--pendulum-rate, default 120 Hz, and --pendulum-latency)."),
        click.option("--marker-noise", type=click.FloatRange(min=0), default=0.0,
                     show_default=True, help="Marker noise scale S [m]."),
        click.option("--marker-noise-law", type=click.Choice(["uniform-direction", "gaussian"]),
                     default="uniform-direction", show_default=True,
                     help="A random direction x U[0, S] (the lab's), or S per axis."),
        click.option("--marker-dropout", type=click.FloatRange(0, 1, max_open=True),
                     default=0.0, show_default=True,
                     help="Probability a marker is missing from a frame."),
        click.option("--estimator", type=click.Choice(["ekf", "luenberger", "none"]),
                     default=None,
                     help="State estimator: ekf, luenberger (the lab's) or none [default: ekf "
                          "with markers, else none]."),
        click.option("--estimator-friction", default=None, metavar="NAME|PARAMS.json",
                     help="Joint friction the EKF models (the planner never does): none, "
                          "identified or a pacro identify file [default: none]."),
        click.option("--compensation/--no-compensation", "compensate_disturbance",
                     default=True, show_default=True,
                     help="With an estimator: subtract the torque it says acts beside the "
                          "command (disturbance minus modelled friction) from every command."),
        click.option("--delay-steps", type=int, default=0, show_default=True,
                     help="Torques applied this many 2 ms steps late."),
        click.option("--push", "pushes", multiple=True, metavar="T,IMPULSE,AXIS[,BODY]",
                     help="Impulse [N s] at time T [s] along x|y|z|-x|.. on tip|forearm "
                          "(repeatable)."),
    ]  # fmt: skip
    for opt in reversed(opts):
        func = opt(func)
    return func


def _push(value: str):
    from ..control import Push

    parts = [p.strip() for p in value.split(",")]
    if len(parts) not in (3, 4):
        raise click.BadParameter(f"{value!r}: give TIME,IMPULSE,AXIS[,BODY], e.g. 1.0,0.2,x",
                                 param_hint="--push")  # fmt: skip
    try:
        time, impulse = float(parts[0]), float(parts[1])
    except ValueError:
        raise click.BadParameter(f"{value!r}: TIME and IMPULSE are numbers",
                                 param_hint="--push") from None  # fmt: skip
    return Push(time, impulse, parts[2], *(parts[3:] or ["tip"]))


def run_extras(o: dict[str, Any]) -> dict[str, Any]:
    """The RunConfig fields from the options (validated by their dataclasses)."""
    from ..control import Disturbances, PlantSettings, SensingSettings
    from ..models import ModelOptions

    return {
        "model": ModelOptions(o["pendulum_length"], o["pendulum_mass"], o["pendulum_radius"],
                              o["torque_limits"], o["friction"]),
        "plant": PlantSettings(o["plant_pendulum_mass"], o["plant_pendulum_length"],
                               o["plant_friction"], o["plant_armature"], o["torque_scale"],
                               o["torque_bias"]),
        "sensing": SensingSettings(o["joint_noise"], o["encoder_resolution"],
                                   o["velocity_filter"], o["pendulum_rate"],
                                   o["pendulum_latency"], o["seed"], o["markers"],
                                   o["marker_noise"], o["marker_noise_law"],
                                   o["marker_dropout"], o["estimator"],
                                   o["estimator_friction"], o["compensate_disturbance"]),
        "disturbances": Disturbances(o["delay_steps"], tuple(_push(p) for p in o["pushes"])),
    }
