"""recorder_node writes a readable rosbag2 of everything published, also when stopped by a
signal; topic_echo and bag_info read the graph and the bag."""
import json
import signal
import subprocess
import sys
import textwrap

from gait_tools.bag import bag_summary, read_messages

PUBLISHER = textwrap.dedent("""
    import sys, time
    import rclpy
    from cpg_msgs.msg import CpgState
    from sensor_msgs.msg import JointState
    from rclpy.qos import QoSProfile
    n = int(sys.argv[1])
    min_subscribers = int(sys.argv[2]) if len(sys.argv) > 2 else 1
    linger = float(sys.argv[3]) if len(sys.argv) > 3 else 0.0   # say 'published' at once
    rclpy.init()
    node = rclpy.create_node('bag_test_publisher')
    # as deep as the burst (the nodes' publishers keep 1000): a reliable writer drops what
    # falls out of its history before a busy recorder has acknowledged it
    qos = QoSProfile(depth=max(n, 100))
    cpg = node.create_publisher(CpgState, '/cpg/state', qos)
    joints = node.create_publisher(JointState, '/joint_states', qos)
    deadline = time.monotonic() + 20
    while (cpg.get_subscription_count() < min_subscribers
           or joints.get_subscription_count() < 1) \\
            and time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=0.05)
    for i in range(n):
        c = CpgState(); c.model = 'matsuoka'; c.tonic_input = float(i)
        cpg.publish(c)
        j = JointState(); j.name = ['l_knee']; j.position = [0.001 * i]
        j.header.stamp.nanosec = i * 1000000
        joints.publish(j)
    if linger:
        print('published', n, flush=True)
        time.sleep(linger)
    else:
        time.sleep(1.0)
        print('published', n, flush=True)
""")


# Publishes /cpg/state every 50 ms, as a node does, until SIGINT; then says how many. A
# best-effort subscriber (topic_echo's) matched on the publisher's side may not yet have
# matched the publisher on its own: what is sent meanwhile never reaches it, so one burst
# can be missed whole; a stream cannot.
STREAMER = textwrap.dedent("""
    import time
    import rclpy
    from cpg_msgs.msg import CpgState
    from rclpy.qos import QoSProfile
    from rclpy.signals import SignalHandlerOptions
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)   # SIGINT: KeyboardInterrupt
    node = rclpy.create_node('bag_test_streamer')
    cpg = node.create_publisher(CpgState, '/cpg/state', QoSProfile(depth=1000))
    deadline = time.monotonic() + 20
    while cpg.get_subscription_count() < 2 and time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=0.05)
    n = 0
    try:
        while True:
            c = CpgState(); c.model = 'matsuoka'; c.tonic_input = float(n)
            cpg.publish(c)
            n += 1
            time.sleep(0.05)
    except KeyboardInterrupt:
        time.sleep(1.0)   # the recorder's acknowledgements of the last ones
        print('published', n, flush=True)
""")


def start_recorder(spawn, bag, topics=("/cpg/state", "/joint_states")):
    topic_list = '[' + ','.join(topics) + ']'
    proc = spawn(['scripts/run', 'gait_tools', 'recorder_node', '--ros-args',
                  '-p', f'output:={bag}', '-p', f'topics:={topic_list}'])
    return proc


def test_recorder_keeps_every_message_and_finalises_on_sigint(spawn, tmp_path):
    bag = tmp_path / 'bag'
    recorder = start_recorder(spawn, bag)
    publisher = spawn([sys.executable, '-c', PUBLISHER, '500'])
    out, err = publisher.communicate(timeout=60)
    assert publisher.returncode == 0, err
    recorder.send_signal(signal.SIGINT)
    recorder.wait(timeout=20)
    assert recorder.returncode == 0, recorder.stderr.read()
    summary = bag_summary(bag)
    assert summary['topics']['/cpg/state'] == {'type': 'cpg_msgs/msg/CpgState', 'count': 500}
    assert summary['topics']['/joint_states']['count'] == 500
    tonic = [m.tonic_input for t, _, m in read_messages(bag, ['/cpg/state'])]
    assert tonic == [float(i) for i in range(500)]
    assert (bag / 'metadata.yaml').is_file()
    assert list(bag.glob('*.mcap'))


def test_a_recorder_stopped_while_behind_writes_what_had_reached_it(spawn, tmp_path):
    # A burst the recorder cannot keep up with, SIGINT the moment it has been sent: the
    # messages queued in the recorder's subscriptions are written before the bag is closed
    # (a walk stops the recorder right after the simulator's last tick).
    bag = tmp_path / 'bag'
    recorder = start_recorder(spawn, bag)
    n = 5000
    publisher = spawn([sys.executable, '-c', PUBLISHER, str(n), '1', '20'])
    assert publisher.stdout.readline().split() == ['published', str(n)]
    recorder.send_signal(signal.SIGINT)
    recorder.wait(timeout=60)
    assert recorder.returncode == 0, recorder.stderr.read()
    publisher.kill()
    summary = bag_summary(bag)
    assert summary['topics']['/cpg/state']['count'] == n
    assert summary['topics']['/joint_states']['count'] == n


def test_recorder_finalises_on_sigterm(spawn, tmp_path):
    bag = tmp_path / 'bag'
    recorder = start_recorder(spawn, bag)
    publisher = spawn([sys.executable, '-c', PUBLISHER, '50'])
    publisher.communicate(timeout=60)
    recorder.send_signal(signal.SIGTERM)
    recorder.wait(timeout=20)
    assert bag_summary(bag)['topics']['/cpg/state']['count'] == 50


def test_recorder_refuses_an_existing_folder(spawn, tmp_path):
    recorder = start_recorder(spawn, tmp_path)
    _, err = recorder.communicate(timeout=30)
    assert recorder.returncode != 0
    assert 'exists' in err


def test_bag_info_and_topic_echo(spawn, tmp_path, ros_env):
    bag = tmp_path / 'bag'
    recorder = start_recorder(spawn, bag)
    echo = spawn(['scripts/run', 'gait_tools', 'topic_echo', '/cpg/state', '--once',
                  '--timeout', '30'])
    publisher = spawn([sys.executable, '-c', STREAMER])
    out, err = echo.communicate(timeout=60)
    assert echo.returncode == 0, err
    assert 'model: matsuoka' in out and 'tonic_input:' in out and out.rstrip().endswith('---')
    publisher.send_signal(signal.SIGINT)
    said, _ = publisher.communicate(timeout=60)
    assert said.split()[0] == 'published', said
    published = int(said.split()[1])
    recorder.send_signal(signal.SIGINT)
    recorder.wait(timeout=20)
    info = subprocess.run(['scripts/run', 'gait_tools', 'bag_info', str(bag), '--json'],
                          env=ros_env, capture_output=True, text=True, timeout=60)
    assert info.returncode == 0, info.stderr
    summary = json.loads(info.stdout)
    assert summary['topics']['/cpg/state']['count'] == published
