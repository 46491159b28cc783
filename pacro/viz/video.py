"""Videos of saved runs: MuJoCo's offscreen renderer, tip target and trace, an overlay."""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from .._gl import backend
from .._io import check_writable_file
from ..exceptions import ModelFileError, ParameterError, RenderError
from ..models import ModelOptions, get_configuration, load_mujoco, preset_params
from ..runs.folder import RunData, load_run

FORMATS = (".mp4", ".gif")
TRACE_SEGMENTS = 150
"""Tip trace drawn as at most this many segments (the last 2 s)."""


@dataclass(frozen=True)
class VideoSettings:
    """How to render.

    Attributes:
        fps: Frames per second [1/s].
        camera: Named camera of the scene (``front``, ``side``) or ``free``.
        width: Frame width [px].
        height: Frame height [px].
    """

    fps: int = 50  # [1/s]
    camera: str = "front"
    width: int = 640  # [px]
    height: int = 480  # [px]

    def __post_init__(self) -> None:
        if not (isinstance(self.fps, int) and 1 <= self.fps <= 500):
            raise ParameterError("fps", self.fps, "an integer in [1, 500]")
        for name in ("width", "height"):
            value = getattr(self, name)
            if not (isinstance(value, int) and 16 <= value <= 4096 and value % 16 == 0):
                raise ParameterError(name, value, "a multiple of 16 in [16, 4096] px")


def scene_model(run: RunData) -> mujoco.MjModel:
    """The scene MJCF of the run's model (configuration, preset and pendulum from its summary)."""
    settings = run.summary["settings"]
    mount = get_configuration(settings["configuration"]).mount
    params = preset_params(settings["preset"], mount)
    pendulum = {k: v for k, v in settings.get("model", {}).items()
                if k.startswith("pendulum_") and v is not None}  # fmt: skip
    if pendulum:
        params = ModelOptions(**pendulum).apply(params)
    return load_mujoco(params, scene=True)


def _marker(scene: mujoco.MjvScene, kind: int, size, pos, rgba) -> None:
    if scene.ngeom >= scene.maxgeom:
        return
    mujoco.mjv_initGeom(scene.geoms[scene.ngeom], kind, np.asarray(size, dtype=float),
                        np.asarray(pos, dtype=float), np.eye(3).ravel(),
                        np.asarray(rgba, dtype=np.float32))  # fmt: skip
    scene.ngeom += 1


def _segment(scene: mujoco.MjvScene, a, b, width: float, rgba) -> None:
    if scene.ngeom >= scene.maxgeom:
        return
    geom = scene.geoms[scene.ngeom]
    mujoco.mjv_initGeom(geom, mujoco.mjtGeom.mjGEOM_CAPSULE, np.zeros(3), np.zeros(3),
                        np.eye(3).ravel(), np.asarray(rgba, dtype=np.float32))  # fmt: skip
    mujoco.mjv_connector(geom, mujoco.mjtGeom.mjGEOM_CAPSULE, width, np.asarray(a, dtype=float),
                         np.asarray(b, dtype=float))  # fmt: skip
    scene.ngeom += 1


def frames(run: RunData, settings: VideoSettings):
    """Yield the frames (H x W x 3 uint8) of a run: robot, target (red), tip trace (orange)."""
    from PIL import Image, ImageDraw

    model = scene_model(run)
    model.vis.global_.offwidth = max(model.vis.global_.offwidth, settings.width)
    model.vis.global_.offheight = max(model.vis.global_.offheight, settings.height)
    data = mujoco.MjData(model)
    a = run.arrays
    t, q, tip, target = a["t"], a["q"], a["tip"], a["tip_target"]
    angle = a.get("angle_deg", np.zeros(t.size))
    dt = float(t[1] - t[0]) if t.size > 1 else 0.002
    n_frames = int(round(run.duration * settings.fps))
    camera = -1 if settings.camera == "free" else settings.camera
    if camera != -1 and mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, camera) < 0:
        names = [model.camera(i).name for i in range(model.ncam)]
        raise ParameterError("camera", settings.camera, f"one of {', '.join(names + ['free'])}")
    try:
        renderer = mujoco.Renderer(model, settings.height, settings.width)
    except Exception as e:  # the GL backend raises many kinds
        raise RenderError(backend(), f"{e}; headless machines need libEGL (MUJOCO_GL=egl) or "
                          "OSMesa (MUJOCO_GL=osmesa)") from e  # fmt: skip
    trace_steps = max(1, int(2.0 / dt / TRACE_SEGMENTS))
    try:
        for i in range(n_frames):
            # The sample at the frame's time (a real log's rows are not evenly spaced).
            k = min(int(np.searchsorted(t, t[0] + i / settings.fps - 0.5 * dt)), t.size - 1)
            data.qpos[:] = q[k]
            mujoco.mj_forward(model, data)
            renderer.update_scene(data, camera=camera)
            scene = renderer.scene
            _marker(scene, mujoco.mjtGeom.mjGEOM_SPHERE, (0.012, 0, 0), target[k], (1, 0, 0, 0.8))
            start = max(0, k - TRACE_SEGMENTS * trace_steps)
            pts = tip[start : k + 1 : trace_steps]
            for p0, p1 in zip(pts[:-1], pts[1:], strict=True):
                _segment(scene, p0, p1, 0.003, (1.0, 0.55, 0.0, 0.9))
            image = Image.fromarray(renderer.render())
            err = float(np.linalg.norm(tip[k] - target[k]))
            ImageDraw.Draw(image).text(
                (8, 6), f"t = {t[k]:.2f} s   tip error = {1e3 * err:.1f} mm   tilt = "
                f"{float(angle[k]):.2f} deg", fill=(255, 255, 255))  # fmt: skip
            yield np.asarray(image)
    finally:
        renderer.close()


def render_run(folder: str | os.PathLike, out: str | os.PathLike | None = None,
               settings: VideoSettings | None = None,
               progress: Callable[[int, int], None] | None = None) -> Path:  # fmt: skip
    """Render a saved run to ``out`` (``.mp4`` or ``.gif``; default ``FOLDER/run.mp4``).

    ``progress(done, total)`` is called after each frame (e.g. to move a progress bar).

    Returns:
        The video file, written atomically.

    Raises:
        ModelFileError: Not a run folder.
        ParameterError: Unknown camera or format.
        RenderError: No offscreen OpenGL backend.
    """
    import imageio.v2 as imageio

    settings = settings or VideoSettings()
    run = load_run(folder)
    out = Path(out) if out is not None else run.folder / "run.mp4"
    if out.suffix.lower() not in FORMATS:
        raise ParameterError("out", str(out), f"a file ending in {' or '.join(FORMATS)}")
    check_writable_file(out)
    if run.duration <= 0 or math.isnan(run.duration):
        raise ModelFileError(str(run.folder), "the run recorded no steps")
    tmp = out.with_name(f".{out.name}.part{out.suffix}")
    try:
        if out.suffix.lower() == ".gif":
            writer = imageio.get_writer(tmp, mode="I", duration=1000 / settings.fps, loop=0)
        else:
            writer = imageio.get_writer(tmp, fps=settings.fps, codec="libx264", quality=7,
                                        pixelformat="yuv420p", macro_block_size=16)  # fmt: skip
        total = int(round(run.duration * settings.fps))
        with writer:
            for done, frame in enumerate(frames(run, settings), start=1):
                writer.append_data(frame)
                if progress is not None:
                    progress(done, total)
        os.replace(tmp, out)
    finally:
        tmp.unlink(missing_ok=True)
    return out
