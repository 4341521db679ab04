"""Drivers for tests that feed one node of the graph from the test process: the inputs of one
tick with a common stamp, and what the node publishes kept in arrival order."""
import array
import math
import time

import numpy as np
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.qos import QoSProfile
from ros_helpers import spin_until, wait_for_subscribers
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import Float64MultiArray

from cpg_msgs.msg import CpgState, GaitStatus
from node_support.joints import CPG_JOINT_NAMES, JOINT_NAMES
from node_support.sync import stamp_ns as stamp_of

MS = 1_000_000


def non_finite_fields(msg, path='msg'):
    """Paths of every float field of a message (nested, arrays included) that is NaN or inf."""
    bad = []
    if isinstance(msg, float):
        if not math.isfinite(msg):
            bad.append(path)
    elif hasattr(msg, 'get_fields_and_field_types'):
        for name in msg.get_fields_and_field_types():
            bad += non_finite_fields(getattr(msg, name), f'{path}.{name}')
    elif isinstance(msg, (list, tuple, array.array, np.ndarray)):
        for index, value in enumerate(msg):
            bad += non_finite_fields(float(value) if isinstance(value, np.floating) else value,
                                     f'{path}[{index}]')
    return bad


def stamp_ns(msg):
    """A stamped message's header.stamp in nanoseconds (node_support.sync.stamp_ns)."""
    return stamp_of(msg.header.stamp)


def set_stamp(msg, t_ns):
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(t_ns, 1_000_000_000)
    return msg


class Listener:
    """Keeps every message of the graph's topics, in arrival order per topic."""

    TOPICS = {'/joint_states': JointState, '/imu': Imu, '/left_foot/wrench': WrenchStamped,
              '/right_foot/wrench': WrenchStamped, '/ground_truth/odom': Odometry,
              '/gait/status': GaitStatus, '/clock': Clock, '/cpg/joint_targets': JointState,
              '/cpg/state': CpgState, '/effort_controller/commands': Float64MultiArray}

    def __init__(self, node, topics):
        self.received = {topic: [] for topic in topics}
        qos = QoSProfile(depth=1000)
        for topic in topics:
            node.create_subscription(self.TOPICS[topic], topic, self._keep(topic), qos)

    def _keep(self, topic):
        messages = self.received[topic]
        return lambda msg: messages.append((time.monotonic(), msg))

    def messages(self, topic, since=-math.inf):
        return [m for t, m in self.received[topic] if t > since]

    def non_finite(self):
        """(topic, field) of every NaN/inf received on any topic."""
        return [(topic, field) for topic, items in self.received.items()
                for _, msg in items for field in non_finite_fields(msg)]

    def sim_time(self):
        """Newest sim time heard [s], -1 before any: the stamp of /joint_states (every state)
        or /clock (every metrics_period-th), whichever is listened to and newer."""
        newest = -1
        for _, msg in (self.received.get('/joint_states') or [])[-1:]:
            newest = stamp_ns(msg)
        for _, msg in (self.received.get('/clock') or [])[-1:]:
            newest = max(newest, stamp_of(msg.clock))
        return -1.0 if newest < 0 else newest * 1e-9


class CpgDriver:
    """Feeds cpg_node one tick at a time and keeps its answers (`listen`). `state_per_answer`:
    the node runs with metrics_period 1, so `tick` also waits for the tick's /cpg/state."""

    def __init__(self, node, state_per_answer=False):
        qos = QoSProfile(depth=100)
        self.node = node
        self.state_per_answer = state_per_answer
        self.joints = node.create_publisher(JointState, '/joint_states', qos)
        self.left = node.create_publisher(WrenchStamped, '/left_foot/wrench', qos)
        self.right = node.create_publisher(WrenchStamped, '/right_foot/wrench', qos)
        self.listen = Listener(node, ['/cpg/joint_targets', '/cpg/state'])
        assert wait_for_subscribers(node, [self.joints, self.left, self.right], 60)
        assert spin_until(node, lambda: node.count_publishers('/cpg/state') > 0
                          and node.count_publishers('/cpg/joint_targets') > 0, 60)

    @property
    def targets(self):
        return self.listen.messages('/cpg/joint_targets')

    @property
    def states(self):
        return self.listen.messages('/cpg/state')

    def send(self, t_ns, names=None, positions=None, velocities=None, forces=(20.0, 20.0)):
        """Publish one tick: both foot wrenches (normal `forces` [N]), then the joint state
        (the CPG's four joints and an ankle unless `names` says otherwise)."""
        names = list(CPG_JOINT_NAMES) + ['l_ankle_pitch'] if names is None else names
        positions = [0.1, 0.2, -0.1, 0.2, 0.0] if positions is None else positions
        velocities = [0.3, -0.2, 0.1, 0.0, 0.0] if velocities is None else velocities
        left, right = WrenchStamped(), WrenchStamped()
        left.wrench.force.z, right.wrench.force.z = forces
        self.left.publish(set_stamp(left, t_ns))
        self.right.publish(set_stamp(right, t_ns))
        self.joints.publish(set_stamp(JointState(name=names, position=positions,
                                                 velocity=velocities), t_ns))

    def tick(self, t_ns, **inputs):
        """`send` one tick (sync mode), wait for its answer, return the targets [rad]."""
        n, m = len(self.targets), len(self.states)
        self.send(t_ns, **inputs)
        assert spin_until(self.node, lambda: len(self.targets) > n and (
            not self.state_per_answer or len(self.states) > m), 20), \
            f'no answer to the tick at {t_ns} ns'
        answer = self.targets[-1]
        assert stamp_ns(answer) == t_ns
        return list(answer.position)


class ControllerDriver:
    """Feeds posture_controller_node one tick at a time, keeps the commands (`listen`)."""

    def __init__(self, node):
        self.node = node
        qos = QoSProfile(depth=100)
        self.joints = node.create_publisher(JointState, '/joint_states', qos)
        self.targets = node.create_publisher(JointState, '/cpg/joint_targets', qos)
        self.imu = node.create_publisher(Imu, '/imu', qos)
        self.left = node.create_publisher(WrenchStamped, '/left_foot/wrench', qos)
        self.right = node.create_publisher(WrenchStamped, '/right_foot/wrench', qos)
        self.listen = Listener(node, ['/effort_controller/commands'])
        assert wait_for_subscribers(node, [self.joints, self.targets, self.imu, self.left,
                                           self.right], 60)
        assert spin_until(node, lambda: node.count_publishers('/effort_controller/commands')
                          > 0, 60)

    @property
    def commands(self):
        return [list(m.data) for m in self.listen.messages('/effort_controller/commands')]

    def tick(self, t_ns, names=None, positions=None, velocities=None, targets=None,
             target_names=None, quaternion=None, forces=(20.0, 3.0)):
        """Publish the five inputs of one tick (the IMU: `quaternion`, default pitched
        PITCH rad, pitch rate 0.1 rad/s); wait for the command; return it."""
        names = list(JOINT_NAMES) if names is None else names
        positions = [0.05] * 10 if positions is None else positions
        velocities = [0.5] * 10 if velocities is None else velocities
        targets = [0.1, 0.3, -0.1, 0.2] if targets is None else targets
        target_names = list(CPG_JOINT_NAMES) if target_names is None else target_names
        quaternion = pitch_quaternion(PITCH) if quaternion is None else quaternion
        imu = Imu()
        o = imu.orientation
        o.x, o.y, o.z, o.w = quaternion
        imu.angular_velocity.y = PITCH_RATE
        left, right = WrenchStamped(), WrenchStamped()
        left.wrench.force.z, right.wrench.force.z = (float(f) for f in forces)
        n = len(self.commands)
        self.targets.publish(set_stamp(JointState(name=target_names, position=targets), t_ns))
        self.imu.publish(set_stamp(imu, t_ns))
        self.left.publish(set_stamp(left, t_ns))
        self.right.publish(set_stamp(right, t_ns))
        self.last_state = set_stamp(JointState(name=names, position=positions,
                                               velocity=velocities), t_ns)
        self.joints.publish(self.last_state)
        assert spin_until(self.node, lambda: len(self.commands) > n, 20), \
            f'no command for the tick at {t_ns} ns'
        assert len(self.commands) == n + 1, 'more than one command for one joint state'
        return self.commands[-1]

    def repeat_state(self):
        """Publish the last tick's joint state again, as the simulator re-publishes a state
        it got no command for."""
        self.joints.publish(self.last_state)


PITCH = 0.05
"""The trunk pitch [rad] of ControllerDriver's default IMU message."""
PITCH_RATE = 0.1
"""Its pitch rate (gyro y) [rad/s]."""


def pitch_quaternion(pitch):
    """(x, y, z, w) of a trunk pitched `pitch` rad about y."""
    return (0.0, math.sin(pitch / 2), 0.0, math.cos(pitch / 2))
