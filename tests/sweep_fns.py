"""Run functions for the sweep tests: module-level, so worker processes can import them."""

import os
import signal

from pacro.experiments import execute

FAIL_DIRECTION = "y"  # runs with this setpoint direction misbehave


def raising(spec):
    """The real run, except that one spec raises inside the run function."""
    if spec.direction == FAIL_DIRECTION:
        raise RuntimeError("forced failure")
    return execute(spec)


def segfaulting(spec):
    """The real run, except that one spec kills its worker process as a segfault would."""
    if spec.direction == FAIL_DIRECTION:
        os.kill(os.getpid(), signal.SIGSEGV)
    return execute(spec)
