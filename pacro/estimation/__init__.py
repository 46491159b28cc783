"""State estimation for the rig: what the controller knows of the state it cannot read.

Below :mod:`pacro.rig` (it uses only the models). :class:`Estimator` holds the whole contract
(reset, predict, an update per sensor with its time stamp, state, covariance, stats);
:data:`ESTIMATORS` lists the implementations by name and :func:`make_estimator` builds one:
an extended Kalman filter on the full state of arm and pendulum with a torque disturbance per
arm joint (:class:`ExtendedKalmanFilter`), fusing joint readings at every step with late
motion-capture frames at their own time stamps; and the lab's observer for the comparison
(:class:`LuenbergerObserver`: model prediction, constant gains on position innovations).
"""

from ._base import Estimator, EstimatorInputs, EstimatorStats, Frame
from .ekf import EkfSettings, ExtendedKalmanFilter
from .luenberger import LuenbergerObserver, LuenbergerSettings
from .registry import ESTIMATORS, make_estimator

__all__ = ["ESTIMATORS", "EkfSettings", "Estimator", "EstimatorInputs", "EstimatorStats",
           "ExtendedKalmanFilter", "Frame", "LuenbergerObserver", "LuenbergerSettings",
           "make_estimator"]
