"""gait_tools.metrics against synthetic signals whose answers are known in closed form."""
import math

import numpy as np
import pytest

from biped_sim.terrain import SLOPE_START_M, Terrain, TerrainSpec
from gait_tools import metrics
from gait_tools.harness import segment_boundaries

DT = 0.001   # the control period: the harness and the bag sample every signal at 1 ms


def sampled(duration_s, dt=DT):
    return np.arange(int(round(duration_s / dt)) + 1) * dt


# --------------------------------------------------------------------------- oscillation_frequency

@pytest.mark.parametrize('frequency_hz', [0.5, 1.94, 2.16, 4.31])
def test_oscillation_frequency_of_a_sinusoid(frequency_hz):
    t = sampled(10.0)
    signal = 0.3 * np.sin(2 * math.pi * frequency_hz * t + 0.4)
    # Every up-crossing is detected at the first sample past the same phase, so the estimate
    # is exact but for the 1 ms sampling of the first and the last crossing: an error below
    # DT on the whole periods between them (at least floor(10 f) - 2 of them); twice that
    # allows for the rounding of the sample times.
    span = (math.floor(10.0 * frequency_hz) - 2) / frequency_hz
    assert metrics.oscillation_frequency(t, signal) == pytest.approx(
        frequency_hz, rel=2 * DT / span)


def test_oscillation_frequency_ignores_offset_waveform_and_noise():
    t = sampled(10.0)
    phase = (2.0 * t) % 1.0                        # 2 Hz
    square = np.where(phase < 0.3, 1.0, -0.5) - 0.19    # asymmetric, off centre
    saw = 0.2 * phase + 0.31
    noise = np.random.default_rng(1).normal(0.0, 0.01, t.size)
    sine = 0.2 * np.sin(2 * math.pi * 2.0 * t) + 0.5 + noise   # noise of a tenth of it
    # the noise-free waveforms to the sampling (as above, >= 18 periods in 9 s); the noise (sd
    # 0.01 against a slope of 2.4 /s at the crossing level) moves a crossing by about 4 ms
    for name, signal, rel in (('square', square, 2 * DT / 9.0), ('saw', saw, 2 * DT / 9.0),
                              ('noisy sine', sine, 2 * 0.004 / 9.0)):
        assert metrics.oscillation_frequency(t, signal) == pytest.approx(2.0, rel=rel), name


def test_a_settled_or_too_short_signal_has_no_frequency():
    t = sampled(10.0)
    small = 0.004 * np.sin(2 * math.pi * 2.0 * t)  # below min_amplitude (0.01 rad)
    assert metrics.oscillation_frequency(t, small) == 0.0
    assert metrics.oscillation_frequency(t, small, min_amplitude=0.001) == \
        pytest.approx(2.0, rel=1e-3)
    assert metrics.oscillation_frequency(t, np.full(t.size, 0.7)) == 0.0
    one_cycle = sampled(0.6)                       # one up-crossing only: no period
    assert metrics.oscillation_frequency(one_cycle, np.sin(2 * math.pi * 2.0 * one_cycle)) \
        == 0.0
    assert metrics.oscillation_frequency(t[:2], np.array([0.0, 1.0])) == 0.0


def test_a_decay_to_rest_is_not_counted_as_cycles():
    """A step to a new posture crosses the mid-range once: no oscillation."""
    t = sampled(5.0)
    assert metrics.oscillation_frequency(t, 1.0 - np.exp(-t / 0.2)) == 0.0


# ---------------------------------------------------------------------------- mean_speed, segments

def test_mean_speed_is_displacement_over_time():
    t = sampled(4.0)
    x = 0.1 * t + 0.01 * np.sin(2 * math.pi * 2.0 * t)  # sway within the stride
    assert metrics.mean_speed(t, x) == pytest.approx(0.1, abs=1e-12)  # whole periods
    assert metrics.mean_speed(t[:1], x[:1]) == 0.0


def test_segment_metrics_of_a_trunk_with_known_speeds():
    """Level at 0.1 m/s to x = 0.2, down at 0.06 m/s to x = 1.2, up at 0.04 m/s; the hip
    target at 2.1 Hz on the way down and 1.9 Hz on the way up (phase continuous)."""
    down_end, speeds = 1.2, (0.1, 0.06, 0.04)
    t_down = SLOPE_START_M / speeds[0]                   # 2 s
    t_up = t_down + (down_end - SLOPE_START_M) / speeds[1]   # 18.667 s
    t = sampled(40.0)
    x = np.where(t < t_down, speeds[0] * t,
                 np.where(t < t_up, SLOPE_START_M + speeds[1] * (t - t_down),
                          down_end + speeds[2] * (t - t_up)))
    frequency = np.where(t < t_up, 2.1, 1.9)
    hip = 0.3 * np.sin(2 * math.pi * np.concatenate([[0.0], np.cumsum(frequency[:-1]) * DT]))
    boundaries = [('down', SLOPE_START_M, down_end), ('up', down_end, math.inf),
                  ('beyond', 10.0, math.inf)]
    down, up, beyond = metrics.segment_metrics(t, x, hip, boundaries)
    assert down['name'] == 'down' and up['name'] == 'up'
    # x is linear inside each segment: the speed is exact up to float rounding
    assert down['mean_speed_mps'] == pytest.approx(speeds[1], rel=1e-9)
    assert up['mean_speed_mps'] == pytest.approx(speeds[2], rel=1e-9)
    # the time inside, to the 1 ms sampling
    assert down['duration_s'] == pytest.approx(t_up - t_down, abs=2 * DT)
    assert up['duration_s'] == pytest.approx(40.0 - t_up, abs=2 * DT)
    # 2 * DT over the whole periods inside each segment, as for the sinusoid above
    assert down['cpg_frequency_hz'] == pytest.approx(2.1, rel=2 * DT / 15.0)
    assert up['cpg_frequency_hz'] == pytest.approx(1.9, rel=2 * DT / 19.0)
    # a segment the trunk never reached has no figures
    assert beyond == {'name': 'beyond', 'cpg_frequency_hz': None, 'mean_speed_mps': None,
                      'duration_s': 0.0}


def test_a_sample_on_a_boundary_belongs_to_the_segment_it_starts():
    t = np.arange(7) * 1.0
    x = np.array([0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0])
    first, second = metrics.segment_metrics(t, x, np.zeros(7), [('a', 0.0, 1.5),
                                                                 ('b', 1.5, math.inf)])
    assert first['duration_s'] == 2.0 and second['duration_s'] == 3.0   # x = 1.5 is in b
    assert first['cpg_frequency_hz'] == 0.0                             # flat hip: 0, not None


def test_segment_boundaries_follow_the_terrain():
    """'down' is where the ground falls, 'up' where it rises: the turn is the V's bottom."""
    for transition in (0.6, 1.0, 2.0):
        spec = TerrainSpec(kind='slope_down_up', slope_deg=10.0, transition_m=transition)
        (down, start, turn), (up, turn_again, end) = segment_boundaries(spec)
        assert (down, up, turn_again, end) == ('down', 'up', turn, math.inf)
        height = Terrain(spec).height_normal
        assert height(start - 0.01, 0.0)[0] == pytest.approx(0.0)    # level before
        lowest = min(np.linspace(0.0, turn + 3.0, 3001), key=lambda x: height(x, 0.0)[0])
        assert lowest == pytest.approx(turn, abs=1e-3)
        assert height(turn, 0.0)[0] == pytest.approx(-transition * math.tan(math.radians(10)))
        assert height(start + 0.01, 0.0)[0] < 0.0
    assert segment_boundaries(TerrainSpec()) is None


# ----------------------------------------------------------------------------------------- strides

def touchdowns_with_strides(left, right, transient=(1.0, 1.25, 1.0)):
    """Alternating touchdowns L R L R ... with the given stride periods after the start-up.

    Touchdown k is the k-th of the run. A stride counts when it starts at touchdown 3 or
    later: left strides from the third left touchdown (number 4) on, right ones from the
    second right touchdown (number 3) on. The `transient` strides (left 0, right 0, left 1)
    are the start-up ones that must be left out.
    """
    left_times = np.cumsum([0.0, transient[0], transient[2], *left])
    right_times = np.cumsum([0.5, transient[1], *right])
    events = sorted([(float(t), 0) for t in left_times] + [(float(t), 1) for t in right_times])
    feet = [foot for _, foot in events]
    assert feet == [0, 1] * (len(feet) // 2) + [0] * (len(feet) % 2)   # alternating
    return events


def test_stride_cv_of_a_known_stride_series():
    # strides alternate 0.45 and 0.55 s on either foot: mean 0.5, standard deviation 0.05
    a, b = 0.45, 0.55
    events = touchdowns_with_strides([a, b] * 5, [b, a] * 5)
    assert sorted(metrics.stride_periods(events)) == pytest.approx(sorted([a, b] * 10))
    assert metrics.stride_cv(events) == pytest.approx((b - a) / (a + b), rel=1e-9)  # 0.1
    # the start-up strides (1, 1.25 and 1 s) are left out: counted, they would give CV 0.38
    steady = touchdowns_with_strides([0.5] * 6, [0.5] * 6)
    assert metrics.stride_cv(steady) == pytest.approx(0.0, abs=1e-12)


def test_stride_cv_needs_five_strides_after_the_start_up():
    assert metrics.stride_cv(touchdowns_with_strides([0.5, 0.5], [0.5, 0.5, 0.5])) is not None
    assert metrics.stride_cv(touchdowns_with_strides([0.5, 0.5], [0.5, 0.5])) is None


def test_step_frequency_after_the_start_up():
    # three start-up steps at 1 s, then a step every 0.25 s: 4 Hz
    times = [0.0, 1.0, 2.0] + [2.0 + 0.25 * k for k in range(1, 21)]
    events = [(t, k % 2) for k, t in enumerate(times)]
    assert metrics.step_frequency(events) == pytest.approx(4.0)
    assert metrics.step_frequency(events[:4]) == 0.0    # one step after the start-up


def test_summary_speed_is_distance_over_sim_time():
    t = sampled(2.0)
    result = metrics.summary(fell=False, fall_time_s=None, sim_time_s=2.0, distance_m=0.2,
                             touchdowns=[], times=t, hip_target=np.zeros(t.size),
                             segments=None, wall_time_s=0.5)
    assert result['mean_speed_mps'] == pytest.approx(0.1)
    assert result['real_time_factor'] == pytest.approx(4.0)
    assert result['stride_cv'] is None and result['steps'] == 0


def test_summary_rows_round_each_figure_to_what_it_means_with_its_unit():
    summary = {'fell': False, 'fall_time_s': None, 'sim_time_s': 30.0,
               'distance_m': 3.1492400859, 'mean_speed_mps': 0.10497466953017112, 'steps': 129,
               'step_frequency_hz': 4.3081234, 'cpg_frequency_hz': 2.1540117,
               'stride_cv': 0.0016122361142443462,
               'segments': [{'name': 'down', 'cpg_frequency_hz': 1.9634, 'mean_speed_mps': 0.0454},
                            {'name': 'up', 'cpg_frequency_hz': None, 'mean_speed_mps': None}],
               'wall_time_s': None, 'real_time_factor': None}
    rows = dict(metrics.summary_rows(summary))
    assert rows['mean speed'] == '0.105 m/s' and rows['stride CV'] == '0.002'
    assert rows['distance'] == '3.149 m' and rows['steps'] == '129 (4.31 Hz)'
    assert rows['CPG frequency'] == '2.15 Hz' and rows['fell'] == 'no'
    assert rows['  down'] == 'CPG 1.96 Hz, speed 0.045 m/s'
    assert rows['  up'] == 'CPG n/a, speed n/a'
    assert 'wall time' not in rows      # a bag's summary has none
    fallen = dict(metrics.summary_rows({**summary, 'fell': True, 'fall_time_s': 12.3456}))
    assert fallen['fell'] == 'yes, at 12.35 s'
