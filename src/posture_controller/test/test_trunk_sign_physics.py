"""The trunk-term sign of eq. 5.10, checked against rigid-body physics (MuJoCo).

A body standing on one foot that is held flat on the ground (welded), the ankle an
actuated hinge about +y with the workspace's sign (positive = toe down, torque on the
foot). The body starts leaning forward; the controller's stance-ankle torque must bring
it back upright, and the thesis' trunk term taken literally in these axes must not.
"""

import math
import sys
from pathlib import Path

import numpy as np
import pytest

try:
    import posture_controller  # noqa: F401
except ImportError:  # source checkout without the package installed
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from posture_controller import (  # noqa: E402
    JOINT_NAMES, PostureController, trunk_pitch_from_quaternion, trunk_pitch_rate_from_gyro,
)

mujoco = pytest.importorskip('mujoco')

# Trunk + legs lumped into one body pivoting at the ankle: 2.7 kg, centre of mass 0.2 m
# up. The foot (0.1 kg) is the ankle's child, as in the robot, welded to the world by a
# stiff weld (a soft one lets the light foot rotate and the test loses its premise).
MODEL_XML = """
<mujoco>
  <option timestep="0.0005" gravity="0 0 -9.81"><flag contact="disable"/></option>
  <worldbody>
    <body name="body" pos="0 0 0.03">
      <freejoint name="root"/>
      <geom type="sphere" pos="0 0 0.2" size="0.03" mass="2.7"/>
      <body name="foot">
        <joint name="ankle_pitch" type="hinge" axis="0 1 0"/>
        <geom type="box" pos="0.01 0 -0.01" size="0.04 0.02 0.01" mass="0.1"/>
      </body>
    </body>
  </worldbody>
  <equality><weld body1="foot" solref="0.001 1" solimp="0.99 0.999 0.001"/></equality>
</mujoco>
"""
ANKLE = JOINT_NAMES.index('l_ankle_pitch')
INITIAL_LEAN = 0.05  # rad, forward


def simulate(ankle_torque_law, duration=1.0):
    """Body pitch history and largest foot tilt under ``ankle_torque_law(...) -> N m``."""
    model = mujoco.MjModel.from_xml_string(MODEL_XML)
    data = mujoco.MjData(model)
    # Lean the body forward about the ankle (its frame origin) and keep the foot level.
    data.qpos[3:7] = [math.cos(0.5 * INITIAL_LEAN), 0.0, math.sin(0.5 * INITIAL_LEAN), 0.0]
    data.qpos[7] = -INITIAL_LEAN
    mujoco.mj_forward(model, data)
    foot = model.body('foot').id
    pitches, foot_tilt = [], 0.0
    for _ in range(int(duration / model.opt.timestep)):
        w, x, y, z = data.qpos[3:7]
        trunk_pitch = trunk_pitch_from_quaternion(x, y, z, w)
        # A free joint's angular velocity is in the body frame, like an IMU gyro.
        trunk_rate = trunk_pitch_rate_from_gyro(x, y, z, w, *data.qvel[3:6])
        data.qfrc_applied[6] = ankle_torque_law(trunk_pitch, trunk_rate, data.qpos[7],
                                                data.qvel[6])
        mujoco.mj_step(model, data)
        pitches.append(trunk_pitch)
        w, x, y, z = data.xquat[foot]
        foot_tilt = max(foot_tilt, abs(trunk_pitch_from_quaternion(x, y, z, w)))
        if abs(trunk_pitch) > 1.0:
            break
    return np.array(pitches), foot_tilt


def controller_law():
    controller = PostureController()
    positions, velocities, targets = np.zeros(10), np.zeros(10), np.zeros(4)

    def law(trunk_pitch, trunk_rate, ankle, ankle_rate):
        positions[ANKLE], velocities[ANKLE] = ankle, ankle_rate
        torques = controller.compute(positions, velocities, targets, trunk_pitch, trunk_rate,
                                     left_normal_force=27.0, right_normal_force=0.0)
        assert controller.left_in_stance
        return torques[ANKLE]
    return law


def test_derived_sign_brings_a_forward_lean_back_upright():
    pitches, foot_tilt = simulate(controller_law())
    assert foot_tilt < 1e-3  # the premise: the stance foot stays flat
    assert pitches[0] == pytest.approx(INITIAL_LEAN, rel=1e-6)
    assert np.all(np.abs(pitches) < 1.5 * INITIAL_LEAN)
    assert abs(pitches[-1]) < 0.2 * INITIAL_LEAN
    # The first response to the forward lean is backward (pitch decreasing).
    assert pitches[200] < pitches[0]


def test_thesis_sign_taken_literally_falls():
    def literal(trunk_pitch, trunk_rate, ankle, ankle_rate):
        level = -trunk_pitch
        torque = (50.0 * (level - ankle) + 1.0 * (0.0 - ankle_rate)
                  + 25.0 * (0.0 - trunk_pitch) + 1.0 * (0.0 - trunk_rate))
        return float(np.clip(torque, -5.0, 5.0))

    pitches, _ = simulate(literal)
    assert pitches.max() > 10.0 * INITIAL_LEAN
    assert len(pitches) * 0.0005 < 0.6  # falls past 1 rad well within 0.6 s
