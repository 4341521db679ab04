"""Stance detection with hysteresis on the foot normal force."""

import math
import sys
from pathlib import Path

import pytest

try:
    import posture_controller  # noqa: F401
except ImportError:  # source checkout without the package installed
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from posture_controller import StanceDetector  # noqa: E402


def test_hysteresis_sequence():
    detector = StanceDetector(threshold_on_n=5.0, threshold_off_n=2.0)
    forces = [0.0, 4.0, 5.0, 5.1, 3.0, 2.0, 1.9, 4.9, 6.0]
    expected = [False, False, False, True, True, True, False, False, True]
    assert [detector.update(f) for f in forces] == expected


def test_non_finite_force_keeps_state():
    detector = StanceDetector(5.0, 2.0)
    assert detector.update(10.0)
    for bad in (math.nan, -math.inf, math.inf):
        assert detector.update(bad)
    assert not detector.update(0.0)
    for bad in (math.nan, math.inf):
        assert not detector.update(bad)


def test_initial_state_and_reset():
    assert StanceDetector(5.0, 2.0, in_stance=True).in_stance
    detector = StanceDetector(5.0, 2.0)
    assert not detector.in_stance
    detector.update(9.0)
    detector.reset()
    assert not detector.in_stance


def test_set_thresholds_keeps_state():
    detector = StanceDetector(5.0, 2.0)
    detector.update(6.0)
    detector.set_thresholds(20.0, 10.0)
    assert detector.in_stance
    assert not detector.update(9.0)
    assert (detector.threshold_on_n, detector.threshold_off_n) == (20.0, 10.0)


@pytest.mark.parametrize('on, off, pattern', [
    (2.0, 5.0, 'threshold_off_n=5.0'),
    (5.0, -1.0, 'threshold_off_n=-1.0'),
    (math.nan, 1.0, 'threshold_on_n=nan'),
    (-1.0, -2.0, 'threshold_on_n=-1.0'),
])
def test_invalid_thresholds(on, off, pattern):
    with pytest.raises(ValueError, match=pattern):
        StanceDetector(on, off)
