"""topic_echo: print the messages of a topic as YAML, for machines without ros2cli.

    topic_echo TOPIC [--once] [--count N] [--timeout S] [--type PKG/msg/Name]

Works with any message type the workspace has (cpg_msgs included): the type is taken from
the graph once a publisher appears, or from --type. Documents are separated by '---', as
`ros2 topic echo` does. Exits 1 if nothing arrives within --timeout seconds.
"""
from __future__ import annotations

import argparse
import array
import sys
import time

import yaml

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.qos import QoSProfile, ReliabilityPolicy

from gait_tools.recorder_node import message_class


def message_to_plain(msg):
    """A ROS 2 message as nested dicts, lists and numbers (field order kept)."""
    if hasattr(msg, 'get_fields_and_field_types'):
        return {field: message_to_plain(getattr(msg, field))
                for field in msg.get_fields_and_field_types()}
    if isinstance(msg, (list, tuple, array.array)):
        return [message_to_plain(v) for v in msg]
    if hasattr(msg, 'tolist'):  # numpy arrays of fixed-size fields
        return msg.tolist()
    if isinstance(msg, bytes):
        return list(msg)
    return msg


def parse_args(argv):
    parser = argparse.ArgumentParser(prog='topic_echo', description=__doc__.split('\n')[0])
    parser.add_argument('topic')
    parser.add_argument('--once', action='store_true', help='print one message and exit')
    parser.add_argument('--count', type=int, default=0, help='exit after N messages')
    parser.add_argument('--timeout', type=float, default=10.0,
                        help='seconds to wait for the topic and for each message')
    parser.add_argument('--type', default='', help='message type, e.g. cpg_msgs/msg/CpgState')
    args = parser.parse_args(argv)
    if args.count < 0:
        parser.error(f'--count {args.count}: must be >= 0')
    if args.timeout <= 0:
        parser.error(f'--timeout {args.timeout}: must be > 0 s')
    if args.once:
        args.count = 1
    return args


def wait_for_type(node, topic: str, timeout: float) -> str | None:
    """The type of `topic` once it appears in the graph, or None after `timeout` s."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        for name, types in node.get_topic_names_and_types():
            if name == topic and types:
                return types[0]
        rclpy.spin_once(node, timeout_sec=0.1)
    return None


def main(argv=None) -> int:
    args = parse_args(sys.argv[1:] if argv is None else argv)
    rclpy.init()
    node = rclpy.create_node('topic_echo')
    printed = 0
    try:
        msgtype = args.type or wait_for_type(node, args.topic, args.timeout)
        if msgtype is None:
            print(f'topic_echo: no publisher of {args.topic} within {args.timeout} s',
                  file=sys.stderr)
            return 1
        # Best effort matches reliable and best-effort publishers alike.
        qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT)

        def on_message(msg):
            nonlocal printed
            if args.count and printed >= args.count:
                return
            sys.stdout.write(yaml.safe_dump(message_to_plain(msg), sort_keys=False,
                                            default_flow_style=None, width=100))
            sys.stdout.write('---\n')
            sys.stdout.flush()
            printed += 1

        node.create_subscription(message_class(msgtype), args.topic, on_message, qos)
        last = time.monotonic()
        while rclpy.ok() and not (args.count and printed >= args.count):
            before = printed
            rclpy.spin_once(node, timeout_sec=0.1)
            if printed != before:
                last = time.monotonic()
            elif time.monotonic() - last > args.timeout:
                print(f'topic_echo: no message on {args.topic} for {args.timeout} s',
                      file=sys.stderr)
                return 1 if printed == 0 else 0
        return 0
    except (KeyboardInterrupt, ExternalShutdownException):
        return 0
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    sys.exit(main())
