"""posture_controller_node as a process: one command per joint state, joints by name,
safe output on bad input, validated parameters."""
import math
import random
import subprocess

import pytest
from drivers import MS, PITCH, PITCH_RATE, ControllerDriver, pitch_quaternion
from ros_helpers import set_parameters, spin_until
from rclpy.parameter import Parameter

from posture_controller import (JOINT_NAMES, PostureController,
                                trunk_pitch_from_quaternion, trunk_pitch_rate_from_gyro)

NODE = ['scripts/run', 'posture_controller', 'posture_controller_node']


FORCES = (20.0, 5.0)


def reference_torques(positions, velocities, targets):
    """The core's output for the same inputs (ControllerDriver's IMU, FORCES), in JOINT_NAMES
    order."""
    ctl = PostureController()
    q = pitch_quaternion(PITCH)
    return list(ctl.compute(positions, velocities, targets,
                            trunk_pitch_from_quaternion(*q),
                            trunk_pitch_rate_from_gyro(*q, 0.0, PITCH_RATE, 0.0), *FORCES))


@pytest.fixture
def controller(spawn):
    proc = spawn(NODE)
    yield proc
    assert proc.poll() is None, f'controller died: {proc.stderr.read()}'


def test_answers_each_joint_state_with_one_command_equal_to_the_core(controller, ros_node):
    driver = ControllerDriver(ros_node)
    rng = random.Random(3)
    positions = [rng.uniform(-0.3, 0.3) for _ in JOINT_NAMES]
    velocities = [rng.uniform(-1, 1) for _ in JOINT_NAMES]
    targets = [0.2, 0.4, -0.1, 0.3]
    # shuffled order and an extra joint: the node must look joints up by name
    order = list(range(len(JOINT_NAMES)))
    rng.shuffle(order)
    names = [JOINT_NAMES[i] for i in order] + ['head_pan']
    for tick in range(1, 6):
        driver.tick(tick * MS, names, [positions[i] for i in order] + [9.0],
                    [velocities[i] for i in order] + [9.0], targets, forces=FORCES)
    spin_until(ros_node, lambda: False, timeout=0.3)
    assert len(driver.commands) == 5
    expected = reference_torques(positions, velocities, targets)
    # the first tick builds up stance hysteresis just like the reference: compare it
    assert driver.commands[0] == pytest.approx(expected, abs=1e-12)
    for command in driver.commands:
        assert len(command) == len(JOINT_NAMES)


def test_missing_joint_and_nan_give_finite_safe_output(controller, ros_node):
    driver = ControllerDriver(ros_node)
    names = list(JOINT_NAMES[:-1])  # r_ankle_roll missing
    driver.tick(1 * MS, names, [0.0] * 9, [1.0] * 9, [0, 0, 0, 0], forces=FORCES)
    assert driver.commands[0] == [0.0] * len(JOINT_NAMES)
    velocities = [0.5] * len(JOINT_NAMES)
    positions = [0.0] * len(JOINT_NAMES)
    positions[2] = math.nan
    driver.tick(2 * MS, JOINT_NAMES, positions, velocities, [0, 0, 0, 0], forces=FORCES)
    safe = driver.commands[1]
    assert all(math.isfinite(v) for v in safe)
    assert safe == pytest.approx([-0.2 * 0.5] * len(JOINT_NAMES))  # damping only
    driver.tick(3 * MS, JOINT_NAMES, [0.0] * 10, velocities, [0, 0, 0, 0],
                quaternion=(0.0, 0.0, 0.0, 0.0), forces=FORCES)
    assert driver.commands[2] == pytest.approx([-0.1] * len(JOINT_NAMES))


def test_output_order_follows_the_joints_parameter(spawn, ros_node):
    joints = ['r_knee', 'l_knee']
    spawn(NODE + ['--ros-args', '-p', f'joints:=[{",".join(joints)}]'])
    driver = ControllerDriver(ros_node)
    positions = [0.0] * len(JOINT_NAMES)
    targets = [0.0, 0.3, 0.0, 0.2]  # l_knee target 0.3, r_knee 0.2
    driver.tick(1 * MS, JOINT_NAMES, positions, [0.0] * 10, targets, forces=FORCES)
    full = reference_torques(positions, [0.0] * 10, targets)
    assert driver.commands[0] == pytest.approx(
        [full[JOINT_NAMES.index('r_knee')], full[JOINT_NAMES.index('l_knee')]])


def test_live_parameter_change_is_validated(controller, ros_node):
    results = set_parameters(ros_node, 'posture_controller_node',
                             [Parameter('knee_kp', value=40.0)])
    assert results[0].successful
    driver = ControllerDriver(ros_node)
    driver.tick(1 * MS, JOINT_NAMES, [0.0] * 10, [0.0] * 10, [0.0, 0.1, 0.0, 0.0])
    assert driver.commands[0][JOINT_NAMES.index('l_knee')] == pytest.approx(40.0 * 0.1)
    bad = set_parameters(ros_node, 'posture_controller_node',
                         [Parameter('knee_kp', value=-5.0)])
    assert not bad[0].successful and 'knee_kp' in bad[0].reason
    driver.tick(2 * MS, JOINT_NAMES, [0.0] * 10, [0.0] * 10, [0.0, 0.1, 0.0, 0.0])
    assert driver.commands[1][JOINT_NAMES.index('l_knee')] == pytest.approx(40.0 * 0.1)


def test_out_of_range_start_up_parameter_exits_non_zero_naming_it(ros_env):
    proc = subprocess.run(NODE + ['--ros-args', '-p', 'hip_kp:=-3.0'], env=ros_env,
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode != 0
    assert 'hip_kp' in proc.stderr and '-3.0' in proc.stderr

