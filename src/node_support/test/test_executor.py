"""The executor is chosen by NODE_SUPPORT_EXECUTOR; a node spins with either the same way."""
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from std_msgs.msg import String

from node_support.executor import EXECUTOR_ENV, make_executor, spin
from node_support.parameters import ParameterError


@pytest.mark.parametrize('value', [None, ''])
def test_default_is_the_events_executor(context, monkeypatch, value):
    if value is None:
        monkeypatch.delenv(EXECUTOR_ENV, raising=False)
    else:
        monkeypatch.setenv(EXECUTOR_ENV, value)
    executor = make_executor(context)
    assert type(executor).__name__ == 'EventsExecutor'   # rclpy exports a factory, not the class
    executor.shutdown()


def test_single_selects_the_single_threaded_executor(context, monkeypatch):
    monkeypatch.setenv(EXECUTOR_ENV, 'single')
    executor = make_executor(context)
    assert isinstance(executor, SingleThreadedExecutor)
    executor.shutdown()


def test_an_unknown_executor_is_refused_naming_the_variable_and_the_choices(context,
                                                                            monkeypatch):
    monkeypatch.setenv(EXECUTOR_ENV, 'multi')
    with pytest.raises(ParameterError, match=r"NODE_SUPPORT_EXECUTOR='multi'.*'single'"):
        make_executor(context)


@pytest.mark.parametrize('kind', ['single', 'events'])
def test_timer_and_subscription_run_with_either_executor(context, monkeypatch, kind):
    """A timer publishes, a subscription of the same node receives: spin stops on until()."""
    monkeypatch.setenv(EXECUTOR_ENV, kind)
    node = rclpy.create_node(f'executor_test_{kind}', context=context)
    received, ticks = [], []
    node.create_subscription(String, 'executor_test', lambda m: received.append(m.data), 10)
    pub = node.create_publisher(String, 'executor_test', 10)

    def tick():
        ticks.append(1)
        pub.publish(String(data=str(len(ticks))))
    node.create_timer(0.01, tick)
    import time
    deadline = time.monotonic() + 10.0
    spin([node], until=lambda: len(received) >= 3 or time.monotonic() > deadline)
    node.destroy_node()
    assert len(received) >= 3, (kind, len(ticks), received)


def test_a_given_executor_kind_overrides_the_environment(context, monkeypatch):
    """The recorder's way (executor_kind='events'): NODE_SUPPORT_EXECUTOR does not apply."""
    monkeypatch.setenv(EXECUTOR_ENV, 'single')
    executor = make_executor(context, 'events')
    assert type(executor).__name__ == 'EventsExecutor'
    executor.shutdown()


def test_the_loop_publishers_have_no_qos_event_handlers(context):
    """node_support.qos.create_publisher: reliable, PUBLISHER_DEPTH deep, no event handlers
    (each would be one more entity in the SingleThreadedExecutor's wait set)."""
    from rclpy.qos import ReliabilityPolicy

    from node_support.qos import PUBLISHER_DEPTH, create_publisher
    node = rclpy.create_node('publisher_events_test', context=context)
    plain = node.create_publisher(String, 'with_handlers', 10)
    pub = create_publisher(node, String, 'without_handlers')
    assert plain.event_handlers, 'rclpy default: handlers (the comparison is meaningful)'
    assert pub.event_handlers == []
    assert pub.qos_profile.depth == PUBLISHER_DEPTH
    assert pub.qos_profile.reliability == ReliabilityPolicy.RELIABLE
    node.destroy_node()
