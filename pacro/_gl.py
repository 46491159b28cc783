"""Choose MuJoCo's offscreen OpenGL backend before mujoco is imported.

MuJoCo reads ``MUJOCO_GL`` once, at import. Without a display pacro picks EGL where libEGL is
installed, else OSMesa; a value the user set is kept. :func:`backend` says what is in use.
"""

from __future__ import annotations

import ctypes.util
import os

__all__ = ["backend", "select_backend"]


def select_backend() -> None:
    """Set ``MUJOCO_GL`` for headless rendering unless it is set or a display exists."""
    if "MUJOCO_GL" in os.environ or os.environ.get("DISPLAY"):
        return
    if ctypes.util.find_library("EGL"):
        os.environ["MUJOCO_GL"] = "egl"
    elif ctypes.util.find_library("OSMesa"):
        os.environ["MUJOCO_GL"] = "osmesa"


def backend() -> str:
    """The OpenGL backend MuJoCo uses (``egl``, ``osmesa``, ``glfw``, ``disable``...)."""
    return os.environ.get("MUJOCO_GL", "glfw") or "glfw"
