"""topic_echo's bad options (issue 20): an invalid topic name (rclpy's validation) or a --type
that is no message type of the workspace is refused at once with one line on stderr, exit
status 2, no traceback, before any waiting for the graph."""
import subprocess
import sys
import time

import pytest
from cli_helpers import assert_one_line

ECHO = [sys.executable, '-m', 'gait_tools.topic_echo']
TIMEOUT = 8.0   # what a refused topic must not be waited on


def echo(env, *args):
    start = time.monotonic()
    proc = subprocess.run([*ECHO, *args, '--timeout', str(TIMEOUT)], capture_output=True,
                          text=True, timeout=60, env=env)
    return proc, time.monotonic() - start



@pytest.mark.parametrize('topic, reason', [
    ('bad topic!', 'must not contain characters other than alphanumerics'),
    ('1abc', 'must not start with a number'),
    ('/cpg//state', "must not contain repeated '/'"),
    ('/cpg/state/', 'must not end with a forward slash'),
])
def test_an_invalid_topic_name_is_refused_not_waited_on(ros_env, topic, reason):
    proc, seconds = echo(ros_env, topic)
    assert_one_line(proc, 2, 'topic_echo: error:', repr(topic), 'not a valid topic name',
                    reason)
    assert seconds < TIMEOUT


@pytest.mark.parametrize('msgtype, problem', [
    ('foo/msg/Bar', "no message package 'foo'"),
    ('notatype', 'not a message type name'),
    ('std_msgs/msg/Nope', "has no message 'Nope'"),
    ('std_srvs/srv/Empty', 'not a message type name'),
    ('os/path/join', 'not a message type name'),
])
def test_a_type_that_is_no_message_type_is_refused(ros_env, msgtype, problem):
    proc, seconds = echo(ros_env, '/cpg/state', '--type', msgtype)
    assert_one_line(proc, 2, 'topic_echo: error:', '--type', msgtype, problem)
    assert seconds < TIMEOUT


@pytest.mark.parametrize('args, fragments', [
    (['--count', '-1'], ['--count', '-1', '>= 0']),
    (['--timeout', 'nan'], ['--timeout', 'nan', '> 0']),
    (['--bogus'], ['--bogus']),
])
def test_bad_numbers_and_flags_are_one_line_exit_2(ros_env, args, fragments):
    proc = subprocess.run([*ECHO, '/cpg/state', *args], capture_output=True, text=True,
                          timeout=60, env=ros_env)
    assert_one_line(proc, 2, 'topic_echo: error:', *fragments)
