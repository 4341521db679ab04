"""Trace analysis helpers on signals with known answers."""

import numpy as np
import pytest

from cpg_generator.analysis import (
    amplitude,
    frequency_hz,
    is_oscillating,
    phase_lag_deg,
    summarize,
    up_crossing_times,
)

DT = 0.001
T = np.arange(0.0, 10.0, DT)


def test_frequency_amplitude_of_a_biased_sinusoid():
    signal = 0.7 + 0.3 * np.sin(2 * np.pi * 1.3 * T)
    assert frequency_hz(signal, DT) == pytest.approx(1.3, rel=1e-3)
    assert amplitude(signal) == pytest.approx(0.3, rel=1e-4)
    assert is_oscillating(signal, DT)


def test_ripple_is_not_counted_twice():
    signal = np.sin(2 * np.pi * 0.5 * T) + 0.05 * np.sin(2 * np.pi * 20.0 * T)
    assert frequency_hz(signal, DT) == pytest.approx(0.5, rel=1e-2)
    # rising through the mid-level at t = 2, 4, 6, 8 s (t = 0 is the start, not a crossing)
    np.testing.assert_allclose(up_crossing_times(signal, DT), [2.0, 4.0, 6.0, 8.0], atol=0.01)


@pytest.mark.parametrize('lag', [0.0, 30.0, 90.0, -120.0, 179.0])
def test_phase_lag_sign_and_value(lag):
    f = 0.8
    reference = np.sin(2 * np.pi * f * T)
    other = np.sin(2 * np.pi * f * T - np.radians(lag))  # later by lag
    assert phase_lag_deg(reference, other, DT) == pytest.approx(lag, abs=0.5)


def test_phase_lag_of_half_wave_pulses():
    f = 1.0
    y1 = np.maximum(0.0, np.sin(2 * np.pi * f * T))
    y2 = np.maximum(0.0, -np.sin(2 * np.pi * f * T))
    assert abs(phase_lag_deg(y1, y2, DT)) == pytest.approx(180.0, abs=0.5)


def test_no_rhythm_gives_zero_not_nan():
    flat = np.full(T.size, 2.0)
    decaying = np.exp(-T) * np.sin(2 * np.pi * 2.0 * T)
    assert frequency_hz(flat, DT) == 0.0
    assert not is_oscillating(flat, DT)
    assert not is_oscillating(decaying, DT)
    with pytest.raises(ValueError, match='oscillating reference'):
        phase_lag_deg(flat, flat, DT)
    summary = summarize({'a': flat, 'b': decaying}, DT)
    assert summary.oscillating is False and summary.frequency_hz == 0.0
    assert summary.phase_lags_deg == {}


def test_summarize_reports_every_output():
    a = np.sin(2 * np.pi * T)
    b = 2.0 * np.sin(2 * np.pi * T - np.pi / 2)
    summary = summarize({'a': a, 'b': b}, DT)
    assert summary.oscillating and summary.frequency_hz == pytest.approx(1.0, rel=1e-3)
    assert summary.amplitudes['b'] == pytest.approx(2.0, rel=1e-4)
    assert summary.phase_lags_deg['a->b'] == pytest.approx(90.0, abs=0.5)
