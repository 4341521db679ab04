"""The one stance rule (node_support.stance): hysteresis on the foot normal force."""

import math

import pytest

from node_support.stance import (STANCE_SPECS, STANCE_THRESHOLD_OFF_N, STANCE_THRESHOLD_ON_N,
                                 FeetStance, StanceDetector)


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
    (2.0, 5.0, r'stance_threshold_off=5.0 out of range \[0.0, stance_threshold_on=2.0\]'),
    (5.0, -1.0, 'stance_threshold_off=-1.0'),
    (math.nan, 1.0, 'stance_threshold_on=nan'),
    (-1.0, -2.0, r'stance_threshold_on=-1.0 out of range \[0.0, 1000.0\] \(N\)'),
])
def test_invalid_thresholds(on, off, pattern):
    with pytest.raises(ValueError, match=pattern):
        StanceDetector(on, off)
    with pytest.raises(ValueError, match=pattern):
        FeetStance().set_thresholds(on, off)


def test_feet_decide_independently_with_the_same_rule():
    feet = FeetStance()
    assert feet.update(10.0, 0.0) == (True, False)
    assert feet.update(3.0, 4.0) == (True, False)     # left holds, right not yet on
    assert feet.update(1.0, 6.0) == (False, True)
    assert feet.state == (False, True)
    feet.reset(in_stance=True)
    assert feet.state == (True, True)


def test_specs_carry_the_defaults():
    assert [(s.name, s.default, s.unit) for s in STANCE_SPECS] == [
        ('stance_threshold_on', STANCE_THRESHOLD_ON_N, 'N'),
        ('stance_threshold_off', STANCE_THRESHOLD_OFF_N, 'N')]
