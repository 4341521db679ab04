"""FrequencyTracker: the online rhythm estimate both CPGs report."""
import math

import pytest

from cpg_generator.frequency_tracker import FrequencyTracker


def feed(tracker, signal, duration, dt=0.001, start=0.0):
    t = start
    for _ in range(int(round(duration / dt))):
        t += dt
        tracker.update(t, dt, signal(t))
    return t


def test_a_biased_sine_is_measured_and_a_stopped_one_is_lost():
    tracker = FrequencyTracker(0.5)
    t = feed(tracker, lambda t: 0.5 + 0.2 * math.sin(2 * math.pi * 2.0 * t), 10.0)
    assert tracker.frequency_hz == pytest.approx(2.0, rel=1e-3)
    feed(tracker, lambda t: 0.5, 1.5, start=t)   # more than two periods without a crossing
    assert tracker.frequency_hz == 0.0


def test_ripple_below_the_hysteresis_is_not_a_crossing_and_reset_forgets():
    tracker = FrequencyTracker()
    feed(tracker, lambda t: 1e-4 * math.sin(2 * math.pi * 5.0 * t), 5.0)
    assert tracker.frequency_hz == 0.0
    feed(tracker, lambda t: math.sin(2 * math.pi * 1.0 * t), 5.0)
    assert tracker.frequency_hz == pytest.approx(1.0, rel=1e-3)
    tracker.reset(0.0)
    assert tracker.frequency_hz == 0.0
