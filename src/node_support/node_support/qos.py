"""The QoS profiles the loop's nodes share (one place, so they cannot drift apart).

- Publishers keep 10000 messages: a reliable reader (the recorder) that falls up to 10 s of
  ticks behind on a loaded machine still loses nothing (with 100 it lost some 6 % of a 10 s
  walk, with 1000 a fresh-clone CI walk lost 741 CPG targets).
- Loop inputs in sync mode keep 100: every tick is answered, in order (the bag contract).
- Loop inputs in realtime mode keep the newest one only: a node slower than the period
  answers the newest state instead of working through a backlog, as a robot's controller must.
All reliable.

QoS event handlers: with rclpy's SingleThreadedExecutor every handler is one more entity in
the wait set it rebuilds in Python for each message taken, and rclpy gives every publisher and
subscription two by default (a publisher or subscription with incompatible QoS, one with another
message type). So the loop's publishers (`create_publisher`) have none: a mismatch is reported
on the reader's side, in the node that is missing the data. The loop's subscriptions
(`create_subscription`) keep the one for incompatible QoS (a robot driver publishing its IMU
best-effort to a reliable reader here: warned, not silent) and drop the one for another type,
which the other side's handler reports (`bench/subscriber_cpu.py`: about 5 % less CPU per
message taken with the SingleThreadedExecutor, docs/performance.md).
"""
from __future__ import annotations

from rclpy.event_handler import PublisherEventCallbacks, SubscriptionEventCallbacks
from rclpy.qos import QoSProfile, ReliabilityPolicy, qos_policy_name_from_kind

PUBLISHER_DEPTH = 10000
SYNC_INPUT_DEPTH = 100
REALTIME_INPUT_DEPTH = 1


def create_publisher(node, msg_type, topic: str):
    """A publisher of one of the loop's topics on `node`: reliable, PUBLISHER_DEPTH deep, no
    QoS event handlers (see above)."""
    return node.create_publisher(
        msg_type, topic, QoSProfile(depth=PUBLISHER_DEPTH, reliability=ReliabilityPolicy.RELIABLE),
        event_callbacks=PublisherEventCallbacks(use_default_callbacks=False))


def create_subscription(node, msg_type, topic: str, callback, qos: QoSProfile):
    """A subscription of one of the loop's inputs on `node` with `qos` (see `input_qos`): the
    one QoS event handler it keeps warns, naming the topic and the policy, when a publisher
    offers QoS it cannot match (see above)."""
    resolved = node.resolve_topic_name(topic)

    def on_incompatible_qos(event) -> None:
        node.get_logger().warning(
            f'{resolved}: a publisher offers QoS incompatible with this reader '
            f'({qos_policy_name_from_kind(event.last_policy_kind)}); no messages are '
            'received from it')
    return node.create_subscription(
        msg_type, topic, callback, qos,
        event_callbacks=SubscriptionEventCallbacks(incompatible_qos=on_incompatible_qos,
                                                   use_default_callbacks=False))


def input_qos(mode: str) -> QoSProfile:
    """A loop input (state, targets, commands) of a node in `mode` ('sync' or 'realtime')."""
    if mode not in ('sync', 'realtime'):
        raise ValueError(f"mode={mode!r} must be 'sync' or 'realtime'")
    depth = REALTIME_INPUT_DEPTH if mode == 'realtime' else SYNC_INPUT_DEPTH
    return QoSProfile(depth=depth, reliability=ReliabilityPolicy.RELIABLE)

