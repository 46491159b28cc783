"""The controller and a robot stand-in as two processes on the wall clock.

``pacro serve`` (:class:`ControllerServer`) and ``pacro robot`` (:class:`RobotStandIn`), over
:mod:`pacro.wire`; what they measured: :mod:`pacro.realtime.report`.
"""

from .clock import Ticker
from .robot import MODES, RobotRecord, RobotSettings, RobotStandIn, bounds_of
from .serve import ControllerServer, ServeRecord, ServeSettings

__all__ = [
    "MODES",
    "ControllerServer",
    "RobotRecord",
    "RobotSettings",
    "RobotStandIn",
    "ServeRecord",
    "ServeSettings",
    "Ticker",
    "bounds_of",
]
