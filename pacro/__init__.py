"""pacro: pendulum acrobatics on a Barrett WAM with Crocoddyl and MuJoCo."""

from ._gl import select_backend as _select_gl_backend

_select_gl_backend()  # before anything imports mujoco: MuJoCo reads MUJOCO_GL once

from .exceptions import PacroError  # noqa: E402

__version__ = "0.1.0"

__all__ = ["PacroError", "__version__"]
