"""The low-pass filter on the joint velocities both CPGs feed back (eq. 5.8-5.9's dtheta/dt).

Why a filter. The velocity term K_d dtheta/dt enters eq. 5.1 as tau du/dt = ... - K_d dtheta/dt,
so far above the neurons' corner 1/(2 pi tau) the joint's motion passes to u, and on through
the output gain to the target, with a gain of about K_d / tau that does not fall with
frequency: the feedback adds stiffness to the joint PD at every frequency. A command latency
makes that loop ring (measured with the default preset at 2 ms control and 5 ms latency: the
knee torque 90 % above 10 Hz, a 25 Hz oscillation, the robot shuffling and falling). A
first-order low-pass of time constant T caps that gain at about K_d / T above 1/(2 pi T) while
the gait's rhythm (about 2 Hz) passes. Beyond the thesis, which feeds the velocity unfiltered
(T = 0, the default); a real robot's velocity is a filtered difference of encoder counts anyway.
"""
from __future__ import annotations

import math


class VelocityFilter:
    """First-order low-pass of four joint velocities, exact for a velocity held over each
    step: y += (1 - exp(-dt / T)) (x - y). T = 0 passes the input through. The first sample
    after reset() sets the state (no transient from zero)."""

    def __init__(self, time_constant_s: float = 0.0) -> None:
        self.time_constant_s = float(time_constant_s)
        self.reset()

    def reset(self) -> None:
        """Forget the state: the next sample passes through and starts the filter."""
        self._y: list[float] | None = None

    def update(self, dt: float, d0: float, d1: float, d2: float, d3: float):
        """The filtered velocities after a step of `dt` [s] with these inputs [rad/s]."""
        if self.time_constant_s <= 0.0:
            return d0, d1, d2, d3
        y = self._y
        if y is None:
            self._y = [d0, d1, d2, d3]
            return d0, d1, d2, d3
        a = 1.0 - math.exp(-dt / self.time_constant_s)
        y[0] += a * (d0 - y[0])
        y[1] += a * (d1 - y[1])
        y[2] += a * (d2 - y[2])
        y[3] += a * (d3 - y[3])
        return y[0], y[1], y[2], y[3]
