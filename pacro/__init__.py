"""pacro: pendulum acrobatics on a Barrett WAM with Crocoddyl and MuJoCo."""

from .exceptions import PacroError

__version__ = "0.1.0"

__all__ = ["PacroError", "__version__"]
