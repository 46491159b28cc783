"""The estimators pacro knows, by name: one line each, and one factory.

A new estimator is one module (a subclass of :class:`~pacro.estimation.Estimator` and a
builder taking :class:`~pacro.estimation.EstimatorInputs`) plus one line here; the command
line's ``--estimator`` choices and the rig's validation read this registry.
"""

from __future__ import annotations

from collections.abc import Callable

from .._registry import lookup
from ._base import Estimator, EstimatorInputs
from .ekf import build_ekf
from .luenberger import build_luenberger

ESTIMATORS: dict[str, Callable[[EstimatorInputs], Estimator]] = {
    "ekf": build_ekf,
    "luenberger": build_luenberger,
}
"""Builders by name (``none``, no estimator, is the rig's choice, not an entry)."""


def make_estimator(name: str, inputs: EstimatorInputs) -> Estimator:
    """Build the estimator ``name`` for ``inputs``.

    Raises:
        UnknownNameError: No such estimator (lists the registered ones).
    """
    return lookup(ESTIMATORS, "estimator", name)(inputs)
