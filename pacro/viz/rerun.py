"""A Rerun recording (``.rrd``) of a run: truth against the estimate, markers, target, torques.

Needs the optional extra ``rerun`` (``pip install -e ".[rerun]"``). Open the file with the
Rerun viewer (``rerun FILE.rrd``) to see what the estimator did: the true pole and the pole
of the estimated configuration, the markers of every motion-capture frame as measured, the
tip and its target in 3-D, and over time the hinge angles (truth, estimate), the tilt and the
torques.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pinocchio as pin

from ..exceptions import PacroError
from ..models import get_configuration, load_pinocchio, preset_params

_STRIDE = 5
"""Log 3-D poses every this many steps (10 ms); scalars at every step."""


def _pole(model: pin.Model, data: pin.Data, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    pin.framesForwardKinematics(model, data, q)
    pivot = data.oMi[model.getJointId("pendulum_x")].translation.copy()
    return pivot, data.oMf[model.getFrameId("pendulum_tip")].translation.copy()


def check_rerun() -> None:
    """Raise :class:`PacroError` unless rerun-sdk can be imported (before a long run)."""
    try:
        import rerun  # noqa: F401
    except ImportError as e:
        raise PacroError("--rerun needs rerun-sdk: pip install -e \".[rerun]\"") from e


def write_rerun(result, path: str | os.PathLike) -> Path:
    """Write ``result`` (a :class:`~pacro.control.RunResult`) as a Rerun recording.

    Raises:
        PacroError: rerun-sdk is not installed.
    """
    check_rerun()
    import rerun as rr

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)  # checked writable before the run
    s, rec = result.settings, result.record
    params = s.model.apply(preset_params(s.preset, get_configuration(s.configuration).mount))
    model = load_pinocchio(params)
    data = model.createData()
    nq = rec.q.shape[1]
    stream = rr.RecordingStream("pacro")
    stream.save(str(path))
    stream.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    stream.log("world/target_path", rr.LineStrips3D([rec.tip_target[::_STRIDE]],
                                                     colors=[[120, 120, 120]]), static=True)
    frames = list(rec.mocap_frames)
    j = 0
    for k in range(rec.t.size):
        stream.set_time("sim_time", duration=float(rec.t[k]))
        for i in range(rec.tau.shape[1]):
            stream.log(f"torque/j{i + 1}", rr.Scalars(float(rec.tau[k, i])))
        stream.log("tilt_deg", rr.Scalars(float(rec.angle_deg[k])))
        for h, name in enumerate(("x", "y")):
            truth = float(np.degrees(rec.q[k, nq - 2 + h]))
            stream.log(f"hinge_{name}_deg/truth", rr.Scalars(truth))
            if rec.estimate is not None:
                stream.log(f"hinge_{name}_deg/estimate",
                           rr.Scalars(float(np.degrees(rec.estimate[k, nq - 2 + h]))))  # fmt: skip
        if k % _STRIDE == 0:
            stream.log("world/tip", rr.Points3D([rec.tip[k]], radii=0.006, colors=[[230, 80, 40]]))
            stream.log("world/target", rr.Points3D([rec.tip_target[k]], radii=0.006,
                                                   colors=[[40, 160, 60]]))  # fmt: skip
            stream.log("world/pole/truth", rr.LineStrips3D([[rec.pivot[k], rec.tip[k]]],
                                                           colors=[[230, 80, 40]]))  # fmt: skip
            if rec.estimate is not None:
                stream.log("world/pole/estimate", rr.LineStrips3D(
                    [list(_pole(model, data, rec.estimate[k, :nq]))], colors=[[40, 120, 230]]))
        while j < len(frames) and frames[j][0] <= rec.t[k] + 1e-12:
            stream.set_time("sim_time", duration=float(frames[j][0]))  # when it was taken
            stream.log("world/markers", rr.Points3D(frames[j][1], radii=0.004,
                                                    colors=[[250, 200, 30]]))  # fmt: skip
            j += 1
    stream.flush()
    return path
