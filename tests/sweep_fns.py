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


def push_threshold(spec):
    """No simulation: a pendulum that falls above 0.13 N s along +x and 0.05 N s otherwise."""
    limit = 0.13 if spec.push_axis == "x" else 0.05
    fell = spec.push_impulse > limit
    return {**spec.grid_keys(), "key": spec.key, "label": spec.label,
            "status": "fell" if fell else "ok", "error": "", "fell": fell,
            "position_error_m": 1e-3, "angle_error_deg": 0.1}


def weakened(spec):
    """A deliberately weakened strategy: a 10 ms horizon (H 5 at f 1) instead of the spec's.

    The record keeps the spec's key, so the judge pairs it with the strong run. (60 ms of
    computation delay barely changes these runs: the forecast compensates it.)
    """
    from dataclasses import replace

    from pacro.control import run
    from pacro.experiments.record import ok_record

    config = spec.run_config()
    config = replace(config, mpc=replace(config.mpc, horizon=5, factor=1))
    return ok_record(spec, run(spec.build_task(), config).summary())


def provenance_state(spec):
    """No simulation: whether this run's process already held the provenance when it began."""
    from pacro._provenance import provenance

    cached = provenance.cache_info().currsize == 1
    return {"key": spec.key, "cached": cached, "fingerprint": provenance()["fingerprint"]}
