"""Replay a saved run, or show a model, in MuJoCo Studio.

Studio's desktop viewer where a display exists, else its web viewer, served on loopback unless
``host`` names another interface (:mod:`pacro.viz._studio_web`).
"""


import os
import threading
import time
from collections.abc import Callable  # no postponed annotations: Studio reads handler types
from pathlib import Path

import mujoco
import numpy as np

from ..exceptions import ParameterError, UnknownNameError
from ..models import CONFIGURATIONS, MOUNTS, get_configuration, load_mujoco, preset_params
from ..runs.folder import load_run
from . import _studio_web
from ._studio_web import LOOPBACK, check_host, is_loopback
from .video import scene_model

__all__ = ["LOOPBACK", "check_host", "is_loopback", "view"]


def _source(target: str, configuration: str | None) -> tuple[mujoco.MjModel, np.ndarray, float]:
    """(scene model, recorded qpos per frame, frame period [s]) of a run folder or model."""
    path = Path(target)
    if path.is_dir():
        run = load_run(path)
        q = run.arrays["q"]
        t = run.arrays["t"]
        return scene_model(run), q, float(t[1] - t[0]) if t.size > 1 else 0.002
    if target in MOUNTS or target in CONFIGURATIONS:
        conf = get_configuration(configuration or (target if target in CONFIGURATIONS
                                                   else "standard" if target == "standard"
                                                   else "rotated"))  # fmt: skip
        mount = target if target in MOUNTS else conf.mount
        if conf.mount != mount:
            raise ParameterError("configuration", conf.name, f"a configuration of the {mount} "
                                 "mount")  # fmt: skip
        model = load_mujoco(preset_params("default", mount), scene=True)
        return model, np.array([conf.q]), 1.0
    if path.is_file():
        from ..models import load_mujoco_xml

        model = load_mujoco_xml(path)
        q = model.key_qpos[:1] if model.nkey else model.qpos0[None, :]
        return model, np.array(q), 1.0
    raise UnknownNameError("run folder or model", target,
                           [*MOUNTS, *CONFIGURATIONS, "RUN_DIR", "FILE.xml"])  # fmt: skip


def _replay_plugin(frames: np.ndarray, period: float):
    from mujoco.studio import messages, plugin, sim

    class Replay(plugin.SimPlugin):
        """Steps through the recorded frames in real time (loops), pausable from the UI.

        While paused it leaves the state alone, so Studio's history scrubbing (SimHistory)
        shows the frame chosen; playing on resumes from that frame's time.
        """

        def __init__(self) -> None:
            self.paused = False
            self.start = time.perf_counter()
            self.offset = 0.0
            self.data = None

        @messages.handler(priority=messages.Priority.INTERNAL)
        def _on_pause(self, event: messages.RequestPauseEvent) -> bool:
            self._set_paused(event.pause_state != sim.PauseState.kRunning)
            return True

        @messages.handler(priority=messages.Priority.INTERNAL)
        def _on_step_control(self, event: messages.StepControlSnapshot) -> bool:
            self._set_paused(event.pause_state != sim.PauseState.kRunning)
            return True

        def _set_paused(self, paused: bool) -> None:
            now = time.perf_counter()
            if paused and not self.paused:
                self.offset += now - self.start
            elif self.paused and not paused:
                self.start = now
                if self.data is not None:  # resume where the user scrubbed to
                    self.offset = float(self.data.time)
            self.paused = paused

        @messages.handler(priority=messages.Priority.INTERNAL)
        def _on_step(self, event: messages.StepEvent) -> None:
            self.data = event.data
            if self.paused:
                time.sleep(1 / 120)
                return
            elapsed = self.offset + time.perf_counter() - self.start
            k = int(elapsed / period) % len(frames)
            event.data.qpos[:] = frames[k]
            event.data.time = k * period
            mujoco.mj_forward(event.model, event.data)
            time.sleep(1 / 120)  # pace the loop (Studio's sync never sleeps)

    return Replay()


def view(target: str, *, configuration: str | None = None, web: bool | None = None,
         port: int = 0, host: str = LOOPBACK,
         on_url: Callable[[str], None] | None = None,
         stop: threading.Event | None = None) -> None:  # fmt: skip
    """Open ``target`` (a run folder, a mount, a configuration or an MJCF file) in Studio.

    Blocks until the viewer closes or ``stop`` is set. The web viewer listens on ``host`` only
    (loopback by default; checked against the operating system's socket table) and its URL
    goes to ``on_url``.

    Args:
        target: Run folder (replayed in a loop), ``standard``/``rotated``, a configuration
            name, or an MJCF file.
        configuration: Named configuration for a mount.
        web: Force the web viewer (default: when there is no display).
        port: Web viewer port (0: a free one).
        host: IP address the web viewer listens on; anything but loopback lets other
            machines connect to a server without authentication.
        on_url: Called with the web viewer's URL.
        stop: Set to close the viewer.

    Raises:
        ParameterError: ``host`` is not an IP address.
        ViewerBindError: The viewer cannot be bound to ``host`` alone (nothing is served).
    """
    from mujoco.studio import viewer_protocol

    host = check_host(host)
    model, frames, period = _source(target, configuration)
    data = mujoco.MjData(model)
    data.qpos[:] = frames[0]
    mujoco.mj_forward(model, data)
    web = (not os.environ.get("DISPLAY")) if web is None else web
    if web:
        port = _free_port(host, port)
    config = {"title": f"pacro: {target}", "gfx": "web" if web else "", "http_port": port}
    from mujoco.studio import sim_history

    plugins = [_replay_plugin(frames, period), sim_history.SimHistory()]
    if web:
        handle = _studio_web.launch(config, plugins, host)
    else:
        from mujoco.studio import launch_native

        handle = launch_native.launch(viewer_protocol.ViewerConfig(**config), plugins=plugins)
    with handle:
        handle.set_model(model, data=data)
        if web and on_url is not None:
            on_url(_studio_web.url(host, port))
        while handle.is_running() and not (stop and stop.is_set()):
            model, data = handle.sync()


def _free_port(host: str, port: int = 0) -> int:
    """``port`` if it is free on ``host`` (else a ParameterError), or a free one if 0."""
    import socket

    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    with socket.socket(family, socket.SOCK_STREAM) as sock:
        try:
            sock.bind((host, port))
        except OSError as e:
            raise ParameterError("port", port, f"a free TCP port on {host} ({e.strerror})") from e
        return int(sock.getsockname()[1])
