"""oscillator_lab's bad options and values (issue 20): one line on stderr naming the flag,
the value and what is allowed, exit status 2, no traceback; a run too long to keep in memory
is refused before anything is allocated; SIGINT ends a long run with one line and status 130."""
import os
import resource
import signal
import subprocess
import sys
import time

import pytest
from cli_helpers import assert_one_line

LAB = [sys.executable, '-m', 'cpg_generator.oscillator_lab']
MEMORY_LIMIT = 2 * 2**30   # the address space a refused run may use: far below 8 GB


def limit_memory():
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))


def run_lab(*args, timeout=60):
    return subprocess.run([*LAB, *args], capture_output=True, text=True, timeout=timeout,
                          preexec_fn=limit_memory)



@pytest.mark.parametrize('network, limit', [('cpg4', '1000'), ('two_neuron', '10000'),
                                            ('van_der_pol', '10000')])
def test_a_duration_too_long_to_keep_is_refused_up_front(network, limit):
    start = time.monotonic()
    proc = run_lab('--network', network, '--duration', '1e7')
    assert_one_line(proc, 2, 'oscillator_lab: error:', '--duration 1e+07', 'allowed',
                    f'{limit}] s', '1000000 samples')
    assert time.monotonic() - start < 30


def test_a_tiny_dt_is_refused_by_the_same_bound():
    proc = run_lab('--network', 'two_neuron', '--dt', '1e-9')
    assert_one_line(proc, 2, '--duration 200', '--dt 1e-09', 'allowed')


@pytest.mark.parametrize('args, fragments', [
    (['--network', 'bogus'], ['--network', "'bogus'"]),
    (['--network', 'two_neuron', '--duration', 'abc'], ['--duration', "'abc'"]),
    (['--network', 'two_neuron', '--duration', 'nan'], ['--duration nan', 'allowed']),
    (['--network', 'two_neuron', '--bogus'], ['--bogus']),
    ([], ['--network']),
])
def test_argparse_errors_are_one_line_exit_2(args, fragments):
    assert_one_line(run_lab(*args), 2, 'oscillator_lab: error:', *fragments)


def cpu_seconds(pid):
    fields = open(f'/proc/{pid}/stat').read().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def test_sigint_during_a_long_run_prints_one_line_and_exits_130():
    # 1e6 samples of two_neuron: about half a minute here
    proc = subprocess.Popen([*LAB, '--network', 'two_neuron', '--duration', '10000'],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 60
        while cpu_seconds(proc.pid) < 1.5:   # past the imports (about 0.3 s): simulating
            assert proc.poll() is None and time.monotonic() < deadline, 'not running'
            time.sleep(0.05)
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert 'Traceback' not in err, err
    assert err.strip().splitlines() == ['oscillator_lab: interrupted']
    assert proc.returncode == 130 and out == ''
