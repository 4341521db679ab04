"""The online rhythm estimate both CPGs report (cpg_node's CpgState.frequency): up-crossings of
one output through its running mean, so a rhythm around a bias counts too."""
from __future__ import annotations

#: Hysteresis of the up-crossing detector, in the units of the signal (rad).
CROSSING_HYSTERESIS = 1.0e-3

#: Time constant of the running mean the signal is centred on (s).
FREQUENCY_MEAN_TIME_CONSTANT = 1.0


class FrequencyTracker:
    """Frequency of a sampled signal from its up-crossings through a first-order low-pass of
    itself (time constant FREQUENCY_MEAN_TIME_CONSTANT). A crossing counts once the centred
    signal has been below -CROSSING_HYSTERESIS since the last one; its time is interpolated
    within the sample. The estimate is 1 / (time between the last two crossings), and 0.0 until
    two crossings came or once none came for two periods (rhythm lost)."""

    def __init__(self, signal: float = 0.0) -> None:
        self.reset(signal)

    def reset(self, signal: float) -> None:
        """Start afresh at signal value `signal` (the running mean starts there)."""
        self._mean = float(signal)
        self._previous_centred = 0.0
        self._armed = False
        self._last_crossing: float | None = None
        self.frequency_hz = 0.0

    def update(self, time: float, dt: float, signal: float) -> float:
        """Take the sample `signal` at `time` [s], `dt` [s] after the previous one; returns the
        estimate [Hz]."""
        alpha = dt / (FREQUENCY_MEAN_TIME_CONSTANT + dt)
        self._mean += alpha * (signal - self._mean)
        centred = signal - self._mean
        previous = self._previous_centred
        self._previous_centred = centred
        if centred < -CROSSING_HYSTERESIS:
            self._armed = True
        elif self._armed and centred >= 0.0 > previous:
            crossing = time - dt * centred / (centred - previous)
            if self._last_crossing is not None:
                self.frequency_hz = 1.0 / (crossing - self._last_crossing)
            self._last_crossing = crossing
            self._armed = False
        if self.frequency_hz > 0.0 and (time - self._last_crossing) * self.frequency_hz > 2.0:
            self.frequency_hz = 0.0  # rhythm lost
        return self.frequency_hz
