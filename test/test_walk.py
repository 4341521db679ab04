"""The main job end to end: scripts/walk runs the three nodes and the recorder as processes.

- the recorded joint trajectory equals the in-process harness's (graph == harness);
- two sync runs are identical;
- the bag holds one message per tick on every topic; the report's summary agrees with
  gait_eval's;
- SIGINT mid-run leaves a finalised bag and no processes;
- each node starts alone through scripts/run and appears on the graph.
"""
import json
import re
import signal
import subprocess
import time

import numpy as np
import pytest
from ros_helpers import spin_until

from biped_sim.terrain import TerrainSpec
from gait_tools.bag import GRAPH_TOPICS, bag_summary
from gait_tools.gait_eval import DEFAULT_PRESET
from gait_tools.harness import ClosedLoop, load_preset
from gait_tools.series import read_walk

GRAPH_SECONDS = 10.0


def walk(ros_env, out, *args, timeout=600):
    return subprocess.run(['scripts/walk', '--out', str(out), *args], env=ros_env,
                          capture_output=True, text=True, timeout=timeout)


def unique_positions(series):
    _, first = np.unique(series.joints_t, return_index=True)
    first = np.sort(first)
    return series.joints_t[first], series.position[first]


@pytest.fixture(scope='module')
def graph_run(tmp_path_factory):
    import os
    out = tmp_path_factory.mktemp('walk') / 'run'
    env = dict(os.environ)
    result = walk(env, out, '--duration', str(GRAPH_SECONDS))
    assert result.returncode == 0, result.stderr[-3000:]
    return out, result


def test_graph_trajectory_equals_the_harness(graph_run):
    out, _ = graph_run
    t, graph = unique_positions(read_walk(out / 'bag'))
    harness = ClosedLoop(load_preset(DEFAULT_PRESET), TerrainSpec()).run(GRAPH_SECONDS,
                                                                          record=True)
    trace = harness['trace']
    n = len(trace['time_ns'])           # the harness stops at a fall; the graph goes on
    assert n > 100
    assert np.array_equal(np.round(t[:n] * 1e9).astype(np.int64), trace['time_ns'])
    difference = np.abs(graph[:n] - trace['positions']).max()
    assert difference < 1e-6, f'max joint position difference {difference} rad'


def test_bag_has_one_message_per_tick_and_the_report_matches_gait_eval(graph_run):
    out, _ = graph_run
    summary = bag_summary(out / 'bag')
    ticks = int(round(GRAPH_SECONDS / 0.001)) + 1
    assert set(summary['topics']) == set(GRAPH_TOPICS)
    for topic, info in summary['topics'].items():
        assert info['type'] == GRAPH_TOPICS[topic]
        assert info['count'] >= ticks, (topic, info)
    for name in ('index.html', 'summary.json', 'neural_activity.png', 'torques.png',
                 'joint_angles.png', 'hip_phase_portraits.png', 'body_velocity.png',
                 'cpg_frequency.png', 'stick_diagram.png'):
        assert (out / 'report' / name).stat().st_size > 0, name
    report = json.loads((out / 'report' / 'summary.json').read_text())
    harness = ClosedLoop(load_preset(DEFAULT_PRESET), TerrainSpec()).run(GRAPH_SECONDS)
    assert list(report) == list(harness)
    for key in ('fell', 'fall_time_s', 'steps', 'stride_cv', 'segments'):
        assert report[key] == harness[key], key
    for key in ('sim_time_s', 'distance_m', 'mean_speed_mps', 'step_frequency_hz',
                'cpg_frequency_hz'):
        assert report[key] == pytest.approx(harness[key], abs=1e-6), key


def test_two_sync_runs_are_identical(graph_run, tmp_path, ros_env):
    out, _ = graph_run
    again = walk(ros_env, tmp_path / 'again', '--duration', '2', '--no-report')
    assert again.returncode == 0, again.stderr[-3000:]
    t1, first = unique_positions(read_walk(out / 'bag'))
    t2, second = unique_positions(read_walk(tmp_path / 'again' / 'bag'))
    n = len(t2)
    assert np.array_equal(t1[:n], t2) and np.array_equal(first[:n], second)


def node_processes(marker):
    found = subprocess.run(['pgrep', '-f', marker], capture_output=True, text=True)
    return found.stdout.split()


def test_sigint_leaves_a_finalised_bag_and_no_processes(tmp_path, ros_env):
    out = tmp_path / 'interrupted'
    proc = subprocess.Popen(['scripts/walk', '--out', str(out), '--duration', '600',
                             '--no-report'], env=ros_env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    log = out / 'logs' / 'biped_sim_node.log'
    while time.monotonic() < deadline:
        if log.exists() and 'progress:' in log.read_text():
            break
        time.sleep(0.2)
    else:
        proc.kill()
        pytest.fail('the walk never made progress')
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert node_processes(str(out)) == []
    summary = bag_summary(out / 'bag')
    assert summary['topics']['/joint_states']['count'] > 1000


@pytest.mark.parametrize('package, executable, node_name', [
    ('biped_sim', 'biped_sim_node', 'biped_sim_node'),
    ('cpg_generator', 'cpg_node', 'cpg_node'),
    ('posture_controller', 'posture_controller_node', 'posture_controller_node'),
])
def test_each_node_starts_alone_and_appears_on_the_graph(spawn, ros_node, package,
                                                         executable, node_name):
    proc = spawn(['scripts/run', package, executable])
    assert spin_until(ros_node, lambda: node_name in ros_node.get_node_names(), 30), \
        f'{node_name} not on the graph'
    assert proc.poll() is None


def test_no_bag_runs_the_three_nodes_alone_and_reports_the_real_time_factor(tmp_path,
                                                                            ros_env):
    out = tmp_path / 'graph_only'
    result = walk(ros_env, out, '--duration', '1', '--no-bag')
    assert result.returncode == 0, result.stderr[-3000:]
    assert not (out / 'bag').exists() and not (out / 'report').exists()
    assert sorted(p.name for p in (out / 'logs').iterdir()) == [
        'biped_sim_node.log', 'cpg_node.log', 'posture_controller_node.log']
    assert re.search(r'1\.000 s of sim time in [0-9.]+ s of wall time since stepping began '
                     r'\(real-time factor [0-9.]+\)', result.stderr), result.stderr[-3000:]
    assert node_processes(str(out)) == []
