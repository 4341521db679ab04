"""GaitMonitor: touchdowns with force hysteresis and a minimum airborne time, travel, falls."""
import pytest

from biped_sim.gait_monitor import (
    MIN_AIRBORNE_S, STANCE_DOUBLE, STANCE_NONE, STANCE_RIGHT, GaitMonitor,
)

MS = 1_000_000  # ns


def feed(monitor, forces, start_ms=1, right=20.0):
    """One update per millisecond with the left force from `forces`, the right foot loaded."""
    for k, force in enumerate(forces):
        monitor.update((start_ms + k) * MS, force, right, 0.0)


def test_a_swing_counts_one_touchdown():
    monitor = GaitMonitor()
    airborne = int(MIN_AIRBORNE_S * 1000) + 100
    feed(monitor, [20.0] * 10 + [0.0] * airborne + [20.0] * 10)
    assert [foot for _, foot in monitor.touchdowns] == [0]
    assert monitor.touchdowns[0][0] == (1 + 10 + airborne) * MS


def test_a_bounce_shorter_than_the_airborne_time_is_not_a_step():
    monitor = GaitMonitor()
    airborne = int(MIN_AIRBORNE_S * 1000) + 100
    # swing, land, bounce off for 5 ms, land again: one touchdown, not two
    feed(monitor, [20.0] * 10 + [0.0] * airborne + [20.0] * 3 + [0.0] * 5 + [20.0] * 10)
    assert len(monitor.touchdowns) == 1
    assert monitor.stance == STANCE_DOUBLE


def test_force_between_the_thresholds_keeps_the_state():
    monitor = GaitMonitor(min_airborne_s=0.0)
    feed(monitor, [3.0] * 5)          # between lift-off (2 N) and touchdown (5 N): still loaded
    assert monitor.stance == STANCE_DOUBLE and monitor.touchdowns == []
    feed(monitor, [1.0, 3.0, 4.9], start_ms=10)   # unloaded, not yet reloaded
    assert monitor.stance == STANCE_RIGHT and monitor.touchdowns == []
    feed(monitor, [5.1], start_ms=20)
    assert len(monitor.touchdowns) == 1


def test_a_foot_unloaded_at_reset_counts_its_first_landing():
    monitor = GaitMonitor()
    monitor.reset(0.0, 0, left_loaded=False, right_loaded=False)
    assert monitor.stance == STANCE_NONE
    monitor.update(1 * MS, 20.0, 0.0, 0.0)
    assert monitor.touchdowns == [(1 * MS, 0)]


def test_distance_speed_and_fall_are_recorded():
    monitor = GaitMonitor()
    monitor.reset(0.5, 0)
    monitor.update(2_000 * MS, 20.0, 20.0, 0.7)
    assert monitor.distance == pytest.approx(0.2)
    assert monitor.speed == pytest.approx(0.1)
    monitor.update(2_001 * MS, 0.0, 0.0, 0.7, fallen=True, fall_reason='tilt')
    monitor.update(2_002 * MS, 0.0, 0.0, 0.7, fallen=True, fall_reason='later')
    assert (monitor.fallen, monitor.fall_reason, monitor.fall_time_ns) == (
        True, 'tilt', 2_001 * MS)


@pytest.mark.parametrize('kwargs', [{'stance_threshold_on': 1.0, 'stance_threshold_off': 2.0},
                                    {'min_airborne_s': -0.1}, {'min_airborne_s': 2.0}])
def test_bad_settings_are_refused(kwargs):
    with pytest.raises(ValueError):
        GaitMonitor(**kwargs)
