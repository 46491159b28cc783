"""One sweep record per run: the grid keys, the status and the run's own summary, flattened."""

from __future__ import annotations

import json
import logging
import math
import os
import time
import traceback
from typing import Any

import numpy as np

from .._provenance import provenance
from .grid import RunSpec
from .probe import host_probe_ms

STATUSES: tuple[str, ...] = ("ok", "fell", "failed")
"""``ok``: balanced to the end; ``fell``: the pendulum fell or the simulation became unstable
(a result, data kept); ``failed``: the run raised or its worker process died."""


PER_JOINT = ("torque_rate_nm", "torque_saturation")
"""Per-joint metrics written as one column per joint."""


def _plain(value: Any) -> Any:
    """A JSON- and Parquet-friendly scalar: NaN/inf become None, sequences become JSON text."""
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, list | tuple | np.ndarray):
        return json.dumps(np.asarray(value).tolist() if isinstance(value, np.ndarray)
                          else list(value), default=str)  # fmt: skip
    return value


def flatten(tree: dict, prefix: str = "") -> dict:
    """Nested dicts to one level, keys joined with dots."""
    flat: dict = {}
    for k, v in tree.items():
        name = f"{prefix}{k}"
        if isinstance(v, dict):
            flat.update(flatten(v, f"{name}."))
        elif name in PER_JOINT:  # one column per arm joint: name.j1 ... name.j4
            for i, x in enumerate(v, 1):
                flat[f"{name}.j{i}"] = _plain(x)
        else:
            flat[name] = _plain(v)
    return flat


def ok_record(spec: RunSpec, summary: dict, host_probe: float | None = None) -> dict:
    """The record of a run that completed (balanced or fell): grid keys win over the summary.

    ``host_probe`` is :func:`~pacro.experiments.probe.host_probe_ms` just before the run [ms].
    """
    body = flatten(summary)
    body.pop("task", None)  # the summary names figure eights "figureeight"; the grid key wins
    return {**spec.grid_keys(), "key": spec.key, "label": spec.label,
            "status": "fell" if summary["fell"] else "ok", "error": "", **body,
            "host_probe_ms": host_probe}  # fmt: skip


def failed_record(spec: RunSpec, error: str, wall_time_s: float | None = None,
                  host_probe: float | None = None) -> dict:  # fmt: skip
    """The record of a run that raised or whose worker died (with this code's provenance)."""
    return {**spec.grid_keys(), "key": spec.key, "label": spec.label, "status": "failed",
            "error": error, "fell": None, "wall_time_s": wall_time_s,
            "host_probe_ms": host_probe, **flatten({"provenance": provenance()})}  # fmt: skip


class _Warnings(logging.Handler):
    """The warnings pacro logs during one run, each once, in order."""

    def __init__(self) -> None:
        super().__init__(logging.WARNING)
        self.messages: dict[str, None] = {}

    def emit(self, record: logging.LogRecord) -> None:
        self.messages.setdefault(record.getMessage())

    def text(self) -> str:
        return " | ".join(self.messages)


def execute(spec: RunSpec, save_root: str | None = None) -> dict:
    """Run one spec in this process and return its record; never raises for a failing run.

    The run is the one ``pacro run-*`` makes from the same options, so its figures are
    bit-identical to a run alone.

    Args:
        spec: The run.
        save_root: Also save the run's folder (``summary.json``, ``run.npz``) as
            ``save_root/KEY``, as ``pacro run-* --out`` would.
    """
    from ..control import run, save_run
    from ..rig import route_mujoco_warnings

    route_mujoco_warnings()
    probe = host_probe_ms()
    start = time.perf_counter()
    # A run's warnings (a target a little beyond the reach, MuJoCo's) go into its record, not
    # onto the sweep's terminal once per run.
    logger, caught = logging.getLogger("pacro"), _Warnings()
    propagate, logger.propagate = logger.propagate, False
    logger.addHandler(caught)
    try:
        result = run(spec.build_task(), spec.run_config())
    except Exception as e:  # a sweep records any failure of a single run and goes on
        tb = traceback.extract_tb(e.__traceback__)[-1]
        where = f" ({os.path.basename(tb.filename)}:{tb.lineno})" if tb else ""
        return {**failed_record(spec, f"{type(e).__name__}: {e}{where}",
                                time.perf_counter() - start, probe),
                "warnings": caught.text()}  # fmt: skip
    finally:
        logger.removeHandler(caught)
        logger.propagate = propagate
    if save_root is not None:
        save_run(result, os.path.join(save_root, spec.key), plots=False, host_probe_ms=probe)
    return {**ok_record(spec, result.summary(), probe), "warnings": caught.text()}
