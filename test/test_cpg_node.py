"""cpg_node as a process: one target message per joint state and a CpgState with every
metrics_period-th, live parameter changes validated."""
import math
import signal

from drivers import MS, CpgDriver, stamp_ns
from geometry_msgs.msg import Twist
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile
from ros_helpers import get_parameter, set_parameters, spin_until, wait_for_subscribers
from sensor_msgs.msg import JointState

from cpg_generator.params import load_params_file, preset_path
from cpg_generator.speed import table_from_values
from cpg_msgs.msg import CpgState
from node_support.joints import CPG_JOINT_NAMES

NODE = ['scripts/run', 'cpg_generator', 'cpg_node']
JOINTS = list(CPG_JOINT_NAMES)


def test_publishes_targets_per_joint_state_and_its_state_every_metrics_period(spawn,
                                                                             ros_node):
    spawn(NODE + ['--ros-args', '-p', 'w_extensor_flexor:=2.6'])   # metrics_period 10
    driver = CpgDriver(ros_node)
    for k in range(50):  # one tick in flight at a time, as the simulator does in sync mode
        driver.tick(k * MS, forces=(20.0, 0.0))
    spin_until(ros_node, lambda: False, timeout=0.3)
    assert len(driver.targets) == 50
    assert [stamp_ns(m) for m in driver.states] == [k * MS for k in range(0, 50, 10)]
    last = driver.states[-1]
    assert last.model == 'matsuoka'
    assert list(last.oscillator_names) == JOINTS
    for field in ('u_extensor', 'u_flexor', 'v_extensor', 'v_flexor', 'y_extensor',
                  'y_flexor', 'feedback_extensor', 'feedback_flexor', 'output'):
        values = list(getattr(last, field))
        assert len(values) == 4 and all(math.isfinite(v) for v in values), field
    assert list(last.feedback_active) == [True, True, False, False]
    assert last.tonic_input == 5.0
    # the neural state moved (the first update does not integrate, the rest do)
    assert list(driver.states[0].u_extensor) != list(last.u_extensor)
    assert [stamp_ns(m) for m in driver.targets] == [k * MS for k in range(50)]
    assert list(driver.targets[-1].name) == JOINTS
    assert list(driver.targets[40].position) == list(last.output)


def test_live_parameter_changes_and_rejections(spawn, ros_node):
    spawn(NODE + ['--ros-args', '-p', 'metrics_period:=1'])   # a /cpg/state per answer
    driver = CpgDriver(ros_node, state_per_answer=True)
    ok = set_parameters(ros_node, 'cpg_node', [Parameter('tonic_input', value=6.0)])
    assert ok[0].successful
    driver.tick(0)
    assert driver.states[-1].tonic_input == 6.0
    bad = set_parameters(ros_node, 'cpg_node', [Parameter('tonic_input', value=-1.0)])
    assert not bad[0].successful and 'tonic_input' in bad[0].reason
    assert get_parameter(ros_node, 'cpg_node', 'tonic_input') == 6.0
    read_only = set_parameters(ros_node, 'cpg_node', [Parameter('tau_membrane', value=0.2)])
    assert not read_only[0].successful
    # the stance rule's thresholds (node_support.stance), checked together
    assert list(driver.states[-1].feedback_active) == [True] * 4      # 20 N on both feet
    crossed = set_parameters(ros_node, 'cpg_node', [Parameter('stance_threshold_off', value=9.0)])
    assert not crossed[0].successful
    assert 'stance_threshold_off=9.0 out of range [0.0, stance_threshold_on=5.0]' in \
        crossed[0].reason
    for name, value in (('stance_threshold_on', 30.0), ('stance_threshold_off', 25.0)):
        assert set_parameters(ros_node, 'cpg_node', [Parameter(name, value=value)])[0].successful
    driver.tick(MS)                                                   # 20 N < 25 N: swing
    assert list(driver.states[-1].feedback_active) == [False] * 4


def test_ready_appears_only_once_its_writers_have_matched_the_readers(spawn, ros_node):
    """ready_when_matched: /cpg_node/ready is created once /cpg/state's writer matched 1
    reader (the test's, created after the node is up), not before."""
    proc = spawn(NODE + ['--ros-args', '-p', "ready_when_matched:=['/cpg/state:1']"])
    assert spin_until(ros_node, lambda: ros_node.count_publishers('/cpg/state') > 0, 60)
    assert not spin_until(ros_node, lambda: ros_node.count_publishers('/cpg_node/ready') > 0,
                          1.5), 'ready before any reader of /cpg/state'
    ros_node.create_subscription(CpgState, '/cpg/state', lambda m: None, QoSProfile(depth=10))
    assert spin_until(ros_node, lambda: ros_node.count_publishers('/cpg_node/ready') > 0, 30)
    assert proc.poll() is None



def test_realtime_mode_answers_a_burst_from_the_newest_state(spawn, ros_node):
    # A realtime node slower than its inputs must not work through a backlog: its inputs
    # keep the newest message only (node_support.qos), so a burst of 1000 states published
    # faster than the node can answer them (publishing takes ~30 us, an answer 0.2-0.5 ms)
    # gets answers that skip states, the last one for the newest state. With sync mode's
    # depth of 100 the node would end the burst answering its last 100 states one by one (a
    # run of 100 consecutive stamps); how many answers the skipping gives depends on the
    # executor's speed (about 100 with the EventsExecutor).
    spawn(NODE + ['--ros-args', '-p', 'mode:=realtime'])
    driver = CpgDriver(ros_node)
    for _ in range(50):   # the wrenches first; realtime pairs a joint state with the newest
        driver.send(0)
        if spin_until(ros_node, lambda: len(driver.targets) >= 1, timeout=0.2):
            break
    assert driver.targets, 'no answer to a whole tick'
    spin_until(ros_node, lambda: False, timeout=0.2)
    before = len(driver.targets)
    burst = 1000
    for k in range(1, burst + 1):
        js = JointState(name=JOINTS, position=[0.1, 0.2, -0.1, 0.2], velocity=[0.0] * 4)
        js.header.stamp.sec, js.header.stamp.nanosec = divmod(k * MS, 1_000_000_000)
        driver.joints.publish(js)
    assert spin_until(ros_node, lambda: stamp_ns(driver.targets[-1]) == burst * MS,
                      timeout=30.0)
    spin_until(ros_node, lambda: False, timeout=0.5)
    answers = [stamp_ns(m) for m in driver.targets[before:] if stamp_ns(m) > 0]
    assert answers == sorted(answers)
    assert len(answers) < burst // 2, f'{len(answers)} answers to a burst of {burst}'
    # A backlog of sync mode's depth ends the burst with 100 states answered one by one; a
    # run of a few tens happens without one whenever the publishing test is descheduled for a
    # few ms (21 seen on 2 busy cores once /cpg/state went out with every 10th answer only).
    consecutive = longest = 0
    for a, b in zip(answers, answers[1:]):
        consecutive = consecutive + 1 if b - a == MS else 0
        longest = max(longest, consecutive)
    assert longest < 50, f'{longest + 1} consecutive states answered one by one: a backlog'



def _speeds(driver):
    return driver.states[-1].commanded_speed, driver.states[-1].speed


def test_cmd_vel_commands_the_speed_bad_values_do_not_and_the_timeout_stands(spawn, ros_node):
    """/cmd_vel on a preset with a gait table: linear.x is the command (ramped), NaN is
    ignored, a value past the table's range clamped, other components warned about; with
    command_timeout, no command for that long is speed 0."""
    preset = preset_path('default')
    table = table_from_values(load_params_file(preset)['cpg_node'], 'matsuoka')
    proc = spawn(NODE + ['--ros-args', '--params-file', str(preset), '-p',
                         'command_timeout:=0.5', '-p', 'max_acceleration:=1.0',
                         '-p', 'metrics_period:=1'])
    driver = CpgDriver(ros_node, state_per_answer=True)
    cmd_vel = ros_node.create_publisher(Twist, '/cmd_vel', 10)
    assert wait_for_subscribers(ros_node, [cmd_vel], 60)
    driver.tick(0)
    nominal = load_params_file(preset)['cpg_node']['speed']
    assert driver.states[-1].speed_commanded and _speeds(driver) == (nominal, nominal)

    def command(x, t_ns, **other):
        msg = Twist()
        msg.linear.x = x
        for name, value in other.items():
            setattr(msg.angular if name.startswith('angular') else msg.linear,
                    name.split('_')[1], value)
        cmd_vel.publish(msg)
        spin_until(ros_node, lambda: False, timeout=0.3)
        driver.tick(t_ns)

    command(0.05, 10 * MS)
    assert driver.states[-1].commanded_speed == 0.05
    command(math.nan, 20 * MS)
    assert driver.states[-1].commanded_speed == 0.05
    command(9.0, 30 * MS, angular_z=0.4)
    assert driver.states[-1].commanded_speed == table.max_speed
    command(-1.0, 40 * MS)
    assert _speeds(driver)[0] == 0.0
    command(0.1, 50 * MS)   # it arrived after the state of 40 ms: its time (sim time)
    for k in range(6, 70):                  # 1 m/s^2 ramp: 0.1 m/s within 0.1 s
        driver.tick(k * 10 * MS)
        if k * 10 * MS - 40 * MS <= 500 * MS:
            assert driver.states[-1].commanded_speed == 0.1, k
    assert _speeds(driver) == (0.0, 0.0)    # 0.5 s after the last /cmd_vel: standing
    too_fast = set_parameters(ros_node, 'cpg_node', [Parameter('speed', value=0.9)])
    assert not too_fast[0].successful
    assert f'speed 0.9 m/s out of range [0, {table.max_speed:g}]' in too_fast[0].reason
    assert set_parameters(ros_node, 'cpg_node', [Parameter('speed', value=0.1)])[0].successful
    driver.tick(70 * 10 * MS)
    assert driver.states[-1].commanded_speed == 0.1
    assert proc.poll() is None
    proc.send_signal(signal.SIGINT)
    log = ''.join(proc.communicate(timeout=30))
    assert 'linear.x=nan: not finite, ignored' in log
    assert f'linear.x=9 m/s out of range [0, {table.max_speed:g}]' in log
    assert 'only linear.x (forward speed) is supported' in log
    assert 'no /cmd_vel for 0.5 s (command_timeout)' in log


def test_a_preset_without_a_table_ignores_cmd_vel_and_says_so(spawn, ros_node):
    proc = spawn(NODE + ['--ros-args', '-p', 'metrics_period:=1'])
    driver = CpgDriver(ros_node, state_per_answer=True)
    driver.tick(0)
    assert not driver.states[-1].speed_commanded and _speeds(driver) == (0.0, 0.0)
    bad = set_parameters(ros_node, 'cpg_node', [Parameter('speed', value=0.1)])
    assert not bad[0].successful and 'no gait table' in bad[0].reason
    assert proc.poll() is None
