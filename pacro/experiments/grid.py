"""Grids of runs: one frozen, picklable :class:`RunSpec` per run, and the report's grids."""

from __future__ import annotations

import hashlib
import itertools
import json
from collections.abc import Iterable, Sequence
from dataclasses import asdict, dataclass, fields

import numpy as np

from .._numbers import is_finite
from ..control import (
    CONTROLLERS,
    PMPC_FORMULATIONS,
    STRATEGIES,
    CircleTask,
    FigureEightTask,
    FileTask,
    MpcSettings,
    Push,
    RunConfig,
    SetpointTask,
    SpiralTask,
    Task,
)
from ..control.delays import delay_fields
from ..exceptions import ParameterError, UnknownNameError
from ..models import CONFIGURATIONS, PRESETS, REPORT_CONFIGURATIONS
from ..rig import build_groups, run_settings

PATH_SHAPES: tuple[str, ...] = ("circle", "spiral", "figure-eight")
"""Moving-path tasks of ``pacro sweep paths``."""
TASK_KINDS: tuple[str, ...] = ("setpoint", *PATH_SHAPES, "reference")
PLANES: tuple[str, ...] = ("xz", "xy", "yz")

REPORT_SETPOINTS: tuple[tuple[str, float, int], ...] = tuple(
    (d, dist, o) for d in ("x", "y", "z") for dist in (0.05, 0.1, 0.15) for o in (-1, 1)
)
"""The report's 18 setpoint reaches (direction, distance [m], orientation)."""

HOLDOUT_SEED = 0
"""Seed of the held-out setpoints (:func:`holdout_setpoints`)."""
HOLDOUT_HORIZONS: tuple[int, ...] = (10, 20)
HOLDOUT_FACTORS: tuple[int, ...] = (2, 4)

REPLICA_NOISE = 1e-6
"""Joint-reading noise of a replica (``--replicas``) [rad] (std): a draw of the run, not a
sensor model; the controller still reads the state directly (no estimator)."""


def _reach_check(configuration: str, preset: str) -> tuple[np.ndarray, np.ndarray, float]:
    """Initial tip, first joint and reach [m] of a configuration (``arm_reach``)."""
    import pinocchio as pin

    from ..control.run import arm_reach
    from ..models import get_configuration, load_pinocchio, preset_params

    conf = get_configuration(configuration)
    model = load_pinocchio(preset_params(preset, conf.mount))
    data = model.createData()
    pin.framesForwardKinematics(model, data, np.array(conf.q))
    tip = data.oMf[model.getFrameId("pendulum_tip")].translation.copy()
    base, reach = arm_reach(model)
    return tip, base, reach


def holdout_setpoints(n: int = 18, seed: int = HOLDOUT_SEED, configuration: str | None = None,
                      preset: str = "default") -> list[tuple[str, float, int]]:  # fmt: skip
    """``n`` seeded setpoints no rule was tuned on (the held-out grid's).

    Directions uniform on the sphere, distances uniform in [0.03, 0.18] m, written
    ``("ux/uy/uz", distance, +1)`` with 6 and 4 decimals. With a ``configuration``, a draw
    whose target lies beyond the arm's reach from it (the unfolded chain, no slack) is
    skipped and the next one taken: such a target is missed by construction whatever the
    controller. The nearly stretched standard configuration then keeps mostly downward
    directions; the others keep nearly every draw, in the same order.
    """
    check = None if configuration is None else _reach_check(configuration, preset)
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        v = rng.normal(size=3)
        v /= np.linalg.norm(v)
        distance = round(float(rng.uniform(0.03, 0.18)), 4)
        direction = "/".join(f"{c:.6f}" for c in v)
        if check is not None:
            tip, base, reach = check
            u = np.array([float(c) for c in direction.split("/")])
            if np.linalg.norm(tip + distance * u / np.linalg.norm(u) - base) > reach:
                continue
        out.append((direction, distance, 1))
    return out


def holdout_grid(controllers: Sequence[str] = ("mpc", "pmpc"),
                 configurations: Sequence[str] = REPORT_CONFIGURATIONS,
                 horizons: Sequence[int] = HOLDOUT_HORIZONS,
                 factors: Sequence[int] = HOLDOUT_FACTORS,
                 presets: Sequence[str] = ("default",), **kwargs) -> list[RunSpec]:  # fmt: skip
    """The held-out grid: per configuration its 18 reachable :func:`holdout_setpoints`.

    ``kwargs`` are :func:`setpoint_grid`'s (strategies, betas, replicas, ...).
    """
    specs: list[RunSpec] = []
    for preset in presets:
        for c in configurations:
            specs += setpoint_grid(controllers=controllers, configurations=[c],
                                   tasks=holdout_setpoints(configuration=c, preset=preset),
                                   horizons=horizons, factors=factors, presets=[preset],
                                   **kwargs)  # fmt: skip
    return specs


REPORT_HORIZONS: tuple[int, ...] = (5, 10, 20)
REPORT_FACTORS: tuple[int, ...] = (1, 2, 4)

_PATH_DEFAULTS = {  # radius [m], revolutions, height [m] (spiral only): the run commands' defaults
    "circle": (0.1, 4, None),
    "spiral": (0.1, 2, 0.12),
    "figure-eight": (0.1, 2, None),
}


@dataclass(frozen=True)
class RunSpec:
    """Every setting of one run of a sweep; the same run as ``pacro run-*`` with these options.

    Attributes:
        task: ``"setpoint"``, ``"circle"``, ``"spiral"`` or ``"figure-eight"``.
        configuration: Named initial configuration (Table I).
        controller: ``"mpc"``, ``"pmpc"`` or ``"lqr"`` (:data:`pacro.control.CONTROLLERS`).
        strategy: ``"fast"`` or ``"baseline"``.
        preset: Model preset.
        horizon: MPC nodes H.
        factor: Integration factor f (node dt = f x 2 ms).
        beta: PMPC: scale of the preplanned angle bound [-].
        duration: Simulated time [s].
        direction: Setpoint: ``"x"``, ``"y"``, ``"z"`` or a unit vector ``"ux/uy/uz"``.
        distance: Setpoint: step length [m].
        orientation: Setpoint: -1 or +1.
        plane: Path: plane of the figure.
        radius: Path: radius (figure eight: half width) [m].
        revolutions: Path: revolutions (loops) over the run; the sign sets the direction.
        height: Spiral: peak height at half time [m].
        plant_pendulum_mass: Plant only: pendulum mass [kg] (``None``: the planner's).
        plant_pendulum_length: Plant only: pendulum length [m].
        plant_friction: Plant only: ``none`` or ``identified`` joint friction.
        joint_noise: Encoder noise (std) [rad].
        noise_seed: Seed of that noise (a replica's index, ``--replicas``).
        pmpc_formulation: PMPC's tilt costs (``pacro`` or the report's).
        pendulum_rate_hz: Pendulum measured at this rate [Hz] (``None``: every step).
        pendulum_latency_s: Age of the pendulum measurement [s].
        delay_steps: Torques applied this many simulation steps late.
        markers: Motion capture of the pole with this many markers (``None``: none).
        marker_noise: Marker noise scale [m].
        estimator: ``ekf``, ``luenberger``, ``none`` (``None``: ``ekf`` with markers).
        estimator_friction: Joint friction the EKF models (``None``: none).
        compute_delay: Steps from a solve's start state to when its torques act, or
            ``measured`` or ``drawn`` (:mod:`pacro.control.delays`).
        push_impulse: One push on the tip at ``push_time`` [N s] (0: none).
        push_axis: Its world direction.
        push_time: When [s].
        reference: Reference task: the lab's reference file of tip offsets (``lab-wam``
            format; ``example:eight``: the shipped one), played ``loops`` times.
        loops: Reference task: plays of the reference.
        settings: Any other setting of the run's setup by its option name
            (:func:`pacro.rig.run_settings`, e.g. ``(("marker_dropout", 0.1),)``): a setting
            added later needs no field here.
    """

    task: str = "setpoint"
    configuration: str = "rotated"
    controller: str = "pmpc"
    strategy: str = "fast"
    preset: str = "default"
    horizon: int = 20
    factor: int = 4
    beta: float = 1.0  # [-]
    duration: float = 6.0  # [s]
    direction: str | None = None
    distance: float | None = None  # [m]
    orientation: int | None = None
    plane: str | None = None
    radius: float | None = None  # [m]
    revolutions: int | None = None
    height: float | None = None  # [m]
    plant_pendulum_mass: float | None = None  # [kg]
    plant_pendulum_length: float | None = None  # [m]
    plant_friction: str | None = None
    joint_noise: float = 0.0  # [rad]
    noise_seed: int = 0
    pmpc_formulation: str = "pacro"
    pendulum_rate_hz: float | None = None  # [Hz]
    pendulum_latency_s: float = 0.0  # [s]
    delay_steps: int = 0
    markers: int | None = None
    marker_noise: float = 0.0  # [m]
    estimator: str | None = None
    estimator_friction: str | None = None
    compute_delay: int | str = 0
    push_impulse: float = 0.0  # [N s]
    push_axis: str = "x"
    push_time: float = 1.0  # [s]
    reference: str | None = None
    loops: int | None = None
    settings: tuple[tuple[str, object], ...] = ()

    def __post_init__(self) -> None:
        for name, value, choices in (
            ("task", self.task, TASK_KINDS),
            ("configuration", self.configuration, tuple(CONFIGURATIONS)),
            ("controller", self.controller, tuple(CONTROLLERS)),
            ("strategy", self.strategy, STRATEGIES),
            ("preset", self.preset, PRESETS),
            ("PMPC formulation", self.pmpc_formulation, PMPC_FORMULATIONS),
        ):
            if value not in choices:
                raise UnknownNameError(name, value, choices)
        if not (is_finite(self.duration) and self.duration > 0):
            raise ParameterError("duration", self.duration, "a finite number > 0 [s]")
        self.mpc_settings()  # horizon, factor and beta are checked where they are defined
        self.build_task()
        self.run_config()  # plant, sensing and disturbances are checked where defined

    @property
    def key(self) -> str:
        """Stable identifier of the settings (the record's file name).

        Fields added after the first sweeps count only where they differ from their default,
        so a run keeps its key (and its record) when a later version adds settings.
        """
        values = asdict(self)
        for name, default in _LATER_FIELDS.items():
            if values[name] == default:
                del values[name]
        text = json.dumps(values, sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    @property
    def label(self) -> str:
        """Short human-readable name of the task, e.g. ``(x, 0.1, -1)`` or ``circle xz``."""
        if self.task == "setpoint":
            return f"({self.direction}, {self.distance:g}, {self.orientation:+d})"
        if self.task == "reference":
            return f"reference {self.reference}"
        return f"{self.task} {self.plane}"

    def grid_keys(self) -> dict:
        """The settings as a flat record (every field, ``None`` where it does not apply)."""
        return asdict(self)

    def build_task(self) -> Task:
        """The control task of this run."""
        if self.task == "setpoint":
            if None in (self.direction, self.distance, self.orientation):
                raise ParameterError("setpoint", (self.direction, self.distance,
                                                  self.orientation),
                                     "direction, distance and orientation all given")  # fmt: skip
            return SetpointTask(self.direction, self.distance, self.orientation)
        if self.task == "reference":
            if self.reference is None:
                raise ParameterError("reference", None, "a lab-wam reference file")
            from ..logs import reference_path

            return FileTask(str(reference_path(self.reference)), True, format="lab-wam",
                            loops=self.loops or 1)  # fmt: skip
        if None in (self.plane, self.radius, self.revolutions):
            raise ParameterError(self.task, (self.plane, self.radius, self.revolutions),
                                 "plane, radius and revolutions all given")  # fmt: skip
        if self.task == "circle":
            return CircleTask(self.radius, self.revolutions, self.plane)
        if self.task == "spiral":
            if self.height is None:
                raise ParameterError("height", None, "a spiral height [m]")
            return SpiralTask(self.radius, self.height, self.revolutions, self.plane)
        return FigureEightTask(self.radius, self.revolutions, self.plane)

    def mpc_settings(self) -> MpcSettings:
        """Receding-horizon settings, exactly as ``pacro run-*`` builds them."""
        return MpcSettings(horizon=self.horizon, factor=self.factor, strategy=self.strategy,
                           angle_beta=self.beta,
                           pmpc_formulation=self.pmpc_formulation,
                           **delay_fields(self.compute_delay))  # fmt: skip

    def run_config(self) -> RunConfig:
        """The run settings, exactly as ``pacro run-*`` builds them from the same options.

        Each setting of the run's setup (:func:`pacro.rig.run_settings`) is taken from the
        spec's field of its name, or from :attr:`settings`, else left at its default.
        """
        own = {f.name for f in fields(self)}
        extra = dict(self.settings)
        by_option = {s.option: s for s in run_settings()}
        unknown = sorted(set(extra) - set(by_option))
        if unknown:
            raise UnknownNameError("setting", unknown[0], tuple(by_option))
        values: dict[str, dict[str, object]] = {}
        for s in by_option.values():
            if s.option in extra:
                values.setdefault(s.group, {})[s.field] = extra[s.option]
            elif s.spec in own:
                values.setdefault(s.group, {})[s.field] = getattr(self, s.spec)
        if self.push_impulse:
            values.setdefault("disturbances", {})["pushes"] = (
                Push(self.push_time, self.push_impulse, self.push_axis),)
        return RunConfig(configuration=self.configuration, preset=self.preset,
                         controller=self.controller, mpc=self.mpc_settings(),
                         duration=self.duration, **build_groups(values))  # fmt: skip


_LATER_FIELDS = {
    "plant_pendulum_mass": None, "plant_pendulum_length": None, "plant_friction": None,
    "joint_noise": 0.0, "noise_seed": 0, "pmpc_formulation": "pacro", "pendulum_rate_hz": None,
    "pendulum_latency_s": 0.0, "delay_steps": 0, "markers": None, "marker_noise": 0.0,
    "estimator": None, "estimator_friction": None, "compute_delay": 0,
    "push_impulse": 0.0, "push_axis": "x", "push_time": 1.0, "reference": None, "loops": None,
    "settings": (),
}  # fmt: skip


def _product(**axes: Sequence) -> Iterable[dict]:
    names = list(axes)
    for values in itertools.product(*(axes[n] for n in names)):
        yield dict(zip(names, values, strict=True))


def setpoint_grid(
    controllers: Sequence[str] = ("mpc",),
    configurations: Sequence[str] = REPORT_CONFIGURATIONS,
    tasks: Sequence[tuple[str, float, int]] = REPORT_SETPOINTS,
    horizons: Sequence[int] = REPORT_HORIZONS,
    factors: Sequence[int] = REPORT_FACTORS,
    strategies: Sequence[str] = ("fast",),
    presets: Sequence[str] = ("default",),
    betas: Sequence[float] = (1.0,),
    duration: float = 6.0,
    replicas: int = 0,
    formulations: Sequence[str] = ("pacro",),
) -> list[RunSpec]:
    """The setpoint grid; the defaults are the report's experiment 1 (648 MPC runs).

    ``betas`` and ``formulations`` only multiply PMPC runs (plain MPC has no angle bound).
    ``replicas`` K > 0 runs every point K times with :data:`REPLICA_NOISE` on the joint
    readings, seeds 0 .. K-1 (0: once, exact state).
    """
    specs: list[RunSpec] = []
    for a in _product(controller=controllers, strategy=strategies, preset=presets,
                      configuration=configurations, horizon=horizons, factor=factors,
                      task=tasks):  # fmt: skip
        d, dist, o = a.pop("task")
        for beta, form, noise in _variants(a["controller"], betas, formulations, replicas):
            specs.append(RunSpec(task="setpoint", direction=d, distance=dist, orientation=o,
                                 beta=beta, duration=duration, pmpc_formulation=form,
                                 **noise, **a))  # fmt: skip
    return _unique(specs)


def _variants(controller: str, betas: Sequence[float], formulations: Sequence[str],
              replicas: int) -> Iterable[tuple[float, str, dict]]:  # fmt: skip
    """(beta, PMPC formulation, noise fields) of each run of one grid point."""
    if not (isinstance(replicas, int) and replicas >= 0):
        raise ParameterError("replicas", replicas, "an integer >= 0")
    pmpc = controller == "pmpc"
    noises = ([{"joint_noise": REPLICA_NOISE, "noise_seed": k} for k in range(replicas)]
              if replicas else [{}])  # fmt: skip
    for beta in betas if pmpc else (1.0,):
        for form in formulations if pmpc else ("pacro",):
            for noise in noises:
                yield beta, form, noise


def path_grid(
    shapes: Sequence[str] = PATH_SHAPES,
    planes: Sequence[str] = PLANES,
    radii: Sequence[float] | None = None,
    revolutions: Sequence[int] | None = None,
    controllers: Sequence[str] = ("mpc", "pmpc"),
    configurations: Sequence[str] = REPORT_CONFIGURATIONS,
    horizons: Sequence[int] = (20,),
    factors: Sequence[int] = (4,),
    strategies: Sequence[str] = ("fast",),
    presets: Sequence[str] = ("default",),
    betas: Sequence[float] = (1.0,),
    height: float | None = None,
    duration: float = 6.0,
    replicas: int = 0,
    formulations: Sequence[str] = ("pacro",),
) -> list[RunSpec]:
    """The path grid: shapes x planes x radii x revolutions x controllers x configurations.

    ``radii``, ``revolutions`` and ``height`` default to each shape's ``pacro run-*`` default;
    ``replicas`` and ``formulations`` as in :func:`setpoint_grid`.
    """
    for shape in shapes:
        if shape not in PATH_SHAPES:
            raise UnknownNameError("path shape", shape, PATH_SHAPES)
    specs: list[RunSpec] = []
    for shape in shapes:
        r0, n0, h0 = _PATH_DEFAULTS[shape]
        for a in _product(controller=controllers, strategy=strategies, preset=presets,
                          configuration=configurations, horizon=horizons, factor=factors,
                          plane=planes, radius=radii or (r0,),
                          revolutions=revolutions or (n0,)):  # fmt: skip
            for beta, form, noise in _variants(a["controller"], betas, formulations,
                                               replicas):  # fmt: skip
                specs.append(RunSpec(task=shape, beta=beta, duration=duration,
                                     height=(height or h0) if shape == "spiral" else None,
                                     pmpc_formulation=form, **noise, **a))  # fmt: skip
    return _unique(specs)


def _unique(specs: list[RunSpec]) -> list[RunSpec]:
    """Drop repeated runs, keeping the first of each (a list option may repeat a value)."""
    unique: dict[str, RunSpec] = {}
    for spec in specs:
        unique.setdefault(spec.key, spec)
    return list(unique.values())


def sample_cells(specs: Sequence[RunSpec], per_controller: int, seed: int = 0
                 ) -> list[RunSpec]:  # fmt: skip
    """A seeded sample of a grid's cells, stratified, the same cells for every strategy.

    Per controller, ``per_controller`` cells spread as evenly as the strata allow over
    configuration x H x f (the larger strata first when they do not divide evenly), drawn
    at random within each stratum. A cell is a run without its strategy: every strategy of
    ``specs`` keeps the runs of the drawn cells, so two strategies are compared on the same
    cells (and two sweeps with the same seed draw the same ones).
    """
    import random

    if not (isinstance(per_controller, int) and per_controller >= 1):
        raise ParameterError("sample", per_controller, "an integer >= 1 (cells per controller)")
    cells = {id(s): json.dumps({k: v for k, v in asdict(s).items() if k != "strategy"},
                               sort_keys=True, default=str) for s in specs}  # fmt: skip
    chosen: set[str] = set()
    for controller in sorted({s.controller for s in specs}):
        strata: dict[tuple, list[str]] = {}
        for s in specs:
            if s.controller == controller:
                keys = strata.setdefault((s.configuration, s.horizon, s.factor), [])
                if cells[id(s)] not in keys:
                    keys.append(cells[id(s)])
        rng = random.Random(f"{seed}-{controller}")
        order = sorted(strata, key=lambda k: (-len(strata[k]), k))
        total = sum(len(v) for v in strata.values())
        n = min(per_controller, total)
        share = {k: n // len(order) for k in order}
        for k in order[: n % len(order)]:
            share[k] += 1
        spare = 0
        for k in order:  # a stratum smaller than its share passes the rest on
            take = min(share[k] + spare, len(strata[k]))
            spare += share[k] - take
            chosen.update(rng.sample(sorted(strata[k]), take))
    return [s for s in specs if cells[id(s)] in chosen]
