"""The outcome of every record of a sweep, by the one rule of :mod:`pacro.runs.outcome`.

Records made before they stored an ``outcome`` get it from their status, tilt and error.
"""

from __future__ import annotations

import pandas as pd

from ..runs.outcome import classify


def outcomes(frame: pd.DataFrame) -> pd.Series:
    """``balanced``, ``missed``, ``crashed``, ``fell`` or ``failed`` per record."""

    def one(row: pd.Series) -> str:
        if row.get("status") == "failed":
            return "failed"
        stored = row.get("outcome")
        if isinstance(stored, str):
            return stored
        kind = "setpoint" if row.get("task") == "setpoint" else "path"
        return classify(row.get("status") == "fell", kind,
                        float(row.get("angle_error_deg", float("nan"))),
                        float(row.get("position_error_m", float("nan"))))  # fmt: skip

    if frame.empty:
        return pd.Series([], dtype=object, index=frame.index)
    return frame.apply(one, axis=1)


def with_outcomes(frame: pd.DataFrame) -> pd.DataFrame:
    """``frame`` with its ``outcome`` column filled for every record."""
    return frame.assign(outcome=outcomes(frame))
