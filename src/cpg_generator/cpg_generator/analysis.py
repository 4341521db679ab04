"""Frequency, amplitude and phase lag of oscillator traces, and isolated CPG runs.

All helpers take uniformly sampled signals (sample period ``dt`` in s). They never return
NaN: a signal without a rhythm has frequency 0.0, and asking for the phase lag of signals
without a rhythm raises ValueError.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

#: Default smallest half peak-to-peak (signal units) that counts as an oscillation.
MIN_AMPLITUDE = 1.0e-3


def amplitude(signal) -> float:
    """Half the peak-to-peak of ``signal``."""
    values = np.asarray(signal, dtype=float)
    if values.size == 0:
        raise ValueError('amplitude of an empty signal')
    return 0.5 * float(values.max() - values.min())


def up_crossing_times(signal, dt: float, hysteresis_fraction: float = 0.1) -> np.ndarray:
    """Times (s, from the first sample) at which ``signal`` rises through its mid-level.

    The mid-level is (max + min)/2; a crossing counts only after the signal went below
    mid - hysteresis_fraction * amplitude, which rejects ripple. Linear interpolation
    between samples.
    """
    values = np.asarray(signal, dtype=float)
    if values.size < 3:
        return np.zeros(0)
    half_range = amplitude(values)
    if half_range == 0.0:
        return np.zeros(0)
    centred = values - 0.5 * (values.max() + values.min())
    band = hysteresis_fraction * half_range
    times = []
    armed = centred[0] < -band
    for k in range(1, centred.size):
        current = centred[k]
        if current < -band:
            armed = True
        elif armed and current >= 0.0 > centred[k - 1]:
            previous = centred[k - 1]
            times.append(dt * (k - current / (current - previous)))
            armed = False
    return np.asarray(times)


def frequency_hz(signal, dt: float, min_amplitude: float = MIN_AMPLITUDE) -> float:
    """Mean oscillation frequency (Hz) from the mid-level up-crossings; 0.0 if fewer than
    two crossings or the half peak-to-peak is below ``min_amplitude``."""
    if amplitude(signal) < min_amplitude:
        return 0.0
    crossings = up_crossing_times(signal, dt)
    if crossings.size < 2:
        return 0.0
    return (crossings.size - 1) / float(crossings[-1] - crossings[0])


def is_oscillating(signal, dt: float, min_amplitude: float = MIN_AMPLITUDE,
                   max_decay: float = 0.2) -> bool:
    """True if ``signal`` (a settled segment) shows a sustained rhythm.

    Sustained: at least two up-crossings, the half peak-to-peak of its second half is at
    least ``min_amplitude`` and has decayed by no more than ``max_decay`` relative to the
    first half.
    """
    values = np.asarray(signal, dtype=float)
    half = values.size // 2
    if half < 2:
        return False
    early = amplitude(values[:half])
    late = amplitude(values[half:])
    if late < min_amplitude or late < (1.0 - max_decay) * early:
        return False
    return frequency_hz(values, dt, min_amplitude) > 0.0


def phase_lag_deg(reference, other, dt: float, frequency: float | None = None) -> float:
    """Phase lag of ``other`` behind ``reference`` in degrees, in (-180, 180].

    Uses the phase of each signal's component at the oscillation frequency (of
    ``reference`` unless given), over the longest whole number of periods at the end of
    the trace: robust to non-sinusoidal shapes such as a neuron's half-wave output.
    Positive: ``other`` reaches the same phase later. Raises ValueError if there is no
    rhythm or less than one period of data.
    """
    a = np.asarray(reference, dtype=float)
    b = np.asarray(other, dtype=float)
    if a.shape != b.shape:
        raise ValueError(f'signals differ in shape: {a.shape} vs {b.shape}')
    f = frequency_hz(a, dt) if frequency is None else float(frequency)
    if not f > 0.0:
        raise ValueError('phase lag needs an oscillating reference (frequency 0)')
    periods = math.floor(a.size * dt * f)
    samples = min(a.size, int(round(periods / f / dt)))
    if periods < 1 or samples < 2:
        raise ValueError(f'less than one period ({1.0 / f:.4g} s) of data')
    a = a[-samples:]
    b = b[-samples:]
    t = dt * np.arange(samples)
    basis = np.exp(-2j * np.pi * f * t)
    phase_a = np.angle(np.dot(a - a.mean(), basis))
    phase_b = np.angle(np.dot(b - b.mean(), basis))
    lag = math.degrees(phase_a - phase_b)
    lag = (lag + 180.0) % 360.0 - 180.0
    return 180.0 if lag == -180.0 else lag


@dataclass
class OscillationSummary:
    """Rhythm of a set of named outputs over their settled part.

    ``frequency_hz``, ``amplitude`` and ``oscillating`` describe the reference output (the
    first); ``amplitudes`` every output; ``phase_lags_deg`` maps "ref->name" to the lag of
    each other output behind the reference (empty when not oscillating).
    """

    oscillating: bool
    frequency_hz: float
    amplitude: float
    amplitudes: dict[str, float] = field(default_factory=dict)
    phase_lags_deg: dict[str, float] = field(default_factory=dict)


def summarize(outputs: Mapping[str, Sequence[float]], dt: float,
              settle_fraction: float = 0.5, phase_signals: Mapping | None = None,
              min_amplitude: float = MIN_AMPLITUDE) -> OscillationSummary:
    """Analyse the last ``1 - settle_fraction`` of each output (default: second half).

    ``outputs`` maps names to equally long traces; the first is the reference. Phase lags
    are taken between ``phase_signals`` (default: the outputs themselves) at the reference
    frequency.
    """
    if not 0.0 <= settle_fraction < 1.0:
        raise ValueError(f'settle_fraction={settle_fraction} must be in [0, 1)')
    names = list(outputs)
    if not names:
        raise ValueError('no outputs to analyse')
    traces = {name: np.asarray(outputs[name], dtype=float) for name in names}
    start = int(settle_fraction * traces[names[0]].size)
    settled = {name: trace[start:] for name, trace in traces.items()}
    reference = settled[names[0]]
    oscillating = is_oscillating(reference, dt, min_amplitude)
    frequency = frequency_hz(reference, dt, min_amplitude) if oscillating else 0.0
    summary = OscillationSummary(oscillating, frequency, amplitude(reference),
                                 {name: amplitude(trace) for name, trace in settled.items()})
    if oscillating:
        signals = settled if phase_signals is None else {
            name: np.asarray(trace, dtype=float)[start:] for name, trace in phase_signals.items()}
        signal_names = list(signals)
        ref_name = signal_names[0]
        for name in signal_names[1:]:
            summary.phase_lags_deg[f'{ref_name}->{name}'] = phase_lag_deg(
                signals[ref_name], signals[name], dt, frequency)
    return summary


def run_isolated(cpg, duration: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Step a CPG (Matsuoka or Van der Pol) from reset with no feedback (both legs out of
    stance, joints at rest); return times (n+1,) and targets (n+1, 4), t = 0 first."""
    if not (math.isfinite(dt) and dt > 0.0 and math.isfinite(duration) and duration > 0.0):
        raise ValueError(f'duration={duration} and dt={dt} must be > 0 (s)')
    steps = int(round(duration / dt))
    cpg.reset()
    zeros = (0.0, 0.0, 0.0, 0.0)
    targets = np.empty((steps + 1, 4))
    targets[0] = cpg.targets
    for k in range(1, steps + 1):
        targets[k] = cpg.step(dt, zeros, zeros, False, False)
    return dt * np.arange(steps + 1), targets
