"""The actuators: commanded torques delayed, then scaled and offset, as the plant applies them."""

from __future__ import annotations

import numpy as np

from .settings import PlantSettings


class Actuator:
    """Commanded -> applied torques: delay, then scale and bias (per joint; built once)."""

    def __init__(self, plant: PlantSettings, delay_steps: int, nu: int) -> None:
        self.scale, self.bias = plant.torque_scale, np.array(plant.torque_offsets[:nu])
        self.exact = plant.exact_actuation
        self.delay = delay_steps
        self._queue = np.zeros((delay_steps + 1, nu))  # ring buffer of the last commands
        self._k = 0
        self._out = np.zeros(nu)
        self._cmd = self._out

    def reset(self) -> None:
        """Forget queued commands."""
        self._k = 0

    @property
    def commanded(self) -> np.ndarray:
        """The command acting now: after the delay, before scale and bias (what was sent)."""
        return self._cmd

    def apply(self, u: np.ndarray) -> np.ndarray:
        """The torque applied now, given the command computed now (array reused)."""
        if self.delay:
            n = self._queue.shape[0]
            if self._k == 0:  # hold the first command until the delayed ones arrive
                self._queue[:] = u
            self._queue[self._k % n] = u
            u = self._queue[(self._k - self.delay) % n] if self._k >= self.delay else \
                self._queue[0]  # fmt: skip
            self._k += 1
        self._cmd = u
        if self.exact:
            self._out[:] = u
        else:
            np.multiply(u, self.scale, out=self._out)
            self._out += self.bias
        return self._out
