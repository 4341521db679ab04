"""Fixtures shared by the node_support tests that need rclpy."""
import pytest
import rclpy


@pytest.fixture
def context():
    """A private rclpy context, initialised for one test and shut down after it."""
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    yield ctx
    rclpy.try_shutdown(context=ctx)
