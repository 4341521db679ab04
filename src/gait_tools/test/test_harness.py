"""The in-process harness (gait_eval): its JSON contract, fall detection, pushes."""
import json
import subprocess
import sys

import pytest

from biped_sim.terrain import TerrainSpec
from gait_tools.harness import ClosedLoop, Push, load_preset
from gait_tools import metrics

KEYS = ['fell', 'fall_time_s', 'sim_time_s', 'distance_m', 'mean_speed_mps', 'steps',
        'step_frequency_hz', 'cpg_frequency_hz', 'stride_cv', 'segments', 'wall_time_s',
        'real_time_factor']

LIMP = {'cpg_node': {}, 'posture_controller_node': {
    name: 0.0 for name in ('hip_kp', 'hip_kd', 'knee_kp', 'knee_kd', 'ankle_kp', 'ankle_kd',
                           'ankle_trunk_kp', 'ankle_trunk_kd', 'hip_roll_kp', 'hip_roll_kd',
                           'ankle_roll_kp', 'ankle_roll_kd', 'limit_stiffness',
                           'safe_damping')}}


def test_gait_eval_json_has_the_documented_keys():
    out = subprocess.run([sys.executable, '-m', 'gait_tools.gait_eval', '--preset', 'thesis',
                          '--duration', '1', '--json'], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    result = json.loads(out.stdout)
    assert list(result) == KEYS
    assert result['sim_time_s'] == pytest.approx(1.0)
    assert result['real_time_factor'] > 0


def test_zero_torque_robot_falls_and_the_metrics_say_so():
    result = ClosedLoop(LIMP, TerrainSpec()).run(5.0)
    assert result['fell'] is True
    assert 0.0 < result['fall_time_s'] < 5.0
    assert result['sim_time_s'] == pytest.approx(result['fall_time_s'])


def test_thesis_preset_stands_still_on_level_ground():
    """Table 5.2 verbatim does not oscillate (eq. 4.21 fails): the robot stands, no steps."""
    result = ClosedLoop(load_preset('thesis'), TerrainSpec()).run(3.0)
    assert result['fell'] is False
    assert result['steps'] == 0
    assert abs(result['distance_m']) < 0.01


def test_a_hard_push_knocks_the_standing_robot_over():
    preset = load_preset('thesis')
    calm = ClosedLoop(preset, TerrainSpec()).run(2.0)
    pushed = ClosedLoop(preset, TerrainSpec()).run(2.0, push=Push(0.5, 3.0, 'forward'))
    assert not calm['fell'] and pushed['fell']


def test_slope_down_up_reports_two_segments():
    result = ClosedLoop(load_preset('thesis'), TerrainSpec(
        kind='slope_down_up', slope_deg=10, transition_m=1.0)).run(1.0)
    assert [s['name'] for s in result['segments']] == ['down', 'up']


def test_bad_push_is_rejected():
    with pytest.raises(ValueError, match='direction'):
        Push(1.0, 1.0, 'up')


def test_stride_metrics():
    # left at 0, 1, 2, ... right at 0.5, 1.5, ...: strides of exactly 1 s
    touchdowns = sorted([(float(k), 0) for k in range(10)] + [(k + 0.5, 1) for k in range(10)])
    assert metrics.stride_cv(touchdowns) == pytest.approx(0.0)
    assert metrics.step_frequency(touchdowns) == pytest.approx(2.0)
    assert metrics.stride_cv(touchdowns[:6]) is None
    jitter = [(t + (0.1 if i % 4 == 0 else 0.0), f) for i, (t, f) in enumerate(touchdowns)]
    assert metrics.stride_cv(jitter) > 0.01
