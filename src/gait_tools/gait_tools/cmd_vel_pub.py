"""cmd_vel_pub: send a forward speed on /cmd_vel from a shell, for machines without ros2cli.

    cmd_vel_pub SPEED [--rate HZ] [--duration S | --once]

Publishes geometry_msgs/Twist with linear.x = SPEED [m/s] (everything else 0) at --rate Hz
(default 10) until Ctrl-C, for --duration seconds of wall time, or once (sent when every
reader the graph knows is matched, and acknowledged by each). What `ros2 topic pub -r 10
/cmd_vel geometry_msgs/msg/Twist "{linear: {x: SPEED}}"` does on a ROS install. cpg_node
clamps a speed outside its gait table's range and warns; with its command_timeout set,
stopping this publisher makes the robot stand after that long.

Exit status: 0; 1 with --once when no reader appeared within 10 s; 2 for a bad option (one
line `cmd_vel_pub: error: ...`); 130 on Ctrl-C.
"""
from __future__ import annotations

import sys
import time

import rclpy
from geometry_msgs.msg import Twist
from rclpy.duration import Duration
from rclpy.executors import ExternalShutdownException

from node_support.cli import ArgumentParser, number

ONCE_WAIT_S = 10.0


def build_parser() -> ArgumentParser:
    parser = ArgumentParser(prog='cmd_vel_pub', description=__doc__.split('\n')[0])
    parser.add_argument('speed', type=number(-10.0, 10.0, 'm/s'),
                        help='linear.x [m/s], the commanded forward speed')
    parser.add_argument('--rate', type=number(0.1, 1000.0, 'Hz'), default=10.0,
                        help='messages per second (10)')
    once = parser.add_mutually_exclusive_group()
    once.add_argument('--duration', type=number(0.0, 1e6, 's', low_open=True), default=None,
                      help='stop after this many seconds of wall time (default: Ctrl-C)')
    once.add_argument('--once', action='store_true', help='one message, then exit')
    return parser


def main(argv=None) -> int:
    args = build_parser().parse_args(sys.argv[1:] if argv is None else argv)
    rclpy.init()
    node = rclpy.create_node('cmd_vel_pub')
    publisher = node.create_publisher(Twist, '/cmd_vel', 10)
    msg = Twist()
    msg.linear.x = float(args.speed)
    try:
        if args.once:
            # every reader the graph knows must be matched by this writer first (a writer can
            # match a reader up to ~200 ms after discovery: node_support.readiness), then the
            # reliable message is acknowledged by each before the process ends
            deadline = time.monotonic() + ONCE_WAIT_S
            while not 0 < node.count_subscribers('/cmd_vel') <= \
                    publisher.get_subscription_count():
                if time.monotonic() > deadline:
                    print(f'cmd_vel_pub: no reader of /cmd_vel within {ONCE_WAIT_S:g} s',
                          file=sys.stderr)
                    return 1
                rclpy.spin_once(node, timeout_sec=0.05)
            publisher.publish(msg)
            publisher.wait_for_all_acked(Duration(seconds=ONCE_WAIT_S))
            return 0
        node.create_timer(1.0 / args.rate, lambda: publisher.publish(msg))
        end = None if args.duration is None else time.monotonic() + args.duration
        while end is None or time.monotonic() < end:
            rclpy.spin_once(node, timeout_sec=0.05)
        return 0
    except (KeyboardInterrupt, ExternalShutdownException):
        return 130
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    sys.exit(main())
