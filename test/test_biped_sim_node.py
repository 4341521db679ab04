"""biped_sim_node as a process: sync mode answers each command with one state per topic,
stamps advance by control_period, bad commands are rejected and the node stays up."""
from geometry_msgs.msg import WrenchStamped
from rclpy.qos import QoSProfile
from ros_helpers import spin_until, wait_for_subscribers
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import Float64MultiArray

from biped_sim.model import JOINT_NAMES

NODE = ['scripts/run', 'biped_sim', 'biped_sim_node', '--ros-args', '-p',
        'wait_for_topics:=[/joint_states,/effort_controller/commands]']


class Recorder:
    def __init__(self, node):
        qos = QoSProfile(depth=100)
        self.node = node
        self.received = {'joints': [], 'imu': [], 'left': [], 'right': [], 'clock': []}
        for key, topic, kind in (('joints', '/joint_states', JointState), ('imu', '/imu', Imu),
                                 ('left', '/left_foot/wrench', WrenchStamped),
                                 ('right', '/right_foot/wrench', WrenchStamped),
                                 ('clock', '/clock', Clock)):
            node.create_subscription(kind, topic, self.received[key].append, qos)
        self.commands = node.create_publisher(Float64MultiArray, '/effort_controller/commands',
                                              qos)
        assert wait_for_subscribers(node, [self.commands])

    def count(self):
        return len(self.received['joints'])


def stamp(msg):
    return msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec


def test_sync_mode_answers_each_command_with_one_state(spawn, ros_node):
    sim = spawn(NODE)
    rec = Recorder(ros_node)
    assert spin_until(ros_node, lambda: rec.count() >= 1), 'no first state'
    for k in range(1, 21):
        rec.commands.publish(Float64MultiArray(data=[0.0] * len(JOINT_NAMES)))
        assert spin_until(ros_node, lambda: rec.count() >= k + 1), f'no state after command {k}'
    spin_until(ros_node, lambda: False, timeout=0.3)
    stamps = [stamp(m) for m in rec.received['joints']]
    # nothing paces the sim but the commands (a state may be re-sent after sync_timeout)
    assert sorted(set(stamps)) == [k * 1_000_000 for k in range(21)]
    assert rec.count() == 21
    assert stamps == [k * 1_000_000 for k in range(21)]
    for key in ('imu', 'left', 'right'):
        assert [stamp(m) for m in rec.received[key]] == stamps, key
    clocks = [m.clock.sec * 1_000_000_000 + m.clock.nanosec for m in rec.received['clock']]
    assert clocks == stamps
    js = rec.received['joints'][-1]
    assert list(js.name) == list(JOINT_NAMES)
    assert len(js.position) == len(js.velocity) == len(js.effort) == 10
    # standing on the ground: the feet carry the weight (2.8 kg)
    total = rec.received['left'][-1].wrench.force.z + rec.received['right'][-1].wrench.force.z
    assert 20.0 < total < 35.0
    assert sim.poll() is None


def test_wrong_length_and_nan_commands_are_rejected(spawn, ros_node):
    sim = spawn(NODE)
    rec = Recorder(ros_node)
    assert spin_until(ros_node, lambda: rec.count() >= 1)
    rec.commands.publish(Float64MultiArray(data=[0.0] * 3))
    rec.commands.publish(Float64MultiArray(data=[float('nan')] * 10))
    spin_until(ros_node, lambda: False, timeout=0.5)
    # rejected: not applied, so no step (a re-published state keeps stamp 0)
    assert {stamp(m) for m in rec.received['joints']} == {0}
    rec.commands.publish(Float64MultiArray(data=[0.0] * 10))
    assert spin_until(ros_node, lambda: any(stamp(m) == 1_000_000
                                            for m in rec.received['joints']))
    assert sim.poll() is None
    sim.terminate()
    _, err = sim.communicate(timeout=20)
    assert 'expected 10' in err and 'non-finite' in err
