"""The benchmark scripts (bench/) check their options before anything runs.

A bad count, number, list item or preset is refused with one line on stderr, ``PROG: error:
...``, exit status 2 and no traceback, within seconds: no walk, node or rollout is started, so
nothing is printed on stdout (no table header, no rows of failed runs).
"""
import subprocess
import sys
import time
from pathlib import Path

import pytest
from cli_helpers import assert_one_line

ROOT = Path(__file__).resolve().parents[1]
PRESETS = 'available: default'   # the start of load_preset's list of the known presets
REFUSED_WITHIN_S = 30.0   # a refusal takes about a second; the slowest walk minutes


@pytest.mark.parametrize('name, args, fragments', [
    ('realtime_walk.py', ['--runs', '-1'], ['--runs', '-1 is out of range', '[1, 1000]']),
    ('realtime_walk.py', ['--executors', 'single,foo'],
     ['--executors', "'foo' is not one of single, events"]),
    ('realtime_walk.py', ['--control-period', '5'],
     ['--control-period', '5 is out of range', '[0.0005, 0.01] s']),
    ('realtime_walk.py', ['--duration', '-3'],
     ['--duration', '-3 is out of range', '(0, 1e+06] s']),
    ('realtime_walk.py', ['--preset', 'nope'], ['--preset nope', 'no CPG preset', PRESETS]),
    ('walking_envelope.py', ['--preset', 'nope'], ['--preset nope', 'no CPG preset', PRESETS]),
    ('walking_envelope.py', ['--latency-ms', '-1', '--quick'],
     ['--latency-ms', '-1 is out of range', '[0, 45] ms']),
    ('perf.py', ['--executors', 'foo', '--graph-only'],
     ['--executors', "'foo' is not one of single, events, composed"]),
    ('perf.py', ['--repeat', '0', '--graph-only'], ['--repeat', '0 is out of range']),
    ('soak.py', ['--sim-seconds', 'inf'],
     ['--sim-seconds', 'inf is out of range', '(0, 86400] s']),
    ('soak.py', ['--preset', 'nope'], ['--preset nope', 'no CPG preset', PRESETS]),
    ('shutdown_cycles.py', ['--modes', 'sync,foo'],
     ['--modes', "'foo' is not one of sync, realtime"]),
    ('shutdown_cycles.py', ['--limit-s', 'nan'], ['--limit-s', 'nan is out of range', '> 0 s']),
    ('walking_envelope.py', ['--json', '/proc/envelope.json'],
     ['--json /proc/envelope.json', 'cannot write in /proc']),
    ('soak.py', ['--out', '/proc/soak'], ['--out /proc/soak', 'cannot write in /proc']),
    ('shutdown_cycles.py', ['--out', '/proc/cycles', '--cycles', '1'],
     ['--out /proc/cycles', 'cannot write in /proc']),
    ('subscriber_cpu.py', ['--rounds', '0'], ['--rounds', '0 is out of range', '[1, 1000]']),
    ('subscriber_cpu.py', ['--rate-hz', 'inf'], ['--rate-hz', 'inf is out of range', '> 0 Hz']),
])
def test_a_bad_value_is_refused_before_anything_runs(name, args, fragments):
    start = time.monotonic()
    proc = subprocess.run([sys.executable, str(ROOT / 'bench' / name), *args],
                          capture_output=True, text=True, timeout=120)
    seconds = time.monotonic() - start
    assert_one_line(proc, 2, ': error: ', *fragments)
    assert proc.stdout == ''
    assert seconds < REFUSED_WITHIN_S
