"""Trunk pitch from the IMU quaternion and pitch rate from the gyro."""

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
    trunk_pitch_from_quaternion, trunk_pitch_rate_from_gyro, trunk_yaw_from_quaternion,
)


def quat_multiply(a, b):
    """Hamilton product of (x, y, z, w) quaternions."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz)


def axis_angle(axis, angle):
    s = math.sin(0.5 * angle)
    return (axis[0] * s, axis[1] * s, axis[2] * s, math.cos(0.5 * angle))


def from_yaw_pitch_roll(yaw, pitch, roll):
    """R = Rz(yaw) Ry(pitch) Rx(roll) as an (x, y, z, w) quaternion."""
    return quat_multiply(quat_multiply(axis_angle((0, 0, 1), yaw), axis_angle((0, 1, 0), pitch)),
                         axis_angle((1, 0, 0), roll))


def rotate(q, v):
    """Rotate vector v by unit quaternion q."""
    x, y, z, w = q
    vx, vy, vz, _ = quat_multiply(quat_multiply(q, (v[0], v[1], v[2], 0.0)), (-x, -y, -z, w))
    return np.array([vx, vy, vz])


def test_pure_pitch_about_y():
    for angle in (-1.2, -0.3, 0.0, 0.05, 0.7):
        assert trunk_pitch_from_quaternion(*axis_angle((0, 1, 0), angle)) == pytest.approx(angle)


def test_positive_pitch_means_front_down_leaning_forward():
    q = axis_angle((0, 1, 0), 0.2)
    assert rotate(q, (1.0, 0.0, 0.0))[2] < 0.0  # the front (x axis) goes down
    assert rotate(q, (0.0, 0.0, 1.0))[0] > 0.0  # the trunk's up axis tips forward
    assert trunk_pitch_from_quaternion(*q) > 0.0


def test_pitch_of_combined_yaw_pitch_roll():
    for yaw, pitch, roll in [(0.8, 0.3, -0.2), (-2.5, -0.6, 0.4), (3.0, 1.1, 2.0)]:
        q = from_yaw_pitch_roll(yaw, pitch, roll)
        assert trunk_pitch_from_quaternion(*q) == pytest.approx(pitch)
        # Independent check: the body x axis' world z component is -sin(pitch).
        assert math.sin(trunk_pitch_from_quaternion(*q)) == pytest.approx(
            -rotate(q, (1.0, 0.0, 0.0))[2])


def test_roll_or_yaw_alone_gives_zero_pitch():
    assert trunk_pitch_from_quaternion(*axis_angle((1, 0, 0), 0.4)) == pytest.approx(0.0)
    assert trunk_pitch_from_quaternion(*axis_angle((0, 0, 1), 2.0)) == pytest.approx(0.0)


def test_gimbal_lock_stays_in_range():
    q = axis_angle((0, 1, 0), 0.5 * math.pi)
    assert trunk_pitch_from_quaternion(*q) == pytest.approx(0.5 * math.pi)
    assert trunk_pitch_from_quaternion(*[1.0000001 * c for c in q]) == pytest.approx(
        0.5 * math.pi)


def test_near_unit_quaternion_is_normalised():
    q = from_yaw_pitch_roll(0.3, -0.4, 0.1)
    for scale in (0.991, 0.999, 1.009, -1.0, -1.009):
        assert trunk_pitch_from_quaternion(*[scale * c for c in q]) == pytest.approx(-0.4)


@pytest.mark.parametrize('scale', [1e-3, 0.5, 0.989, 1.011, 7.0, -2.0])
def test_non_unit_quaternion_raises_naming_its_norm(scale):
    q = [scale * c for c in from_yaw_pitch_roll(0.3, -0.4, 0.1)]
    with pytest.raises(ValueError, match=f'has norm {abs(scale):.6g}; expected a unit'):
        trunk_pitch_from_quaternion(*q)
    with pytest.raises(ValueError, match='expected a unit quaternion'):
        trunk_pitch_rate_from_gyro(*q, 0.0, 0.0, 0.0)


@pytest.mark.parametrize('q', [(0.0, 0.0, 0.0, 0.0), (1e-9, 0.0, 0.0, 0.0),
                               (math.nan, 0.0, 0.0, 1.0), (0.0, math.inf, 0.0, 1.0)])
def test_bad_quaternion_raises(q):
    with pytest.raises(ValueError, match='quaternion'):
        trunk_pitch_from_quaternion(*q)
    with pytest.raises(ValueError, match='quaternion'):
        trunk_pitch_rate_from_gyro(*q, 0.0, 0.0, 0.0)


def test_pitch_rate_equals_gyro_y_without_roll():
    q = from_yaw_pitch_roll(1.0, 0.2, 0.0)
    assert trunk_pitch_rate_from_gyro(*q, 0.3, -0.7, 0.9) == pytest.approx(-0.7)


def test_pitch_rate_matches_finite_difference_with_roll_and_yaw():
    def attitude(t):
        return from_yaw_pitch_roll(0.5 * t, 0.3 * math.sin(2.0 * t), 0.25 + 0.2 * t)

    t, h = 0.4, 1e-6
    q = attitude(t)
    q_dot = (np.array(attitude(t + h)) - np.array(attitude(t - h))) / (2.0 * h)
    # Body-frame angular velocity: (omega, 0) = 2 conj(q) q_dot.
    conj = (-q[0], -q[1], -q[2], q[3])
    omega = 2.0 * np.array(quat_multiply(conj, tuple(q_dot)))[:3]
    expected = 0.3 * 2.0 * math.cos(2.0 * t)
    assert trunk_pitch_rate_from_gyro(*q, *omega) == pytest.approx(expected, rel=1e-6)
    # First-order claim of the docstring: gyro y alone is close but not exact with roll.
    assert omega[1] != pytest.approx(expected, rel=1e-3)


def test_non_finite_gyro_raises():
    with pytest.raises(ValueError, match='gyro'):
        trunk_pitch_rate_from_gyro(0.0, 0.0, 0.0, 1.0, 0.0, math.nan, 0.0)


def test_yaw_of_combined_yaw_pitch_roll_and_its_sign():
    for yaw, pitch, roll in [(0.8, 0.3, -0.2), (-2.5, -0.6, 0.4), (3.0, 1.1, 0.5),
                             (0.0, 0.2, 0.1)]:
        q = from_yaw_pitch_roll(yaw, pitch, roll)
        assert trunk_yaw_from_quaternion(*q) == pytest.approx(yaw)
    # turned left (about +z): the front (x axis) points to +y
    q = axis_angle((0, 0, 1), 0.3)
    assert rotate(q, (1.0, 0.0, 0.0))[1] > 0.0
    assert trunk_yaw_from_quaternion(*q) == pytest.approx(0.3)
    # a nearly unit quaternion is accepted unnormalised; a broken one is refused
    assert trunk_yaw_from_quaternion(*(1.005 * c for c in q)) == pytest.approx(0.3)
    with pytest.raises(ValueError, match='norm'):
        trunk_yaw_from_quaternion(0.0, 0.0, 0.5, 0.5)
