"""Underactuation of the WAM + pendulum: torques on the four arm joints, none on the hinges."""

from __future__ import annotations

import crocoddyl
import numpy as np

ACTUATIONS: tuple[str, ...] = ("selection", "full", "penalized")
"""``selection``: 4 inputs mapped onto the arm joints (a Python model); ``full``: one input per
joint with zero torque bounds on the pendulum hinges (the report's way, needs BoxFDDP);
``penalized``: one input per joint, the hinge inputs held at zero by a stiff quadratic penalty
instead of degenerate bounds (all native; the hinge inputs are never applied)."""


class ActuationModelSelection(crocoddyl.ActuationModelAbstract):
    """tau = S u with a constant selection matrix S (nv x nu): the first ``nu`` joints actuated.

    ``dtau/du = S`` is constant, so it is written once in :meth:`createData` and ``calcDiff``
    does nothing; ``calc`` writes ``tau`` in place.
    """

    def __init__(self, state: crocoddyl.StateMultibody, nu: int) -> None:
        crocoddyl.ActuationModelAbstract.__init__(self, state, nu)
        self._nu = nu
        self._selection = np.vstack([np.eye(nu), np.zeros((state.nv - nu, nu))])

    def calc(self, data, x, u=None) -> None:  # noqa: D102
        if u is not None:
            data.tau[: self._nu] = u

    def calcDiff(self, data, x, u=None) -> None:  # noqa: D102, N802
        pass

    def commands(self, data, x, tau) -> None:  # noqa: D102
        data.u[:] = tau[: self._nu]

    def createData(self):  # noqa: D102, N802
        data = crocoddyl.ActuationDataAbstract(self)
        data.dtau_du = self._selection
        return data


def make_actuation(kind: str, state: crocoddyl.StateMultibody, n_actuated: int):
    """The actuation model ``kind`` (see :data:`ACTUATIONS`)."""
    from ..exceptions import UnknownNameError

    if kind == "selection":
        return ActuationModelSelection(state, n_actuated)
    if kind in ("full", "penalized"):
        return crocoddyl.ActuationModelFull(state)
    raise UnknownNameError("actuation", kind, ACTUATIONS)
