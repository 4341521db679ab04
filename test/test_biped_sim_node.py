"""biped_sim_node as a process: sync mode answers each command with one state on each of the
loop's topics (the metrics-only ones with every metrics_period-th), stamps advance by
control_period, bad commands are rejected and the node stays up."""
import re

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
    assert clocks == stamps[::10]   # metrics_period 10: ticks 0, 10, 20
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


def call(node, kind, name, request, timeout=10.0):
    client = node.create_client(kind, name)
    assert spin_until(node, client.service_is_ready, timeout), f'no service {name}'
    future = client.call_async(request)
    assert spin_until(node, future.done, timeout)
    return future.result()


def test_pause_reset_and_push(spawn, ros_node):
    from geometry_msgs.msg import Wrench
    from nav_msgs.msg import Odometry
    from std_srvs.srv import SetBool, Trigger
    spawn(NODE)
    rec = Recorder(ros_node)
    odom = []
    ros_node.create_subscription(Odometry, '/ground_truth/odom', odom.append,
                                 QoSProfile(depth=100))
    push = ros_node.create_publisher(Wrench, '/biped_sim_node/push', QoSProfile(depth=10))
    assert spin_until(ros_node, lambda: rec.count() >= 1)
    zero = Float64MultiArray(data=[0.0] * 10)

    def step(n):
        for _ in range(n):
            before = max(stamp(m) for m in rec.received['joints'])
            rec.commands.publish(zero)
            assert spin_until(ros_node, lambda: max(stamp(m) for m in rec.received['joints'])
                              > before)

    assert call(ros_node, SetBool, '/biped_sim_node/pause', SetBool.Request(data=True)).success
    rec.commands.publish(zero)
    spin_until(ros_node, lambda: False, timeout=0.5)
    assert max(stamp(m) for m in rec.received['joints']) == 0   # paused: no step
    call(ros_node, SetBool, '/biped_sim_node/pause', SetBool.Request(data=False))
    step(5)
    t_before = max(stamp(m) for m in rec.received['joints'])
    result = call(ros_node, Trigger, '/biped_sim_node/reset', Trigger.Request())
    assert result.success and 'reset' in result.message
    # sim time keeps counting up across a reset
    assert spin_until(ros_node, lambda: max(stamp(m) for m in rec.received['joints'])
                      > t_before)
    assert wait_for_subscribers(ros_node, [push])
    push.publish(Wrench())            # a zero push changes nothing
    wrench = Wrench()
    wrench.force.x = 20.0            # 20 N for the default 0.1 s: 2 N s on 2.8 kg
    push.publish(wrench)
    spin_until(ros_node, lambda: False, timeout=0.3)
    step(60)   # 60 periods after the reset: a metrics_period tick, which sends odom
    # /ground_truth/odom is sent after /joint_states: on a loaded host its reader can be
    # tens of states behind when the last joint state arrives, so wait for the last tick's
    last = max(stamp(m) for m in rec.received['joints'])
    assert spin_until(ros_node, lambda: odom and stamp(odom[-1]) >= last), 'odom behind'
    assert odom[-1].twist.twist.linear.x > 0.2


def test_realtime_mode_applies_zero_torque_after_the_command_timeout(spawn, ros_node):
    spawn(['scripts/run', 'biped_sim', 'biped_sim_node', '--ros-args', '-p', 'mode:=realtime',
           '-p', 'command_timeout:=0.1'])
    rec = Recorder(ros_node)
    command = Float64MultiArray(data=[1.0] * 10)
    rec.commands.publish(command)
    assert spin_until(ros_node, lambda: any(m.effort[0] == 1.0
                                            for m in rec.received['joints']))
    # no further command: within a few wall seconds (a loaded machine) the torque drops to 0
    assert spin_until(ros_node, lambda: list(rec.received['joints'][-1].effort) == [0.0] * 10,
                      timeout=10.0)


REALTIME_ONE_SECOND = ['scripts/run', 'biped_sim', 'biped_sim_node', '--ros-args', '-p',
                       'mode:=realtime', '-p', 'duration:=1.0', '-p', 'command_timeout:=5.0']


def stale_periods(sim, ros_node):
    """(stale, periods) from the last line of a realtime run, once it has exited 0."""
    assert spin_until(ros_node, lambda: sim.poll() is not None, timeout=60.0), 'still running'
    _, err = sim.communicate(timeout=10)
    assert sim.returncode == 0, err[-2000:]
    match = re.search(r'(\d+) of (\d+) control periods \([0-9.]+ %\) stepped without a fresh '
                      r'command \(\d+ stepped late', err)
    assert match, err[-2000:]
    return int(match.group(1)), int(match.group(2))


def test_realtime_mode_counts_the_periods_stepped_without_a_fresh_command(spawn, ros_node):
    # One command, then none: every control period after it steps on a stale command, and
    # the last line says so (the figure bench/perf.py reports for realtime mode).
    sim = spawn(REALTIME_ONE_SECOND)
    rec = Recorder(ros_node)
    rec.commands.publish(Float64MultiArray(data=[0.0] * 10))
    stale, periods = stale_periods(sim, ros_node)
    assert periods == 1000
    assert stale >= periods - 1, (stale, periods)


def test_realtime_mode_counts_commands_that_answer_the_state_as_fresh(spawn, ros_node):
    # A listener that answers every state at once: some periods at least get a fresh command
    # (the count is not simply every period).
    sim = spawn(REALTIME_ONE_SECOND)
    qos = QoSProfile(depth=100)
    commands = ros_node.create_publisher(Float64MultiArray, '/effort_controller/commands', qos)
    zero = Float64MultiArray(data=[0.0] * 10)
    ros_node.create_subscription(JointState, '/joint_states',
                                 lambda msg: commands.publish(zero), qos)
    stale, periods = stale_periods(sim, ros_node)
    assert periods == 1000
    assert stale < periods, (stale, periods)


def test_realtime_mode_reports_the_command_latency(spawn, ros_node):
    # A listener that answers every state at once: the simulator's run totals give the time
    # from a state's publication to the command, p50 and p99, well under a period's worth of
    # waiting (a command answering within the 1 s window of the measure).
    pub = ros_node.create_publisher(Float64MultiArray, '/effort_controller/commands', 10)
    ros_node.create_subscription(
        JointState, '/joint_states', lambda msg: pub.publish(Float64MultiArray(data=[0.0] * 10)),
        10)
    proc = spawn(['scripts/run', 'biped_sim', 'biped_sim_node', '--ros-args', '-p',
                  'mode:=realtime', '-p', 'duration:=1.0'])
    spin_until(ros_node, lambda: proc.poll() is not None, timeout=60.0)
    assert proc.wait(timeout=10) == 0
    log = proc.stderr.read()
    match = re.search(r'command latency \(state published to command received\) p50 ([0-9.]+) '
                      r'ms, p99 ([0-9.]+) ms over (\d+) commands', log)
    assert match, log[-2000:]
    p50, p99, count = float(match.group(1)), float(match.group(2)), int(match.group(3))
    assert 0.0 < p50 <= p99 < 1000.0
    # Up to 1000 in the second; the listener shares the cores with the rest of the suite (on
    # 2 cores with another graph test beside it, it answered 77), so only a floor is asked.
    assert count >= 20


def test_a_late_subscriber_gets_the_robot_description_and_the_fixed_frames(spawn, ros_node):
    """/robot_description and /tf_static are sent once at start, transient_local: a viewer
    that subscribes after the node has been stepping still gets them (as from
    robot_state_publisher); /tf comes with every metrics_period-th state (10), stamped like
    /joint_states."""
    from rclpy.qos import DurabilityPolicy, ReliabilityPolicy
    from std_msgs.msg import String
    from tf2_msgs.msg import TFMessage

    spawn(NODE)
    rec = Recorder(ros_node)
    tf = []
    ros_node.create_subscription(TFMessage, '/tf', tf.append, QoSProfile(depth=100))
    assert spin_until(ros_node, lambda: rec.count() >= 1 and tf), 'no first state'
    for k in range(1, 21):
        rec.commands.publish(Float64MultiArray(data=[0.0] * len(JOINT_NAMES)))
        assert spin_until(ros_node, lambda: rec.count() >= k + 1)
    assert spin_until(ros_node, lambda: len(tf) >= 3)
    latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
    description, static = [], []
    ros_node.create_subscription(String, '/robot_description', description.append, latched)
    ros_node.create_subscription(TFMessage, '/tf_static', static.append, latched)
    assert spin_until(ros_node, lambda: description and static), 'nothing for a late reader'
    assert '<robot name="biped">' in description[0].data
    assert {t.child_frame_id for t in static[0].transforms} == {'l_foot', 'r_foot', 'imu'}
    assert [stamp(m) for m in rec.received['joints']][::10] == [
        stamp(m.transforms[0]) for m in tf]
    children = {t.child_frame_id for t in tf[-1].transforms}
    assert 'trunk' in children and len(children) == 1 + len(JOINT_NAMES)
    assert tf[-1].transforms[0].header.frame_id == 'world'
