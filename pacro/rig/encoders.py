"""Joint encoders and a directly read pendulum: MuJoCo's state as the controller reads it."""

from __future__ import annotations

import math

import numpy as np

from .settings import SensingSettings


class Sensor:
    """Turns MuJoCo's state into what the controller reads (built once; reuses its arrays).

    Args:
        settings: Noise, filters, pendulum measurement.
        nq: Joint count (the last two are the pendulum hinges).
        dt: Simulation step [s].
    """

    def __init__(self, settings: SensingSettings, nq: int, dt: float) -> None:
        self.s = settings
        self.nq, self.dt = nq, dt
        self.pend = slice(nq - 2, nq)
        self._out = np.zeros(2 * nq)
        self._q_prev = np.zeros(nq)
        self._v_filt = np.zeros(nq)
        self._alpha = (1.0 if settings.velocity_filter_hz is None else
                       dt / (dt + 1.0 / (2 * math.pi * settings.velocity_filter_hz)))  # fmt: skip
        rate = settings.pendulum_rate_hz
        self._period = 1 if rate is None else max(1, int(round(1.0 / (rate * dt))))
        self._lag = int(round(settings.pendulum_latency_s / dt))
        # ring buffer of the true hinge (q, v) of the last lag + 1 steps
        self._history = np.zeros((self._lag + 1, 4))
        self._raw = np.zeros(nq)
        self._pend_q = np.zeros(2)
        self._pend_v = np.zeros(2)
        self._rng = np.random.default_rng(settings.seed)

    def reset(self, x0: np.ndarray) -> None:
        """Start at rest at ``x0``."""
        self._rng = np.random.default_rng(self.s.seed)
        self._q_prev[:] = x0[: self.nq]
        self._v_filt[:] = 0.0
        self._history[:] = 0.0
        self._pend_q[:] = x0[self.pend]
        self._pend_v[:] = 0.0

    def measure(self, x: np.ndarray, k: int) -> np.ndarray:
        """The measured state at step ``k`` (the returned array is reused)."""
        nq, s, out = self.nq, self.s, self._out
        q, v = out[:nq], out[nq:]
        q[:] = x[:nq]
        v[:] = x[nq:]
        if s.joint_noise > 0:
            q += self._rng.normal(0.0, s.joint_noise, nq)
        if s.encoder_resolution > 0:
            np.round(q / s.encoder_resolution, out=q)
            q *= s.encoder_resolution
        if s.velocity_filter_hz is not None:
            raw = self._raw
            if k > 0:
                np.subtract(q, self._q_prev, out=raw)
                raw /= self.dt
            else:
                raw[:] = 0.0
            self._v_filt += self._alpha * (raw - self._v_filt)
            self._q_prev[:] = q
            v[:] = self._v_filt
        if s.pendulum_rate_hz is not None or self._lag > 0:
            slot = k % self._history.shape[0]
            self._history[slot, :2] = x[self.pend]
            self._history[slot, 2:] = x[nq:][self.pend]
            if k % self._period == 0:
                # the sample of `lag` steps ago (of step 0 until then)
                oldest = self._history[max(0, k - self._lag) % self._history.shape[0]]
                old_q, old_v = oldest[:2], oldest[2:]
                if s.pendulum_rate_hz is not None and k > 0:
                    self._pend_v[:] = (old_q - self._pend_q) / (self._period * self.dt)
                else:
                    self._pend_v[:] = old_v
                self._pend_q[:] = old_q
            q[self.pend] = self._pend_q
            v[self.pend] = self._pend_v
        return out
