"""A node's teardown is bounded: a destroy or shutdown that hangs cannot keep the process alive.

Each case runs `run_node` in a child process with a node whose teardown is made to hang on
purpose, and checks the exit status, the time it took and the line that names the stuck step.
"""
import os
import subprocess
import sys
import textwrap
import time

import pytest

LIMIT_S = 1.0

PROGRAM = textwrap.dedent('''
    import ctypes, sys, time
    import rclpy
    from rclpy.node import Node
    from node_support import executor
    from node_support.parameters import ParameterError

    executor.TEARDOWN_LIMIT_S = {limit}
    HANG = {hang!r}

    def hang():
        if HANG == 'sleep':              # blocks with the GIL released
            time.sleep(600)
        elif HANG == 'gil':              # blocks inside C code with the GIL held
            ctypes.PyDLL(None).sleep(600)

    class Quick(Node):
        def __init__(self):
            super().__init__('teardown_test_node')
            if {bad_parameter!r}:
                raise ParameterError('invalid parameter: x=5 is outside [0, 1]')

        def destroy_node(self):
            if {where!r} == 'destroy_node':
                hang()
            super().destroy_node()

    if {where!r} == 'rclpy shutdown':
        real = rclpy.try_shutdown
        def try_shutdown(*args, **kwargs):
            hang()
            real(*args, **kwargs)
        rclpy.try_shutdown = try_shutdown
    executor.run_node(Quick, 'teardown_test_node', done=lambda node: True)
''')


def run(where=None, hang=None, bad_parameter=False):
    program = PROGRAM.format(limit=LIMIT_S, hang=hang, where=where, bad_parameter=bad_parameter)
    start = time.monotonic()
    proc = subprocess.run([sys.executable, '-c', program], capture_output=True, text=True,
                          timeout=60, env=os.environ)
    return proc.returncode, proc.stderr + proc.stdout, time.monotonic() - start


def test_a_clean_teardown_exits_at_once_with_status_0():
    status, err, _ = run()
    assert status == 0, err
    assert 'stuck' not in err and 'Traceback' not in err, err


@pytest.mark.parametrize('where', ['destroy_node', 'rclpy shutdown'])
def test_a_hanging_step_is_named_and_the_process_exits_with_its_own_status(where):
    status, err, took = run(where=where, hang='sleep')
    assert status == 0, err
    assert f'teardown_test_node: teardown stuck in {where} for 1 s; exiting with status 0' \
        in err, err
    assert took < 30, took


def test_a_node_that_rejected_a_parameter_still_exits_2_when_shutdown_hangs():
    status, err, _ = run(where='rclpy shutdown', hang='sleep', bad_parameter=True)
    assert status == 2, err
    assert 'teardown_test_node: error: invalid parameter: x=5' in err, err
    assert 'teardown stuck in rclpy shutdown for 1 s; exiting with status 2' in err, err


@pytest.mark.parametrize('where, bad_parameter, status', [('destroy_node', False, 0),
                                                          ('rclpy shutdown', True, 2)])
def test_a_hang_holding_the_gil_is_ended_from_c_with_its_own_status(where, bad_parameter,
                                                                    status):
    """The watchdog thread cannot run then; the native deadline (POSIX timers) prints the
    stacks and the line naming the step and exits with the status the node would have had."""
    code, out, took = run(where=where, hang='gil', bad_parameter=bad_parameter)
    assert code == status, out
    assert (f'teardown_test_node: teardown stuck in {where} for 1 s, holding the GIL; '
            f'exiting with status {status}') in out, out
    assert 'Timeout' in out, out    # faulthandler's stacks
    assert took < 30, took
