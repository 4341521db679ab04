"""topic_echo: print the messages of a topic as YAML, for machines without ros2cli.

    topic_echo TOPIC [--once] [--count N] [--timeout S] [--type PKG/msg/Name]

Works with any message type the workspace has (cpg_msgs included): the type is taken from
the graph once a publisher appears, or from --type. Documents are separated by '---', as
`ros2 topic echo` does.

Exit status: 0; 1 if no publisher appears or nothing arrives within --timeout seconds, or the
publisher's type is not in this workspace; 2 for a bad option: an invalid topic name (rclpy's
validation, refused before waiting), a --type that is not a message type of this workspace,
a bad --count or --timeout (one line `topic_echo: error: ...`).
"""
from __future__ import annotations

import array
import importlib
import math
import sys
import time

import yaml

import rclpy
from rclpy.exceptions import InvalidTopicNameException
from rclpy.executors import ExternalShutdownException
from rclpy.expand_topic_name import expand_topic_name
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rclpy.validate_full_topic_name import validate_full_topic_name
from rclpy.validate_topic_name import validate_topic_name

from node_support.cli import ArgumentParser, number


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


def topic_name(topic: str) -> str:
    """The fully qualified name of `topic`, or ValueError with rclpy's reason it is invalid."""
    try:
        validate_topic_name(topic)
        full = expand_topic_name(topic, 'topic_echo', '/')
        validate_full_topic_name(full)
        return full
    except InvalidTopicNameException as exc:  # its text spans three lines: keep the first
        reason = str(exc).splitlines()[0].removeprefix('Invalid topic name: ').rstrip(':')
    except ValueError as exc:  # expand_topic_name's: "... is invalid: REASON, at FILE:LINE"
        reason = str(exc).split(' is invalid: ', 1)[-1].rsplit(', at ', 1)[0]
    raise ValueError(f'{topic!r} is not a valid topic name: {reason}')


def message_type(msgtype: str):
    """The class of message type `msgtype` (PKG/msg/Name), or ValueError saying why not."""
    parts = msgtype.split('/')
    if len(parts) != 3 or parts[1] != 'msg' or not all(p.isidentifier() for p in parts):
        raise ValueError(f'{msgtype!r} is not a message type name (PKG/msg/Name, e.g. '
                         'cpg_msgs/msg/CpgState)')
    package, _, name = parts
    try:
        module = importlib.import_module(f'{package}.msg')
    except ImportError:
        raise ValueError(f'{msgtype}: this workspace has no message package {package!r}') \
            from None
    cls = getattr(module, name, None)
    if not hasattr(cls, 'get_fields_and_field_types'):
        raise ValueError(f'{msgtype}: package {package} has no message {name!r}')
    return cls


def parse_args(argv):
    parser = ArgumentParser(prog='topic_echo', description=__doc__.split('\n')[0])
    parser.add_argument('topic')
    parser.add_argument('--once', action='store_true', help='print one message and exit')
    parser.add_argument('--count', type=int, default=0, help='exit after N messages')
    parser.add_argument('--timeout', type=number(0.0, math.inf, 's', low_open=True),
                        default=10.0,
                        help='seconds to wait for the topic and for each message')
    parser.add_argument('--type', default='', help='message type, e.g. cpg_msgs/msg/CpgState')
    args = parser.parse_args(argv)
    if args.count < 0:
        parser.error(f'argument --count: {args.count} is out of range; allowed: >= 0')
    try:
        args.topic = topic_name(args.topic)
    except ValueError as exc:
        parser.error(f'argument topic: {exc}')
    args.message_class = None
    if args.type:
        try:
            args.message_class = message_type(args.type)
        except ValueError as exc:
            parser.error(f'argument --type: {exc}')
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
        msg_class = args.message_class
        if msg_class is None:
            msgtype = wait_for_type(node, args.topic, args.timeout)
            if msgtype is None:
                print(f'topic_echo: no publisher of {args.topic} within {args.timeout} s',
                      file=sys.stderr)
                return 1
            try:
                msg_class = message_type(msgtype)
            except ValueError as exc:
                print(f'topic_echo: error: {args.topic} has type {exc}', file=sys.stderr)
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

        node.create_subscription(msg_class, args.topic, on_message, qos)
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
