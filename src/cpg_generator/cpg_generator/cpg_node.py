"""cpg_node: the four-oscillator CPG of the thesis (eq. 5.1-5.9) as a ROS 2 node.

A thin node around :func:`cpg_generator.create_cpg` (Matsuoka or Van der Pol model). Each
/joint_states message is one update: the CPG integrates over the time since the previous
stamp (sim time, from the stamps; the first update does not integrate) with the hip and
knee angles and rates of that state as feedback, gated per leg by stance (node_support.stance:
in when the foot's normal force rises above `stance_threshold_on`, out when it falls below
`stance_threshold_off`). It publishes the joint targets theta_hat on
/cpg/joint_targets (sensor_msgs/JointState: the four `joint_names`, positions in rad,
stamped like the state it answers) and the neural state on /cpg/state (cpg_msgs/CpgState),
which nothing in the loop reads: with every `metrics_period`-th answer (the first included)
and whenever the commanded speed changes.

Modes (parameter `mode`): in sync, the joint state and both foot wrenches of one tick are
paired by stamp, so every run computes the same thing; in realtime, the newest wrenches are
used.

Bad input never reaches the CPG: a malformed joint state (a CPG joint missing or listed
twice, unequal lengths, a NaN/inf angle or rate), a NaN/inf in a foot wrench or a stamp up to
MAX_STEP_DT (1 s) before the last accepted one is rejected with a throttled error naming the
field; the CPG is not advanced and the previous targets are re-sent. A stamp gap beyond
MAX_STEP_DT either way (a stalled or restarted publisher) is not integrated: the new stamp
becomes the time base, with a throttled warning.

Readiness (parameter `ready_when_matched`, entries `/cpg/joint_targets:N`, `/cpg/state:N`):
once each of those writers has matched N readers (its own count: it sends to them from then
on), the node creates ~/ready (std_msgs/Empty, transient local), which a simulator started
with `/cpg_node/ready:0` in its `wait_for_topics` waits for (scripts/walk does), so the first
targets reach the controller and the recorder. Empty (the default): ~/ready at once.

Speed (cpg_generator.speed): with a gait table in the preset, the CPG steps with the table's
row at the commanded speed, ramped at `max_acceleration`: the `speed` parameter, the
`speed_schedule` (sim time) or a live /cmd_vel (geometry_msgs/Twist, `linear.x` [m/s]; the
other components are not supported and get a throttled warning when non-zero), the latest of
them. 0 is standing. A NaN/inf command is ignored and one outside the table's range clamped to
it, each with a throttled warning naming the value; with `command_timeout` > 0, no /cmd_vel for
that long (after one came) means speed 0 (logged once). /cpg/state says the commanded and the
ramped speed. Without a table /cmd_vel is ignored (a throttled warning says so).

Every CPG parameter of cpg_generator.params is a ROS parameter with its unit and range;
the tonic input, the feedback gains, the standing angles, the output gains and offsets and
the stance thresholds can be changed while running (`ros2 param set`), the others need a
restart (use a preset: --ros-args --params-file <preset>.yaml).
"""
from __future__ import annotations

import math
import sys

from geometry_msgs.msg import Twist, WrenchStamped
from rclpy.node import Node
from sensor_msgs.msg import JointState

from cpg_generator.factory import create_cpg
from cpg_generator.matsuoka import MAX_STEP_DT
from cpg_generator.params import (NODE_SPECS, PARAMETER_SPECS, parameter_names,
                                  validate_parameter)
from cpg_generator.speed import SPEED_SPECS, check_speed, speed_command_from_values
from cpg_generator.tick import cpg_tick
from cpg_msgs.msg import CpgState
from node_support import parameters as spec_params
from node_support.messages import WRENCH_TOPICS, non_finite, wrench_problem
from node_support.qos import create_publisher, input_qos
from node_support.executor import run_node
from node_support.spec import check
from node_support.stance import STANCE_SPECS, FeetStance, check_thresholds
from node_support.readiness import announce_ready, parse_topic_counts, writers_matched
from node_support.sync import StampPairing, stamp_ns
from node_support.throttle import ThrottledLog

INPUTS = ('joint_states', 'left_wrench', 'right_wrench')

OWN_TOPICS = ('/cpg/joint_targets', '/cpg/state')

_STANCE_SPECS = {spec.name: spec for spec in STANCE_SPECS}
_SPEED_SPECS = {spec.name: spec for spec in SPEED_SPECS}


class CpgNode(Node):
    """Integrates the CPG once per joint state and publishes its targets and state."""

    def __init__(self) -> None:
        super().__init__('cpg_node')
        specs = list(PARAMETER_SPECS.values())
        values = spec_params.declare(self, specs, validate_parameter)
        try:
            self.cpg = create_cpg(values)
        except ValueError as exc:
            raise spec_params.ParameterError(f'invalid parameters: {exc}') from exc
        self.add_on_set_parameters_callback(
            spec_params.on_set_callback(specs, self._validate_live, self._apply))

        node_values = spec_params.declare_checked(self, NODE_SPECS)
        self.joint_names = node_values['joint_names']
        if len(set(self.joint_names)) != 4:
            raise spec_params.ParameterError(
                f'joint_names={self.joint_names}: need 4 distinct names (l_hip, l_knee, '
                'r_hip, r_knee order)')
        self.mode = node_values['mode']
        self.metrics_period = node_values['metrics_period']
        self._answered = 0   # joint states answered (each /cpg/joint_targets sent)
        self._state_commanded = None   # the commanded speed the last /cpg/state said
        try:
            self.feet = FeetStance(node_values['stance_threshold_on'],
                                   node_values['stance_threshold_off'])
        except ValueError as exc:
            raise spec_params.ParameterError(str(exc)) from exc
        self.add_on_set_parameters_callback(
            spec_params.on_set_callback(STANCE_SPECS, self._validate_stance,
                                        self._apply_stance))
        speed_values = spec_params.declare_checked(self, SPEED_SPECS)
        try:
            self.speed = speed_command_from_values(speed_values, self.cpg.model)
        except ValueError as exc:
            raise spec_params.ParameterError(str(exc)) from exc
        self.add_on_set_parameters_callback(
            spec_params.on_set_callback(SPEED_SPECS, self._validate_speed, self._apply_speed))
        try:
            ready_when = parse_topic_counts(node_values['ready_when_matched'],
                                            'ready_when_matched')
        except ValueError as exc:
            raise spec_params.ParameterError(str(exc)) from exc
        unknown = [topic for topic, _ in ready_when if topic not in OWN_TOPICS]
        if unknown:
            raise spec_params.ParameterError(
                f'ready_when_matched names {unknown}: only {list(OWN_TOPICS)} are '
                'published here')

        self._pairing = StampPairing(INPUTS, primary='joint_states')
        self._index_names = None
        self._index = None
        self._last_stamp_ns = None
        self._stance = (False, False)   # of the last accepted tick, re-sent with its targets
        self._log = ThrottledLog(self.get_logger())
        self._targets_msg = JointState(name=list(self.joint_names))
        self._state_msg = CpgState(model=values['model'],
                                   oscillator_names=list(self.joint_names))

        # node_support.qos: inputs keep 100 in sync mode, the newest only in realtime mode.
        qos = input_qos(self.mode)
        self.pub_targets = create_publisher(self, JointState, '/cpg/joint_targets')
        self.pub_state = create_publisher(self, CpgState, '/cpg/state')
        self.create_subscription(JointState, '/joint_states', self._on_input('joint_states'),
                                 qos)
        self.create_subscription(WrenchStamped, '/left_foot/wrench',
                                 self._on_input('left_wrench'), qos)
        self.create_subscription(WrenchStamped, '/right_foot/wrench',
                                 self._on_input('right_wrench'), qos)
        self.create_subscription(Twist, '/cmd_vel', self._on_cmd_vel, 10)
        own = {'/cpg/joint_targets': self.pub_targets, '/cpg/state': self.pub_state}
        self._ready_when = [(own[topic], count) for topic, count in ready_when]
        self.ready_publisher = None
        self._ready_timer = self.create_timer(0.02, self._check_ready)
        self.get_logger().info(
            f'mode={self.mode} joint_names={self.joint_names} stance_threshold_on='
            f'{self.feet.thresholds[0]} N stance_threshold_off={self.feet.thresholds[1]} N '
            + ' '.join(f'{k}={v}' for k, v in values.items()))
        if self.speed is not None:
            table = self.speed.table
            self.get_logger().info(
                f'gait table: rows at {list(table.speeds)} m/s, columns '
                f'{", ".join(table.columns)}; speed={self.speed.speed} m/s speed_schedule='
                f"'{speed_values['speed_schedule']}' max_acceleration="
                f'{self.speed.max_acceleration} m/s^2 command_timeout='
                f'{self.speed.command_timeout} s')

    def _check_ready(self) -> None:
        """Until ready: whether the writers named in ready_when_matched have their readers."""
        if not writers_matched(self._ready_when):
            return
        self.destroy_timer(self._ready_timer)
        self.ready_publisher = announce_ready(self)
        self.get_logger().info('ready: ' + (', '.join(
            f'{pub.topic_name} matched {pub.get_subscription_count()} readers (>= {count})'
            for pub, count in self._ready_when) or 'nothing to wait for'))

    def _validate_live(self, name, value):
        if name not in parameter_names(self.cpg.model):
            raise ValueError(f'{name} is not a parameter of the {self.cpg.model} model')
        if self.speed is not None and name in self.speed.table.columns:
            raise ValueError(f'{name} is set by the gait table (gait_table.{name}) at every '
                             'speed; change the table in the preset')
        return validate_parameter(name, value)

    def _validate_speed(self, name, value):
        if name not in ('speed', 'max_acceleration', 'command_timeout'):
            raise ValueError(f'{name} cannot change at run time; restart with it')
        value = check(_SPEED_SPECS[name], value)
        if self.speed is None:
            raise ValueError(f'{name}: this preset has no gait table, so its speed cannot be '
                             'commanded')
        return check_speed(value, self.speed.table) if name == 'speed' else value

    def _apply_speed(self, name, value) -> None:
        if name == 'speed':
            self.speed.set_speed(value)
        else:
            setattr(self.speed, name, value)
        self.get_logger().info(f'{name} set to {value} {_SPEED_SPECS[name].unit}')

    def _on_cmd_vel(self, msg: Twist) -> None:
        """A live speed command: linear.x [m/s], checked and clamped (module docstring)."""
        if self.speed is None:
            self._log.warning('cmd_vel', 'this preset has no gait table: /cmd_vel is ignored')
            return
        others = (msg.linear.y, msg.linear.z, msg.angular.x, msg.angular.y, msg.angular.z)
        if any(value != 0.0 for value in others):
            self._log.warning('cmd_vel_other', '/cmd_vel: only linear.x (forward speed) is '
                              'supported; linear.y/z and angular.x/y/z are ignored (got '
                              f'{", ".join(f"{v:g}" for v in others)})')
        value = msg.linear.x
        if not math.isfinite(value):
            self._log.warning('cmd_vel_nan', f'/cmd_vel linear.x={value}: not finite, ignored')
            return
        clamped = self.speed.clamp(value)
        if clamped != value:
            self._log.warning('cmd_vel_range', f'/cmd_vel linear.x={value:g} m/s out of range '
                              f'[0, {self.speed.table.max_speed:g}] (the gait table): '
                              f'{clamped:g} m/s used')
        self.speed.command(clamped, self._last_stamp_ns or 0)

    def _apply(self, name, value) -> None:
        self.cpg.set_parameter(name, value)
        self.get_logger().info(f'{name} set to {value}')

    def _stance_thresholds_with(self, name, value) -> tuple[float, float]:
        on, off = self.feet.thresholds
        return (value, off) if name == 'stance_threshold_on' else (on, value)

    def _validate_stance(self, name, value):
        value = check(_STANCE_SPECS[name], value)
        check_thresholds(*self._stance_thresholds_with(name, value))
        return value

    def _apply_stance(self, name, value) -> None:
        self.feet.set_thresholds(*self._stance_thresholds_with(name, value))
        self.get_logger().info(f'{name} set to {value} N')

    def _on_input(self, name: str):
        pairing = self._pairing

        def callback(msg) -> None:
            ready = pairing.put(name, stamp_ns(msg.header.stamp), msg)
            if self.mode == 'sync':
                if ready:
                    self._update(pairing.take())
            elif name == 'joint_states' and None not in (pairing.latest('left_wrench'),
                                                         pairing.latest('right_wrench')):
                self._update({n: pairing.latest(n) for n in INPUTS})
        return callback

    def _joint_values(self, msg: JointState):
        """Angles and rates of the four CPG joints from `msg`, looked up by name.

        ValueError naming the field and the problem for a malformed message."""
        if len(msg.position) != len(msg.name) or len(msg.velocity) != len(msg.name):
            raise ValueError(f'/joint_states has {len(msg.name)} names, {len(msg.position)} '
                             f'positions, {len(msg.velocity)} velocities; expected equal')
        if msg.name != self._index_names:
            names = list(msg.name)
            missing = [j for j in self.joint_names if j not in names]
            if missing:
                raise ValueError(f'/joint_states lacks {missing} (name has {names})')
            twice = [j for j in self.joint_names if names.count(j) > 1]
            if twice:
                raise ValueError(f'/joint_states names {twice} more than once')
            self._index = [names.index(j) for j in self.joint_names]
            self._index_names = names
        angles = [msg.position[i] for i in self._index]
        rates = [msg.velocity[i] for i in self._index]
        problem = (non_finite('/joint_states', 'position', self.joint_names, angles)
                   or non_finite('/joint_states', 'velocity', self.joint_names, rates))
        if problem:
            raise ValueError(problem)
        return angles, rates

    def _wrench_force(self, inputs: dict, name: str) -> float:
        """The normal force of one foot wrench; ValueError naming a non-finite field."""
        wrench = inputs[name].wrench
        problem = wrench_problem(WRENCH_TOPICS[name], wrench)
        if problem:
            raise ValueError(problem)
        return wrench.force.z

    def _update(self, inputs: dict) -> None:
        joint_state = inputs['joint_states']
        t_ns = stamp_ns(joint_state.header.stamp)
        stance = self._stance
        try:
            force_left = self._wrench_force(inputs, 'left_wrench')
            force_right = self._wrench_force(inputs, 'right_wrench')
            angles, rates = self._joint_values(joint_state)
            dt = 0.0 if self._last_stamp_ns is None else (t_ns - self._last_stamp_ns) * 1e-9
            if -MAX_STEP_DT <= dt < 0.0:
                raise ValueError(f'/joint_states header.stamp went backwards by {-dt:.6f} s '
                                 f'(t = {t_ns * 1e-9:.6f} s)')
        except ValueError as exc:
            self._log.error('input', f'{exc}; rejected: CPG not advanced, previous targets '
                            're-sent')
            self._publish(joint_state.header.stamp, *stance)
            return
        if abs(dt) > MAX_STEP_DT:
            # a stalled or restarted publisher, or a corrupt stamp: nothing to integrate
            self._log.warning('gap', f'/joint_states header.stamp jumped by {dt:+.3f} s (more '
                              f'than {MAX_STEP_DT:g} s): the CPG is not integrated over the '
                              f'gap; its time base is now t = {t_ns * 1e-9:.6f} s')
            dt = 0.0
        timed_out = self.speed is not None and self.speed.timed_out
        try:   # the same tick as the harness's (cpg_generator.tick)
            stance, diverged = cpg_tick(self.cpg, dt, angles, rates, force_left, force_right,
                                        self.feet, self.speed, t_ns)
        except ValueError as exc:   # the core's own checks; nothing above should reach it
            self._log.error('input', f'{exc}; rejected: CPG not advanced, previous targets '
                            're-sent')
            self._publish(joint_state.header.stamp, *self._stance)
            return
        if self.speed is not None and self.speed.timed_out and not timed_out:
            self.get_logger().warning(
                f'no /cmd_vel for {self.speed.command_timeout:g} s (command_timeout) at t = '
                f'{t_ns * 1e-9:.3f} s: speed 0, standing')
        if diverged:
            self.get_logger().error(f'CPG diverged at t = {t_ns * 1e-9:.6f} s; reset to its '
                                    'initial state')
        self._last_stamp_ns = t_ns
        self._stance = stance
        self._publish(joint_state.header.stamp, *stance)

    def _publish(self, stamp, stance_left: bool, stance_right: bool) -> None:
        cpg = self.cpg
        targets = self._targets_msg
        targets.header.stamp = stamp
        targets.position = cpg.targets.tolist()
        self.pub_targets.publish(targets)
        speed = self.speed
        commanded = None if speed is None else speed.commanded
        due = self._answered % self.metrics_period == 0 or commanded != self._state_commanded
        self._answered += 1
        if not due:
            return
        self._state_commanded = commanded
        state = self._state_msg
        state.header.stamp = stamp
        state.u_extensor = cpg.u_extensor.tolist()
        state.u_flexor = cpg.u_flexor.tolist()
        state.v_extensor = cpg.v_extensor.tolist()
        state.v_flexor = cpg.v_flexor.tolist()
        state.y_extensor = cpg.y_extensor.tolist()
        state.y_flexor = cpg.y_flexor.tolist()
        state.feedback_extensor = cpg.feedback_extensor.tolist()
        state.feedback_flexor = cpg.feedback_flexor.tolist()
        state.feedback_active = [stance_left, stance_left, stance_right, stance_right]
        state.output = cpg.targets.tolist()
        state.tonic_input = float(cpg.tonic_input)
        state.frequency = float(cpg.frequency_hz)
        state.speed_commanded = speed is not None
        state.commanded_speed = 0.0 if speed is None else speed.commanded
        state.speed = 0.0 if speed is None else speed.ramped
        self.pub_state.publish(state)


def main(args=None) -> int:
    return run_node(CpgNode, 'cpg_node', args)


if __name__ == '__main__':
    sys.exit(main())
