"""The QoS profiles the loop's nodes share (one place, so they cannot drift apart).

- Publishers keep 10000 messages: a reliable reader (the recorder) that falls up to 10 s of
  ticks behind on a loaded machine still loses nothing (with 100 it lost some 6 % of a 10 s
  walk, with 1000 a fresh-clone CI walk lost 741 CPG targets).
- Loop inputs in sync mode keep 100: every tick is answered, in order (the bag contract).
- Loop inputs in realtime mode keep the newest one only: a node slower than the period
  answers the newest state instead of working through a backlog, as a robot's controller must.
All reliable.

Publishers (`create_publisher`) have none of rclpy's default QoS event handlers: a mismatch
between a publisher and a subscription (a reader asking for transient-local data, another
message type) is reported on the subscription's side, which keeps its default handlers, in
the node that is missing the data. With rclpy's SingleThreadedExecutor every handler is one
more entity in the wait set it rebuilds in Python for each callback: two per publisher, 14 of
the simulator's 20.
"""
from __future__ import annotations

from rclpy.event_handler import PublisherEventCallbacks
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

PUBLISHER_DEPTH = 10000
SYNC_INPUT_DEPTH = 100
REALTIME_INPUT_DEPTH = 1


def create_publisher(node, msg_type, topic: str):
    """A publisher of one of the loop's topics on `node`: reliable, PUBLISHER_DEPTH deep, no
    QoS event handlers (see above)."""
    return node.create_publisher(
        msg_type, topic, QoSProfile(depth=PUBLISHER_DEPTH, reliability=ReliabilityPolicy.RELIABLE),
        event_callbacks=PublisherEventCallbacks(use_default_callbacks=False))


LATCHED_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
"""Published once, kept for readers that come later (/robot_description, /tf_static): what
robot_state_publisher offers and viewers ask for."""


def create_latched_publisher(node, msg_type, topic: str):
    """A publisher of a message sent once at start (LATCHED_QOS), no QoS event handlers."""
    return node.create_publisher(
        msg_type, topic, LATCHED_QOS,
        event_callbacks=PublisherEventCallbacks(use_default_callbacks=False))


def input_qos(mode: str) -> QoSProfile:
    """A loop input (state, targets, commands) of a node in `mode` ('sync' or 'realtime')."""
    if mode not in ('sync', 'realtime'):
        raise ValueError(f"mode={mode!r} must be 'sync' or 'realtime'")
    depth = REALTIME_INPUT_DEPTH if mode == 'realtime' else SYNC_INPUT_DEPTH
    return QoSProfile(depth=depth, reliability=ReliabilityPolicy.RELIABLE)

