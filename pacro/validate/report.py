"""Settings and results of a model validation."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

from .._numbers import is_finite
from ..exceptions import ParameterError


@dataclass(frozen=True)
class Tolerances:
    """Pass/fail thresholds.

    A quantity passes when its maximum absolute error is at most ``atol + rtol * scale``, with
    ``scale`` the largest magnitude of that quantity seen in the comparison (so one setting fits
    kilograms, metres and N m alike).

    Attributes:
        atol: Absolute tolerance [unit of the quantity].
        rtol: Relative tolerance [-].
        rollout_atol: Divergence that ends the agreement horizon of a rollout [rad or m].
        rollout_horizon: Time over which a rollout must stay within ``rollout_atol`` [s].
    """

    atol: float = 1e-9
    rtol: float = 1e-9
    rollout_atol: float = 1e-6  # [rad] / [m]
    rollout_horizon: float = 0.5  # [s]

    def __post_init__(self) -> None:
        for name in ("atol", "rtol", "rollout_atol", "rollout_horizon"):
            value = getattr(self, name)
            if not (is_finite(value) and value >= 0):
                raise ParameterError(name, value, "a finite number >= 0")

    def bound(self, scale: float) -> float:
        """Tolerance for a quantity whose magnitude is ``scale``."""
        return self.atol + self.rtol * scale


@dataclass(frozen=True)
class ValidationSettings:
    """How much to compare.

    Attributes:
        samples: Number of random states for the sampled comparisons.
        seed: Seed of the random generator.
        rollout_time: Duration of the open-loop rollout [s] (0 disables it).
        velocity_range: Joint velocities are drawn from U(-v, v) [rad/s].
        torque_range: Joint torques are drawn from U(-tau, tau) [N m].
        acceleration_range: Joint accelerations are drawn from U(-a, a) [rad/s^2].
        tolerances: Pass/fail thresholds.
        strict: Judge against the tolerances alone, ignoring the precision the files print
            (by default a file printed with 6 significant digits is allowed the differences
            that rounding to 6 digits can make, propagated to every derived quantity).
    """

    samples: int = 10000
    seed: int = 0
    rollout_time: float = 1.0  # [s]
    velocity_range: float = 1.0  # [rad/s]
    torque_range: float = 20.0  # [N m]
    acceleration_range: float = 5.0  # [rad/s^2]
    tolerances: Tolerances = field(default_factory=Tolerances)
    strict: bool = False

    def __post_init__(self) -> None:
        if not (isinstance(self.samples, int) and self.samples >= 1):
            raise ParameterError("samples", self.samples, "an integer >= 1")
        if not (isinstance(self.seed, int) and self.seed >= 0):
            raise ParameterError("seed", self.seed, "an integer >= 0")
        for name in ("rollout_time", "velocity_range", "torque_range", "acceleration_range"):
            value = getattr(self, name)
            if not (is_finite(value) and value >= 0):
                raise ParameterError(name, value, "a finite number >= 0")


@dataclass(frozen=True)
class Finding:
    """One static comparison of one body or joint quantity between the two files.

    Attributes:
        quantity: What was compared (e.g. ``"body mass"``, ``"joint axis"``).
        item: The body or joint.
        urdf_value: The URDF's value (world frame at q = 0 for bodies and axes); ``None``:
            the URDF has none (e.g. no limit).
        mjcf_value: The MJCF's value; ``None``: the MJCF has none (e.g. an unlimited motor).
        unit: Unit of the values.
        error: Largest absolute difference.
        scale: Magnitude of the quantity (the relative tolerance applies to it).
        allowance: Difference that the printed precision of the two files allows.
        tolerance: ``atol + rtol * scale + allowance``.
        observable: Whether the dynamics of this chain see the difference (``None``: not
            assessed, e.g. for limits, which free dynamics never see).
        description: One line naming the item, both values and the quantity.
    """

    quantity: str
    item: str
    urdf_value: float | tuple[float, ...] | None
    mjcf_value: float | tuple[float, ...] | None
    unit: str
    error: float
    scale: float
    allowance: float = 0.0
    tolerance: float = 0.0
    observable: bool | None = None
    description: str = ""

    @property
    def passed(self) -> bool:
        """Whether the difference is within tolerance."""
        return bool(self.error <= self.tolerance)


@dataclass(frozen=True)
class QuantityResult:
    """Comparison of one quantity (e.g. the mass matrix) between the two models.

    Attributes:
        quantity: What was compared.
        group: ``"static"``, ``"sampled"`` or ``"rollout"``.
        unit: Unit of the errors.
        max_error: Largest absolute error.
        mean_error: Mean absolute error.
        tolerance: Threshold on ``max_error``.
        worst_item: Joint, frame or body where the largest error occurred.
        worst_sample: Index of the sample (or rollout step) of the largest error, if any.
        per_item: Max absolute error per joint, frame or body.
        passed: Whether ``max_error <= tolerance``.
        detail: Free text (e.g. the agreement horizon of a rollout).
    """

    quantity: str
    group: str
    unit: str
    max_error: float
    mean_error: float
    tolerance: float
    worst_item: str
    worst_sample: int | None
    per_item: dict[str, float]
    passed: bool
    detail: str = ""


@dataclass(frozen=True)
class ValidationReport:
    """Everything a validation found.

    Attributes:
        urdf: Source of the URDF.
        mjcf: Source of the MJCF.
        joints: Matched joint names, in chain order.
        frames: Compared frame names.
        settings: What was compared.
        results: One entry per quantity.
        diagnosis: Where the models first differ (``None`` when they agree).
        discrepancies: Every static difference out of tolerance, in chain order.
        matching: How joints and frames were matched, one line each.
        notes: Remarks that do not fail the validation (e.g. what was excluded and why).
        timings: Wall time per stage [s].
        plausibility: Bodies of the compiled MJCF whose inertia or centre of mass their
            geometry cannot hold (:mod:`pacro.validate.plausibility`), one line each. They do
            not fail the comparison: two files can agree on an impossible body.
    """

    urdf: str
    mjcf: str
    joints: tuple[str, ...]
    frames: tuple[str, ...]
    settings: ValidationSettings
    results: tuple[QuantityResult, ...]
    diagnosis: str | None
    notes: tuple[str, ...]
    timings: dict[str, float]
    discrepancies: tuple[Finding, ...] = ()
    matching: tuple[str, ...] = ()
    plausibility: tuple[str, ...] = ()

    @property
    def passed(self) -> bool:
        """True when every quantity is within tolerance."""
        return all(r.passed for r in self.results)

    @property
    def failures(self) -> tuple[QuantityResult, ...]:
        """The quantities out of tolerance."""
        return tuple(r for r in self.results if not r.passed)

    def result(self, quantity: str) -> QuantityResult:
        """The result of the quantity called ``quantity``."""
        return next(r for r in self.results if r.quantity == quantity)

    def to_dict(self) -> dict:
        """JSON-ready dictionary."""
        out = asdict(self)
        out["passed"] = self.passed
        for d, f in zip(out["discrepancies"], self.discrepancies, strict=True):
            d["passed"] = f.passed
        return out
