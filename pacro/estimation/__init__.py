"""State estimation for the rig: what the controller knows of the state it cannot read.

Below :mod:`pacro.control` (it uses only the models): an extended Kalman filter on the full
state of arm and pendulum with a torque disturbance per arm joint
(:class:`ExtendedKalmanFilter`), fusing joint readings at every step with late motion-capture
frames at their own time stamps; and the lab's observer for the comparison
(:class:`LuenbergerObserver`: model prediction, constant gains on position innovations).
"""

from ._base import EstimatorStats, Frame
from .ekf import EkfSettings, ExtendedKalmanFilter
from .luenberger import LuenbergerObserver, LuenbergerSettings

__all__ = ["EkfSettings", "EstimatorStats", "ExtendedKalmanFilter", "Frame",
           "LuenbergerObserver", "LuenbergerSettings"]
