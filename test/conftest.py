"""Helpers for tests that run ROS 2 nodes as separate processes.

Every process inherits the suite's private ROS_DOMAIN_ID and loopback-only discovery
(set by scripts/test); the fixture below refuses to start anything without them.
"""
import os
import subprocess
import sys

import pytest


@pytest.fixture
def ros_env():
    """The environment for a ROS 2 child process: private domain, loopback discovery."""
    env = dict(os.environ)
    if env.get('ROS_AUTOMATIC_DISCOVERY_RANGE') != 'LOCALHOST' or 'ROS_DOMAIN_ID' not in env:
        pytest.fail('graph tests need ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST and a private '
                    'ROS_DOMAIN_ID; run them through scripts/test')
    env['PYTHONUNBUFFERED'] = '1'
    return env


@pytest.fixture
def spawn(ros_env):
    """Start processes; every one still running at the end of the test is stopped."""
    procs = []

    def _spawn(args, **kwargs):
        proc = subprocess.Popen(args, env=kwargs.pop('env', ros_env), stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True, **kwargs)
        procs.append(proc)
        return proc

    yield _spawn
    for proc in procs:
        if proc.poll() is None:
            proc.terminate()
            try:
                proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()


PYTHON = sys.executable


@pytest.fixture
def ros_node(ros_env):
    """An rclpy node in the test process (own context), for driving nodes under test."""
    import rclpy
    context = rclpy.Context()
    rclpy.init(context=context)
    node = rclpy.create_node('test_driver', context=context)
    yield node
    node.destroy_node()
    rclpy.try_shutdown(context=context)

