"""recorder_node: records topics into a rosbag2 (MCAP) with the rosbags library.

For machines without `ros2 bag record` (the PyPI wheels have no rosbag2). Subscriptions
take the serialized bytes (`raw=True`), so each message is written as it was published,
without a deserialize/serialize round trip. The bag is finalised (metadata.yaml written)
at shutdown, on Ctrl-C (SIGINT) and on SIGTERM, after the messages already queued in the
subscriptions have been written (a recorder that has fallen behind loses nothing that reached
it; it stops taking once nothing new has come for 0.5 s, at most 20 s after the signal). It spins
on rclpy's EventsExecutor whatever NODE_SUPPORT_EXECUTOR says (see `main`).

Parameters:
  output (string, required): the bag folder to create; it must not exist.
  topics (string[]): topics to record; default: every topic of the walking graph.
  storage (string): 'mcap' (default) or 'sqlite3'.
  queue_depth (int, [1, 100000]): history depth of each reliable subscription (default
    10000): how many messages may wait while the recorder catches up before any is dropped.
All four are read once at start-up, so they are read-only: `ros2 param set` is refused. A bad
start-up value exits with status 2 and one line naming the parameter, the value and what is
allowed; SIGINT or SIGTERM finalise the bag and exit with status 0.

Readiness: once every recorded topic has a publisher that really sends to the recorder (its
subscription matched, and the publishing node answered a service call made after the
subscriptions: node_support.readiness.PublisherHandshake, which says why that is enough), the
recorder logs `ready: ...` and creates the publisher ~/ready (std_msgs/Empty, reliable,
transient local, one message). A simulator started with `/recorder_node/ready:0` in its
`wait_for_topics` (as scripts/walk does) does not step before that, so the bag holds the first
tick of every topic. A topic that never gets a publisher keeps the recorder from being ready
(it records all the same), except /cmd_vel (gait_tools.bag.OPTIONAL_TOPICS), which has one only
while a user sends live speed commands. /robot_description and /tf_static (gait_tools.bag.
LATCHED_TOPICS), sent once at start, are subscribed transient_local: the recorder gets them
however late it comes, and the bag offers them so to `ros2 bag play`.
"""
from __future__ import annotations

import importlib
import sys

from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from gait_tools.bag import GRAPH_TOPICS, LATCHED_TOPICS, OPTIONAL_TOPICS, BagWriter
from node_support import parameters as spec_params
from node_support.executor import run_node
from node_support.parameters import ParameterError
from node_support.spec import ParameterSpec
from node_support.readiness import PublisherHandshake, announce_ready

PARAMETER_SPECS = (
    ParameterSpec('output', str, '', '', 'bag folder to create (must not exist)'),
    ParameterSpec('topics', list, list(GRAPH_TOPICS), '', 'topics to record', item=str),
    ParameterSpec('storage', str, 'mcap', '', 'bag storage format',
                  choices=('mcap', 'sqlite3')),
    ParameterSpec('queue_depth', int, 10000, 'messages', 'history depth per subscription', 1,
                  100000),
)


def message_class(msgtype: str):
    """The Python class of a ROS 2 message type name such as 'sensor_msgs/msg/JointState'."""
    package, kind, name = msgtype.split('/')
    return getattr(importlib.import_module(f'{package}.{kind}'), name)


class RecorderNode(Node):
    """Subscribes to each topic and appends every message to a BagWriter."""

    def __init__(self) -> None:
        super().__init__('recorder_node')
        values = spec_params.declare_checked(self, PARAMETER_SPECS)
        output, topics = values['output'], values['topics']
        storage, depth = values['storage'], values['queue_depth']
        if not output:
            raise ParameterError('parameter output is empty: give the bag folder to create, '
                                 'e.g. --ros-args -p output:=runs/my_walk/bag')
        unknown = [t for t in topics if t not in GRAPH_TOPICS]
        if unknown:
            raise ParameterError(f'topics {unknown} are not topics of the walking graph; '
                                 f'known: {sorted(GRAPH_TOPICS)}')
        selected = {t: GRAPH_TOPICS[t] for t in topics}
        try:
            self.writer = BagWriter(output, selected, storage=storage)
        except ValueError as exc:
            raise ParameterError(str(exc)) from exc
        qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                         reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.VOLATILE)
        # a message sent once at start, before the recorder came, is kept for it
        latched = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                             reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self._subs = [
            self.create_subscription(message_class(msgtype), topic, self._callback(topic),
                                     latched if topic in LATCHED_TOPICS else qos, raw=True)
            for topic, msgtype in selected.items()
        ]
        self.get_logger().info(f'recording {len(selected)} topics to {output} ({storage})')
        self.ready_publisher = None
        self._handshake = PublisherHandshake(
            self, {topic: (sub, 1) for topic, sub in zip(selected, self._subs)
                   if topic not in OPTIONAL_TOPICS})
        self._ready_timer = self.create_timer(0.02, self._check_ready)

    def _check_ready(self) -> None:
        """Until ready: whether every recorded topic's publishers send to the recorder."""
        if not self._handshake.check():
            return
        self._ready_timer.cancel()
        self.destroy_timer(self._ready_timer)
        self._handshake.close()
        self.ready_publisher = announce_ready(self)
        self.get_logger().info(f'ready: every recorded topic is matched, publishers '
                               f'{sorted(self._handshake.answered)} answered')

    def _callback(self, topic: str):
        write = self.writer.write
        clock = self.get_clock()

        def on_message(data: bytes) -> None:
            write(topic, clock.now().nanoseconds, data)
        return on_message

    def drain_progress(self) -> int:
        """Messages written so far: on SIGINT/SIGTERM the node goes on taking what its
        subscriptions hold until this stands still (node_support.executor.spin), so a recorder
        that has fallen behind still writes everything that reached it."""
        return sum(self.writer.counts.values())

    def destroy_node(self) -> None:
        """Finalise the bag, then destroy the node."""
        self.close()
        super().destroy_node()

    def close(self) -> None:
        """Finalise the bag and log what it holds (once; safe to call twice)."""
        if self.writer.closed:
            return
        self.writer.close()
        total = sum(self.writer.counts.values())
        self.get_logger().info(f'bag closed: {total} messages in {self.writer.path}')


def main(args=None) -> int:
    # Always the EventsExecutor, whatever NODE_SUPPORT_EXECUTOR says: the recorder stands in
    # for `ros2 bag record` (C++) and is not part of the loop, and it takes every message of
    # the graph; under the SingleThreadedExecutor its CPU (the wait set of 10 subscriptions
    # and their event handlers rebuilt in Python per message) starves the loop's nodes on a
    # 2-core machine (docs/robot_timing.md).
    return run_node(RecorderNode, 'recorder_node', args, executor_kind='events')


if __name__ == '__main__':
    sys.exit(main())
