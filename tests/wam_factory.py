"""A problem factory of the default rotated WAM, shared by the control tests."""

import numpy as np

from pacro.control import ProblemFactory, ProblemSettings
from pacro.models import get_configuration, load_pinocchio, preset_params

LIMITS = np.array([150.0, 125.0, 40.0, 60.0])


def rotated_factory(**settings) -> ProblemFactory:
    """The default preset's rotated configuration at rest, ``ProblemSettings(**settings)``."""
    model = load_pinocchio(preset_params("default", "rotated"))
    x0 = np.concatenate([get_configuration("rotated").q, np.zeros(6)])
    return ProblemFactory(model, x0, LIMITS, ProblemSettings(**settings))
