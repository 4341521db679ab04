"""posture_controller_node: the only writer of effort commands.

A thin node around :class:`posture_controller.PostureController`: it looks joints up by
name in every message, converts messages to arrays, calls the core and publishes one
`std_msgs/Float64MultiArray` per received joint state, in the order of its `joints`
parameter (so it can drive a ros2_control JointGroupEffortController unchanged).

Modes (parameter `mode`):
- sync: the inputs of tick t (joint state, CPG targets, IMU, both foot wrenches) are paired
  by stamp; the command is computed when all five carry the same stamp. If they do not all
  arrive within `sync_wait_timeout` wall-clock seconds (e.g. the CPG node died), the safe
  output answers the joint state, so the simulator keeps stepping. With
  `target_lag_periods` N > 0 the targets are those of the state N ticks before (the first
  state's until there is one; node_support.sync): with 1, cpg_node computes the targets of
  tick t while this node answers tick t with those of t - 1, so a tick is two hops (simulator
  -> controller -> simulator) instead of three, and the run is still deterministic
  (gait_eval --target-lag-periods 1 computes the same).
- realtime: each joint state is answered with the newest other inputs; any of them older
  than `input_timeout` (sim time, from the stamps) gives the safe output.

In sync mode the wait starts with the first copy of a new stamp; the copies the simulator
re-publishes while it waits for an answer do not restart it. A copy that comes more than
`sync_wait_timeout` after the tick was answered says the answer never arrived (a restarted
controller's writer not yet matched by the simulator's reader when it answered): the same
command is sent again, or the loop would wait forever. A copy that crossed the answer (it
comes within `sync_wait_timeout`) is not answered twice, which would step the simulator once
more on an old command.

The safe output is joint damping only (see PostureController.safe_output). A malformed input
(joint state lacking a joint, unequal lengths, NaN/inf values, a stamp before the previous
one; CPG targets likewise; a zero, non-finite or non-unit IMU quaternion; a NaN/inf wrench
field) is rejected with a throttled error naming the field and answered with the safe output;
stalls are warned about (throttled); no NaN ever reaches the command.
"""
from __future__ import annotations

import sys
import time

import numpy as np
from geometry_msgs.msg import WrenchStamped
from rclpy.node import Node
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import Float64MultiArray

from node_support import parameters as spec_params
from node_support.messages import WRENCH_TOPICS, non_finite, wrench_problem
from node_support.qos import create_publisher, input_qos
from node_support.executor import run_node
from node_support.sync import StampPairing, stamp_ns
from node_support.throttle import ThrottledLog
from posture_controller import (CPG_JOINT_NAMES, JOINT_NAMES, PARAMETER_SPECS, JointIndexCache,
                                PostureController, PostureControllerParams,
                                trunk_angles_from_imu, validate_parameter)
from posture_controller.parameters import NODE_SPECS

INPUTS = ('joint_states', 'targets', 'imu', 'left_wrench', 'right_wrench')



class PostureControllerNode(Node):
    """Subscribes to the robot state and the CPG targets, publishes joint efforts."""

    def __init__(self) -> None:
        super().__init__('posture_controller_node')
        values = spec_params.declare(self, PARAMETER_SPECS, validate_parameter)
        try:
            self.controller = PostureController(PostureControllerParams.from_dict(values))
        except ValueError as exc:  # cross-checks, e.g. stance_threshold_off <= _on
            raise spec_params.ParameterError(f'invalid parameters: {exc}') from exc
        self.add_on_set_parameters_callback(spec_params.on_set_callback(
            PARAMETER_SPECS, self._validate_live, self.controller.set_parameter))

        node_values = spec_params.declare_checked(self, NODE_SPECS)
        self.joints = node_values['joints']
        unknown = [j for j in self.joints if j not in JOINT_NAMES]
        if unknown or len(set(self.joints)) != len(self.joints) or not self.joints:
            raise spec_params.ParameterError(
                f'joints={self.joints}: each must be one of {list(JOINT_NAMES)}, no repeats')
        self.mode = node_values['mode']
        self.input_timeout_ns = int(1e9 * node_values['input_timeout'])
        self.sync_wait_timeout = node_values['sync_wait_timeout']

        self._out_index = np.array([JOINT_NAMES.index(j) for j in self.joints])
        self._state_index = JointIndexCache(JOINT_NAMES)
        self._target_index = JointIndexCache(CPG_JOINT_NAMES)
        self._positions = np.zeros(len(JOINT_NAMES))
        self._velocities = np.zeros(len(JOINT_NAMES))
        self._targets = np.zeros(len(CPG_JOINT_NAMES))
        self._command = Float64MultiArray()
        lag = node_values['target_lag_periods'] if self.mode == 'sync' else 0
        if lag != node_values['target_lag_periods']:
            self.get_logger().warning(
                f"target_lag_periods={node_values['target_lag_periods']} is for sync mode; "
                'realtime mode answers with the newest targets')
        self._pairing = StampPairing(INPUTS, primary='joint_states', lagged=('targets',),
                                     lag=lag)
        self._waiting_since = None
        self._last_state_ns = None
        self._computed_ns = None   # the stamp of the newest state given to the controller
        self._answered_ns = None   # sync: the tick the newest command answered ...
        self._answered_at = 0.0    # ... and when it was sent (wall clock)
        self._log = ThrottledLog(self.get_logger())

        # node_support.qos: inputs keep 100 in sync mode, the newest only in realtime mode.
        qos = input_qos(self.mode)
        self.publisher = create_publisher(self, Float64MultiArray, '/effort_controller/commands')
        self.create_subscription(JointState, '/joint_states', self._on_joint_state, qos)
        self.create_subscription(JointState, '/cpg/joint_targets',
                                 self._on_input('targets'), qos)
        self.create_subscription(Imu, '/imu', self._on_input('imu'), qos)
        self.create_subscription(WrenchStamped, '/left_foot/wrench',
                                 self._on_input('left_wrench'), qos)
        self.create_subscription(WrenchStamped, '/right_foot/wrench',
                                 self._on_input('right_wrench'), qos)
        if self.mode == 'sync':
            self.create_timer(0.1, self._check_sync_wait)
        self.get_logger().info(
            f'mode={self.mode} target_lag_periods={lag} joints={self.joints} ' + ' '.join(
                f'{k}={v:g}' for k, v in self.controller.params.to_dict().items()))

    # -------------------------------------------------------------- parameters

    def _validate_live(self, name, value):
        """Validate one value and the whole parameter set it would make."""
        value = validate_parameter(name, value)
        self.controller.params.replace(**{name: value})  # cross-checks, e.g. thresholds
        return value

    # -------------------------------------------------------------- inputs

    def _on_input(self, name: str):
        pairing = self._pairing

        def callback(msg) -> None:
            if pairing.put(name, stamp_ns(msg.header.stamp), msg) and self.mode == 'sync':
                self._answer(pairing.take())
        return callback

    def _on_joint_state(self, msg: JointState) -> None:
        tick = stamp_ns(msg.header.stamp)
        previous, self._last_state_ns = self._last_state_ns, tick
        if previous is not None and tick < previous:
            # rejected; the next state is compared with this one, so a restarted simulator
            # (stamps from 0 again) costs one tick of safe output, not the rest of the run
            self._log.error('stamp', f'/joint_states header.stamp went backwards by '
                            f'{(previous - tick) * 1e-9:.6f} s (t = {tick * 1e-9:.6f} s); '
                            'rejected: safe output')
            self._publish_safe(msg)
            return
        ready = self._pairing.put('joint_states', tick, msg)
        if self.mode == 'sync':
            if ready:
                self._answer(self._pairing.take())
            elif tick != previous:
                # a new tick: wait for its other inputs. A re-published copy of the same
                # state (the simulator waiting for an answer) does not restart the wait,
                # or a missing CPG would never be answered.
                self._waiting_since = time.monotonic()
            elif (tick == self._answered_ns
                  and time.monotonic() - self._answered_at > self.sync_wait_timeout):
                self._log.warning('resend', f'the state of t = {tick * 1e-9:.6f} s came again '
                                  f'more than {self.sync_wait_timeout:g} s after it was '
                                  'answered: the answer was lost; sent again')
                self._send()
            return
        # realtime: answer now with the newest of everything else
        inputs = {name: self._pairing.latest(name) for name in INPUTS}
        stale = [name for name in INPUTS[1:]
                 if inputs[name] is None
                 or tick - self._pairing.stamp(name) > self.input_timeout_ns]
        if stale:
            self._log.warning('stale', f'inputs missing or older than '
                              f'{self.input_timeout_ns * 1e-9:g} s: {stale}; safe output '
                              '(damping only)')
            self._publish_safe(msg)
            return
        self._answer(inputs)

    def _check_sync_wait(self) -> None:
        """Sync mode: answer a joint state whose tick never completed with the safe output."""
        if self._waiting_since is None or self._pairing.ready():
            return
        if time.monotonic() - self._waiting_since < self.sync_wait_timeout:
            return
        self._log.warning('sync', f'no complete tick for {self.sync_wait_timeout:g} s; missing '
                          f'{self._pairing.missing()}; answering with the safe output')
        self._waiting_since = None
        self._pairing.skip()
        self._publish_safe(self._pairing.latest('joint_states'))

    # -------------------------------------------------------------- output

    def _read_joint_state(self, msg: JointState) -> bool:
        """Fill positions and velocities from `msg` by name; False (and an error) if unusable.

        Non-finite values are copied too (the safe output brakes only the finite rates)."""
        try:
            index = self._state_index.lookup(msg.name)
        except ValueError as exc:
            self._log.error('names', f'/joint_states: {exc}; rejected: safe output')
            return False
        if len(msg.position) != len(msg.name) or len(msg.velocity) != len(msg.name):
            self._log.error('lengths', f'/joint_states: {len(msg.name)} names but '
                            f'{len(msg.position)} positions and {len(msg.velocity)} velocities; '
                            'expected equal lengths; rejected: safe output')
            return False
        self._positions[:] = np.take(msg.position, index)
        self._velocities[:] = np.take(msg.velocity, index)
        return True

    def _wrench_problem(self, inputs: dict) -> str | None:
        for name, topic in WRENCH_TOPICS.items():
            problem = wrench_problem(topic, inputs[name].wrench)
            if problem:
                return problem
        return None

    def _answer(self, inputs: dict) -> None:
        self._waiting_since = None
        joint_state = inputs['joint_states']
        if not self._read_joint_state(joint_state):
            self._publish_torques(self.controller.safe_output(None))
            return
        problem = (non_finite('/joint_states', 'position', JOINT_NAMES, self._positions)
                   or non_finite('/joint_states', 'velocity', JOINT_NAMES,
                                       self._velocities))
        if problem:
            self._reject('state', problem)
            return
        targets = inputs['targets']
        try:
            index = self._target_index.lookup(targets.name)
            if len(targets.position) != len(targets.name):
                raise ValueError(f'{len(targets.name)} names but {len(targets.position)} '
                                 'positions')
            self._targets[:] = np.take(targets.position, index)
        except ValueError as exc:
            self._reject('targets', f'/cpg/joint_targets: {exc}')
            return
        problem = non_finite('/cpg/joint_targets', 'position', CPG_JOINT_NAMES,
                                   self._targets)
        if problem:
            self._reject('target_values', problem)
            return
        imu = inputs['imu']
        q, w = imu.orientation, imu.angular_velocity
        try:   # the same conversion as the harness's
            pitch, pitch_rate, yaw = trunk_angles_from_imu(q.x, q.y, q.z, q.w, w.x, w.y, w.z)
        except ValueError as exc:
            self._reject('imu', f'/imu: {exc}')
            return
        problem = self._wrench_problem(inputs)
        if problem:
            self._reject('wrench', problem)
            return
        # the time since the previous state computed (as the harness: 0 for the first)
        tick = stamp_ns(joint_state.header.stamp)
        dt_ns = 0 if self._computed_ns is None else tick - self._computed_ns
        self._computed_ns = tick
        torques = self.controller.compute(
            self._positions, self._velocities, self._targets, pitch, pitch_rate,
            inputs['left_wrench'].wrench.force.z, inputs['right_wrench'].wrench.force.z, yaw,
            dt_ns)
        if self.controller.last_fault:
            self._log.warning('fault', f'{self.controller.last_fault}')
        self._publish_torques(torques)

    def _reject(self, key: str, problem: str) -> None:
        """A malformed input of this tick: a throttled error, the safe output (damping)."""
        self._log.error(key, f'{problem}; rejected: safe output (damping only)')
        self._publish_torques(self.controller.safe_output(self._velocities))

    def _publish_safe(self, joint_state: JointState | None) -> None:
        if joint_state is not None and self._read_joint_state(joint_state):
            self._publish_torques(self.controller.safe_output(self._velocities))
        else:
            self._publish_torques(self.controller.safe_output(None))

    def _publish_torques(self, torques: np.ndarray) -> None:
        self._command.data = torques[self._out_index].tolist()
        self._answered_ns = self._last_state_ns
        self._send()

    def _send(self) -> None:
        self._answered_at = time.monotonic()
        self.publisher.publish(self._command)


def main(args=None) -> int:
    return run_node(PostureControllerNode, 'posture_controller_node', args)


if __name__ == '__main__':
    sys.exit(main())
