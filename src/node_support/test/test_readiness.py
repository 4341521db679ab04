"""PublisherHandshake: ready only when the publishers' writers send to the subscriptions.

Two rclpy contexts in this process are two DDS participants, as two processes would be.
"""
import time

import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import QoSProfile, ReliabilityPolicy
from std_msgs.msg import String

from node_support.readiness import PublisherHandshake, node_path

QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)


@pytest.fixture
def two_nodes():
    made = []

    def make(name):
        ctx = rclpy.Context()
        rclpy.init(context=ctx)
        node = rclpy.create_node(name, context=ctx)
        executor = SingleThreadedExecutor(context=ctx)
        executor.add_node(node)
        made.append((ctx, node, executor))
        return node, executor
    yield make
    for ctx, node, executor in made:
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)


def spin_both(executors, until, timeout):
    deadline = time.monotonic() + timeout
    while not until():
        if time.monotonic() > deadline:
            return False
        for executor in executors:
            executor.spin_once(timeout_sec=0.005)
    return True


def test_ready_means_the_writer_has_matched_and_a_message_arrives(two_nodes):
    reader, reader_exec = two_nodes('handshake_reader')
    received = []
    sub = reader.create_subscription(String, '/handshake_test', received.append, QOS)
    handshake = PublisherHandshake(reader, {'/handshake_test': (sub, 1)}, retry_s=0.2)
    assert not handshake.check()
    assert handshake.waiting == ['/handshake_test: 0 of 1 publishers matched']

    writer, writer_exec = two_nodes('handshake_writer')
    pub = writer.create_publisher(String, '/handshake_test', QOS)
    executors = (reader_exec, writer_exec)
    assert spin_both(executors, handshake.check, 30), handshake.waiting
    # the writer's own count: it sends to the reader from now on
    assert pub.get_subscription_count() == 1
    assert handshake.answered == {node_path('/', 'handshake_writer')}
    pub.publish(String(data='first'))
    assert spin_both(executors, lambda: received, 10)
    assert received[0].data == 'first'
    handshake.close()


def test_a_publisher_that_does_not_answer_keeps_it_waiting(two_nodes):
    """Matched on the reader's side is not enough: without an answer it is not ready."""
    reader, reader_exec = two_nodes('handshake_reader2')
    sub = reader.create_subscription(String, '/handshake_test2', lambda m: None, QOS)
    handshake = PublisherHandshake(reader, {'/handshake_test2': (sub, 1)}, retry_s=0.2)
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    mute = rclpy.create_node('handshake_mute', context=ctx, start_parameter_services=False)
    try:
        mute.create_publisher(String, '/handshake_test2', QOS)
        assert spin_both((reader_exec,), lambda: sub.get_publisher_count() == 1, 30)
        assert not spin_both((reader_exec,), handshake.check, 2.0)
        assert handshake.waiting == ["no answer yet from ['/handshake_mute']"]
    finally:
        handshake.close()
        mute.destroy_node()
        rclpy.try_shutdown(context=ctx)
