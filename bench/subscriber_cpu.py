#!/usr/bin/env python3
"""The CPU a subscriber spends per message taken, by executor and by QoS event handlers.

    source scripts/env.sh && python bench/subscriber_cpu.py [--rounds 3] [--seconds 10]
                                                            [--rate-hz 333] [--domain-id N]

A publisher process sends what the simulator sends cpg_node each tick (a 10-joint
sensor_msgs/JointState and two geometry_msgs/WrenchStamped, back to back) at --rate-hz; a
subscriber process takes them with callbacks that do nothing, on cpg_node's three topics with
its realtime QoS (node_support.qos.input_qos), and reports its own CPU time (user + system)
over --seconds from its first message. Subscriber variants, run one after the other and
repeated --rounds times in turn:

- rclpy's defaults: `node.create_subscription` as the loop's nodes use it (two QoS event
  handlers per subscription: incompatible QoS, incompatible type);
- no handlers: `event_callbacks=SubscriptionEventCallbacks(use_default_callbacks=False)`;

each with the SingleThreadedExecutor and the EventsExecutor (node_support.executor.spin). Prints
one row per round and variant (CPU per message [us], CPU share of one core, messages) and the
median per variant. Not a test: the figures move with the host's state; compare the rows of one
run. Discovery stays on this machine (ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST) in a domain of
this run's own.
"""
from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import time

from node_support.cli import ArgumentParser, integer, number

TOPICS = ('/joint_states', '/left_foot/wrench', '/right_foot/wrench')
VARIANTS = ('rclpy_defaults', 'no_handlers')
EXECUTORS = ('single', 'events')
START_LIMIT_S = 30.0


def publish(rate_hz: float, seconds: float) -> int:
    import rclpy
    from geometry_msgs.msg import WrenchStamped
    from sensor_msgs.msg import JointState

    from node_support.qos import create_publisher
    rclpy.init()
    node = rclpy.create_node('subscriber_cpu_publisher')
    joints = create_publisher(node, JointState, TOPICS[0])
    wrenches = [create_publisher(node, WrenchStamped, topic) for topic in TOPICS[1:]]
    state = JointState(name=[f'joint_{i}' for i in range(10)], position=[0.0] * 10,
                       velocity=[0.0] * 10, effort=[0.0] * 10)
    wrench = WrenchStamped()
    start = time.monotonic()
    tick = 0
    while time.monotonic() - start < seconds:
        tick += 1
        joints.publish(state)
        for pub in wrenches:
            pub.publish(wrench)
        delay = start + tick / rate_hz - time.monotonic()
        if delay > 0:
            time.sleep(delay)
    node.destroy_node()
    rclpy.shutdown()
    return 0


def subscribe(variant: str, executor: str, seconds: float) -> int:
    import rclpy
    from geometry_msgs.msg import WrenchStamped
    from sensor_msgs.msg import JointState

    from rclpy.event_handler import SubscriptionEventCallbacks

    from node_support.executor import spin
    from node_support.qos import input_qos
    rclpy.init()
    node = rclpy.create_node('subscriber_cpu_subscriber')
    qos = input_qos('realtime')
    count = [0]

    def on_message(msg) -> None:
        count[0] += 1
    handlers = {} if variant == 'rclpy_defaults' else {
        'event_callbacks': SubscriptionEventCallbacks(use_default_callbacks=False)}
    for topic, msg_type in zip(TOPICS, (JointState, WrenchStamped, WrenchStamped)):
        node.create_subscription(msg_type, topic, on_message, qos, **handlers)
    first = {}

    def done() -> bool:
        now = time.monotonic()
        if not first:
            if count[0]:
                first.update(t=now, cpu=cpu_seconds(), count=count[0])
            return now - started > START_LIMIT_S
        return now - first['t'] >= seconds
    started = time.monotonic()
    spin([node], until=done, executor_kind=executor)
    if not first:
        print('no message', flush=True)
        return 1
    cpu = cpu_seconds() - first['cpu']
    messages = count[0] - first['count']
    wall = time.monotonic() - first['t']
    print(f'{cpu / messages * 1e6:.1f} {100 * cpu / wall:.1f} {messages}', flush=True)
    node.destroy_node()
    rclpy.shutdown()
    return 0


def cpu_seconds() -> float:
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def main(argv=None) -> int:
    parser = ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--rounds', type=integer(1, 1000), default=3)
    parser.add_argument('--seconds', type=number(0.0, unit='s', low_open=True), default=10.0)
    parser.add_argument('--rate-hz', type=number(0.0, unit='Hz', low_open=True), default=333.0)
    parser.add_argument('--domain-id', type=integer(0, 101), default=90 + os.getpid() % 10)
    parser.add_argument('--role', choices=('publisher', 'subscriber'), help=argparse.SUPPRESS)
    parser.add_argument('--variant', choices=VARIANTS, help=argparse.SUPPRESS)
    parser.add_argument('--executor', choices=EXECUTORS, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.role == 'publisher':
        return publish(args.rate_hz, args.seconds)
    if args.role == 'subscriber':
        return subscribe(args.variant, args.executor, args.seconds)

    env = dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST',
               ROS_DOMAIN_ID=str(args.domain_id))
    me = [sys.executable, os.path.abspath(__file__), '--rate-hz', str(args.rate_hz)]
    print(f'ROS_DOMAIN_ID={args.domain_id}; {args.rate_hz:g} ticks/s of 3 messages, '
          f'{args.seconds:g} s per run')
    print('| round | subscriptions | executor | CPU per message [us] | CPU [% of a core] | '
          'messages |')
    print('|---|---|---|---|---|---|')
    per_variant = {}
    for round_ in range(1, args.rounds + 1):
        for variant in VARIANTS:
            for executor in EXECUTORS:
                publisher = subprocess.Popen(
                    me + ['--role', 'publisher', '--seconds', str(args.seconds + 15)], env=env,
                    stderr=subprocess.DEVNULL)
                try:
                    out = subprocess.run(
                        me + ['--role', 'subscriber', '--variant', variant, '--executor',
                              executor, '--seconds', str(args.seconds)], env=env,
                        stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True,
                        timeout=args.seconds + START_LIMIT_S + 10).stdout.split()
                finally:
                    publisher.terminate()
                    publisher.wait()
                if len(out) != 3:
                    print(f'| {round_} | {variant} | {executor} | failed: {" ".join(out)} | | |')
                    continue
                per_message, share, messages = float(out[0]), float(out[1]), int(out[2])
                per_variant.setdefault((variant, executor), []).append(per_message)
                print(f'| {round_} | {variant} | {executor} | {per_message:.0f} | {share:.1f} | '
                      f'{messages} |', flush=True)
    print('\nmedian CPU per message [us]:')
    for (variant, executor), values in per_variant.items():
        print(f'  {variant:15s} {executor:7s} {statistics.median(values):6.0f}  '
              f'({min(values):.0f}-{max(values):.0f})')
    return 0


if __name__ == '__main__':
    sys.exit(main())
