"""The twin's runs: the lab's two real tasks under the rig, one sampled plant per seed.

Each task as the real arm did it (``shared/data/lab-real-wam``): the hold (40 s at the lab's
posture) and the lab's eight (its reference played 6 times, 72 s, beyond the real log's
65 s), with the rig's pendulum (:data:`~pacro.models.LAB_PENDULUM`) under ``--rig lab``,
whose plant is drawn per seed from the real arm's identified intervals and stated ranges
(:mod:`pacro.rig.uncertainty`). The lab's own controller runs with its observer
(``lab-lqr`` + ``luenberger``: the validation of the twin); pacro's controllers with the EKF
(``pmpc``, ``mpc``, ``lqr``: the predictions). Runs start at the lab configuration's posture,
the real hold's.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from ..exceptions import ParameterError, UnknownNameError
from ..models import LAB_PENDULUM
from ..rig import LAB_FRAME_LATENCY
from .grid import RunSpec
from .rig import rig_fields

TWIN_TASKS: dict[str, dict] = {
    "hold": {"task": "setpoint", "direction": "x", "distance": 0.0, "orientation": -1,
             "duration": 40.0},
    "eight": {"task": "reference", "reference": "example:eight", "loops": 6},
}  # fmt: skip
"""The real logs' tasks as run specs (the eight's duration is its reference's)."""

TWIN_CONTROLLERS: dict[str, str] = {"lab-lqr": "luenberger", "pmpc": "ekf", "mpc": "ekf",
                                    "lqr": "ekf"}  # fmt: skip
"""Controllers of the twin and the estimator each runs with (the lab's: its observer)."""


def twin_spec(task: str, controller: str, seed: int, **changes: object) -> RunSpec:
    """One twin run: ``task`` of :data:`TWIN_TASKS` by ``controller`` on the plant of ``seed``.

    Raises:
        UnknownNameError: Unknown task or controller.
    """
    if task not in TWIN_TASKS:
        raise UnknownNameError("twin task", task, tuple(TWIN_TASKS))
    if controller not in TWIN_CONTROLLERS:
        raise UnknownNameError("twin controller", controller, tuple(TWIN_CONTROLLERS))
    fields = rig_fields("lab")
    settings = {**dict(fields.pop("settings", ())), **LAB_PENDULUM}
    fields.update(estimator=TWIN_CONTROLLERS[controller], noise_seed=seed)
    settings.update(dict(changes.pop("settings", ())))  # by option name: the later wins
    fields.update(changes)
    return RunSpec(configuration="lab", controller=controller, **TWIN_TASKS[task], **fields,
                   settings=tuple(settings.items()))  # fmt: skip


def twin_grid(plants: int = 10, controllers: Sequence[str] = ("lab-lqr",),
              tasks: Sequence[str] = tuple(TWIN_TASKS), unknowns: TwinUnknowns | None = None,
              ) -> list[RunSpec]:  # fmt: skip
    """``plants`` sampled plants (seeds 0, 1, ...) x ``tasks`` x ``controllers``.

    The unknowns take ``unknowns``' values (default: the rig preset's).

    Raises:
        ParameterError: ``plants`` < 1.
        UnknownNameError: Unknown task or controller.
    """
    if not (isinstance(plants, int) and plants >= 1):
        raise ParameterError("plants", plants, "an integer >= 1")
    changes = unknowns.changes() if unknowns is not None else {}
    return [twin_spec(t, c, s, **changes) for s in range(plants) for t in tasks
            for c in controllers]  # fmt: skip


TWIN_ABLATIONS: dict[str, dict] = {
    "exact state": {"markers": None, "estimator": None, "pendulum_rate_hz": None,
                    "pendulum_latency_s": 0.0, "joint_noise": 0.0, "marker_noise": 0.0},
    "no frame latency": {"pendulum_latency_s": 0.0},
    "the EKF instead of the observer": {"estimator": "ekf"},
    "plant without joint friction": {"settings": (("plant_friction", "none"),)},
    "plant = the controller's model": {"settings": (("plant_uncertainty", "none"),)},
}  # fmt: skip
"""What the lab's controller on the hold is run again without, one thing at a time: the
evidence for why the twin differs from the real arm."""


def twin_ablation_grid(seeds: int = 3, unknowns: TwinUnknowns | None = None,
                       controller: str = "lab-lqr") -> dict[str, list[RunSpec]]:  # fmt: skip
    """:data:`TWIN_ABLATIONS` on the hold, seeds 0 .. ``seeds`` - 1 (by ablation name)."""
    if not (isinstance(seeds, int) and seeds >= 1):
        raise ParameterError("seeds", seeds, "an integer >= 1")
    base = unknowns.changes() if unknowns is not None else {}
    return {name: [twin_spec("hold", controller, s, **{**base, **change}) for s in range(seeds)]
            for name, change in TWIN_ABLATIONS.items()}  # fmt: skip


CALIBRATION_LATENCIES: tuple[float, ...] = (0.0, 0.002, 0.004, 0.008)  # [s]
"""Frame latencies tried on the hold: never measured on the rig (the preset assumed 8 ms before
this calibration chose 2 ms, :data:`pacro.rig.LAB_FRAME_LATENCY`)."""
CALIBRATION_MARKER_NOISES: tuple[float, ...] = (0.001, 0.003, 0.01)  # [m]
"""Marker noise scales tried: the lab expected up to 1 cm (``rig.md``); its filter stays
tuned to 1 mm."""


@dataclass(frozen=True)
class TwinUnknowns:
    """The values of the twin's unknowns that the hold log is calibrated on.

    Attributes:
        latency_s: Motion capture's frame latency [s].
        marker_noise_m: Marker noise scale [m].
    """

    latency_s: float = LAB_FRAME_LATENCY  # [s]
    marker_noise_m: float = 0.001  # [m]

    def changes(self) -> dict[str, object]:
        """As :func:`twin_spec` changes."""
        return {"pendulum_latency_s": self.latency_s, "marker_noise": self.marker_noise_m}

    def text(self) -> str:
        """E.g. ``latency 2 ms, marker noise 3 mm``."""
        return (f"latency {self.latency_s * 1e3:g} ms, "
                f"marker noise {self.marker_noise_m * 1e3:g} mm")  # fmt: skip


def calibration_grid(seeds: int = 3) -> dict[TwinUnknowns, list[RunSpec]]:
    """The lab's controller and observer on the hold, per candidate of the unknowns."""
    if not (isinstance(seeds, int) and seeds >= 1):
        raise ParameterError("seeds", seeds, "an integer >= 1")
    out = {}
    for latency in CALIBRATION_LATENCIES:
        for noise in CALIBRATION_MARKER_NOISES:
            u = TwinUnknowns(latency, noise)
            out[u] = [twin_spec("hold", "lab-lqr", s, **u.changes()) for s in range(seeds)]
    return out
