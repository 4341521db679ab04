"""Fixed-step classical Runge-Kutta (RK4) for small numpy state vectors.

Used by the chapter 4 models (single neuron, N-neuron network, single Van der Pol
oscillator). The four-oscillator CPGs inline their own float RK4 for speed.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

Derivative = Callable[[np.ndarray, np.ndarray], None]


class Rk4:
    """RK4 stepper over a state of fixed size with preallocated stage buffers.

    ``derivative(state, out)`` must write d(state)/dt into ``out`` without allocating.
    :meth:`advance` integrates over ``dt`` in equal substeps no longer than ``max_step``.
    """

    def __init__(self, derivative: Derivative, size: int, max_step: float):
        if not max_step > 0.0:
            raise ValueError(f'max_step={max_step} must be > 0 (s)')
        self._derivative = derivative
        self._max_step = float(max_step)
        self._k1 = np.zeros(size)
        self._k2 = np.zeros(size)
        self._k3 = np.zeros(size)
        self._k4 = np.zeros(size)
        self._stage = np.zeros(size)

    def advance(self, state: np.ndarray, dt: float) -> None:
        """Integrate ``state`` in place over ``dt`` seconds (dt >= 0, finite)."""
        if not (math.isfinite(dt) and dt >= 0.0):
            raise ValueError(f'dt={dt} must be finite and >= 0 (s)')
        if dt == 0.0:
            return
        substeps = max(1, math.ceil(dt / self._max_step - 1e-9))
        h = dt / substeps
        for _ in range(substeps):
            self._single_step(state, h)

    def _single_step(self, state: np.ndarray, h: float) -> None:
        f, k1, k2, k3, k4, s = (self._derivative, self._k1, self._k2, self._k3, self._k4,
                                self._stage)
        f(state, k1)
        np.multiply(k1, 0.5 * h, out=s)
        s += state
        f(s, k2)
        np.multiply(k2, 0.5 * h, out=s)
        s += state
        f(s, k3)
        np.multiply(k3, h, out=s)
        s += state
        f(s, k4)
        # state += h/6 (k1 + 2 k2 + 2 k3 + k4), accumulated in k2 to avoid temporaries
        k2 += k3
        k2 *= 2.0
        k2 += k1
        k2 += k4
        k2 *= h / 6.0
        state += k2


def float_rk4(derivative):
    """Classical RK4 step over a list of floats for ``derivative(s, *inputs) -> tuple``.

    Returns ``rk4(s, h, *inputs) -> list``: plain-float arithmetic, which beats numpy for
    the 8-16 states of the four-oscillator CPGs by a wide margin.
    """

    def rk4(s, h, *inputs):
        half = 0.5 * h
        k1 = derivative(s, *inputs)
        k2 = derivative([x + half * k for x, k in zip(s, k1)], *inputs)
        k3 = derivative([x + half * k for x, k in zip(s, k2)], *inputs)
        k4 = derivative([x + h * k for x, k in zip(s, k3)], *inputs)
        sixth = h / 6.0
        return [x + sixth * (a + 2.0 * (b + c) + d)
                for x, a, b, c, d in zip(s, k1, k2, k3, k4)]

    return rk4
