"""Printed precision: how many significant digits a file prints, and what rounding allows.

A file written with 6 significant digits (MuJoCo's XML writer, many hand-made files) differs from
its source by up to half a unit in the 6th digit of every number. The allowance of a quantity is
found by propagation: the Pinocchio model is perturbed within that relative precision (every
mass, COM, inertia entry, joint placement, limit and joint parameter) a few times, and each
quantity is recomputed; the largest change, times a safety factor, is what rounding may explain.
"""

from __future__ import annotations

import re

import numpy as np
import pinocchio as pin

FULL_PRECISION = 15
"""A file that prints this many significant digits or more is taken as exact (float64)."""
SAFETY = 4.0
"""Factor on the largest change seen over the perturbed models (random draws, not the worst)."""
DRAWS = 4
"""Perturbed models per validation."""

_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
_ATTRIBUTE = re.compile(r'=\s*"([^"]*)"')


def significant_digits(token: str) -> int:
    """Significant digits of a printed number (``"-6.28319"`` -> 6, ``"0.0015"`` -> 2)."""
    mantissa = re.split(r"[eE]", token.lstrip("+-"))[0]
    digits = mantissa.replace(".", "").lstrip("0")
    if "." not in mantissa:
        digits = digits.rstrip("0")  # 1500 is printed to 2 digits at least
    return len(digits)


def printed_digits(text: str) -> int:
    """The most significant digits any number in the file's attributes is printed with.

    A writer that rounds to N digits never prints more than N, so the maximum over the file is
    its precision. Returns :data:`FULL_PRECISION` for files printed at full float precision.
    """
    best = 0
    for value in _ATTRIBUTE.findall(text):
        for token in _NUMBER.findall(value):
            best = max(best, significant_digits(token))
            if best >= FULL_PRECISION:
                return FULL_PRECISION
    return best or FULL_PRECISION


def rounding_unit(digits: int) -> float:
    """Largest relative rounding error of a number printed with ``digits`` digits."""
    # x = m 10^e with 1 <= m < 10 printed to d digits errs by 0.5 10^(e-d+1) <= 0.5 10^(1-d) x
    return 0.0 if digits >= FULL_PRECISION else 0.5 * 10.0 ** (1 - digits)


def perturbed_models(pm: pin.Model, unit: float, seed: int = 0,
                     draws: int = DRAWS) -> list[pin.Model]:  # fmt: skip
    """Copies of ``pm`` with every printed parameter moved by up to ``unit`` of itself."""
    if unit <= 0:
        return []
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(draws):
        m = pin.Model(pm)

        def jitter(x: np.ndarray) -> np.ndarray:
            x = np.asarray(x, dtype=float)
            return x * (1.0 + unit * rng.uniform(-1.0, 1.0, x.shape))

        for j in range(1, m.njoints):
            inertia = m.inertias[j]
            matrix = np.asarray(inertia.inertia)
            # A writer may store the principal moments and axes (MuJoCo does): the error of
            # every entry scales with the largest moment, not with the entry itself.
            noise = unit * np.max(np.abs(matrix)) * rng.uniform(-1.0, 1.0, (3, 3))
            sym = matrix + 0.5 * (noise + noise.T)
            m.inertias[j] = pin.Inertia(float(jitter(inertia.mass)),
                                        jitter(inertia.lever), sym)  # fmt: skip
            placement = m.jointPlacements[j]
            rotation = placement.rotation @ pin.exp3(unit * rng.uniform(-1.0, 1.0, 3))
            m.jointPlacements[j] = pin.SE3(rotation, jitter(placement.translation))
        for f in range(m.nframes):
            frame = m.frames[f]
            rotation = frame.placement.rotation @ pin.exp3(unit * rng.uniform(-1.0, 1.0, 3))
            frame.placement = pin.SE3(rotation, jitter(frame.placement.translation))
            m.frames[f] = frame
        for name in ("lowerPositionLimit", "upperPositionLimit", "effortLimit", "damping",
                     "friction", "armature"):  # fmt: skip
            values = np.asarray(getattr(m, name), dtype=float)
            finite = np.isfinite(values)
            values[finite] = jitter(values[finite])
            setattr(m, name, values)
        out.append(m)
    return out
