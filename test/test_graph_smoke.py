"""Smoke test of the ROS 2 installation: two processes exchange cpg_msgs/CpgState."""
import json
import sys
import textwrap

PUBLISHER = textwrap.dedent("""
    import rclpy
    from cpg_msgs.msg import CpgState
    rclpy.init()
    node = rclpy.create_node('smoke_publisher')
    pub = node.create_publisher(CpgState, '/cpg/state', 10)
    count = 0
    def tick():
        global count
        msg = CpgState()
        msg.model = 'matsuoka'
        msg.oscillator_names = ['l_hip_pitch', 'l_knee', 'r_hip_pitch', 'r_knee']
        msg.output = [0.1 * count, 0.0, -0.1 * count, 0.0]
        msg.tonic_input = float(count)
        pub.publish(msg)
        count += 1
    node.create_timer(0.02, tick)
    rclpy.spin(node)
""")

SUBSCRIBER = textwrap.dedent("""
    import json
    import rclpy
    from cpg_msgs.msg import CpgState
    rclpy.init()
    node = rclpy.create_node('smoke_subscriber')
    received = []
    def on_state(msg):
        received.append({'tonic_input': msg.tonic_input, 'model': msg.model,
                         'names': list(msg.oscillator_names), 'output': list(msg.output)})
    node.create_subscription(CpgState, '/cpg/state', on_state, 10)
    while rclpy.ok() and len(received) < 5:
        rclpy.spin_once(node, timeout_sec=0.5)
    print(json.dumps(received))
""")


def test_two_processes_exchange_cpg_state(spawn):
    publisher = spawn([sys.executable, '-c', PUBLISHER])
    subscriber = spawn([sys.executable, '-c', SUBSCRIBER])
    out, err = subscriber.communicate(timeout=60)
    assert subscriber.returncode == 0, err
    assert publisher.poll() is None, publisher.stderr.read()
    received = json.loads(out)
    assert len(received) == 5
    counts = [m['tonic_input'] for m in received]
    assert counts == sorted(counts) and len(set(counts)) == 5
    for m in received:
        assert m['model'] == 'matsuoka'
        assert m['names'] == ['l_hip_pitch', 'l_knee', 'r_hip_pitch', 'r_knee']
        assert m['output'][0] == 0.1 * m['tonic_input']
