"""The default's speed command in the in-process closed loop: held speeds, a stop to standing
and a restart (issue targets: within 20 % of the command or 0.02 m/s; standing within 3 s of
the command to stop, moving < 0.01 m/s on both feet; the first touchdown within 1.5 s of a
restart). The graph computes the same run (test/test_walk.py checks it tick by tick)."""
import numpy as np
import pytest

from biped_sim.terrain import TerrainSpec
from cpg_generator.speed import table_from_values
from gait_tools.harness import ClosedLoop, load_preset, with_speed
from node_support.stance import STANCE_THRESHOLD_ON_N

SCHEDULE = '0:0.25,4:0,10:0.15'


def _tolerance(commanded):
    return max(0.2 * commanded, 0.02)


@pytest.fixture(scope='module')
def stop_and_restart():
    preset = with_speed(load_preset('default'), schedule=SCHEDULE)
    return ClosedLoop(preset, TerrainSpec()).run(15.0, record=True)


def test_the_default_has_a_table_from_standing_to_the_top_speed():
    table = table_from_values(load_preset('default')['cpg_node'], 'matsuoka')
    assert table.speeds[0] == 0.0 and table.max_speed >= 0.25


def test_it_stops_to_standing_and_starts_again(stop_and_restart):
    result = stop_and_restart
    assert not result['fell'], result['fall_time_s']
    walk, stand, restart = result['command_segments']
    assert [s['commanded_mps'] for s in result['command_segments']] == [0.25, 0.0, 0.15]
    for segment in (walk, restart):
        assert abs(segment['mean_speed_mps'] - segment['commanded_mps']) <= \
            _tolerance(segment['commanded_mps']), segment
    trace = result['trace']
    t = trace['time_ns'] / 1e9
    x = trace['trunk'][:, 0]
    # standing within 3 s of the command: both feet down and the trunk still from 7 s to 10 s
    still = (t >= 7.0) & (t < 10.0)
    assert (trace['left_force'][still] > STANCE_THRESHOLD_ON_N).all()
    assert (trace['right_force'][still] > STANCE_THRESHOLD_ON_N).all()
    speed = (x[still][-1] - x[still][0]) / (t[still][-1] - t[still][0])
    assert abs(speed) < 0.01, speed
    assert abs(stand['mean_speed_mps']) < 0.01
    # the targets hold the standing pose: no swing left once the ramp is down (0.25 s)
    held = (t >= 5.5) & (t < 10.0)
    assert np.ptp(trace['targets'][held], axis=0).max() < 1e-9
    # the restart: the first touchdown within 1.5 s of the command
    after = [time for time, _ in result['touchdowns'] if time > 10.0]
    assert after and after[0] <= 11.5, after[:3]
