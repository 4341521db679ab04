"""Trunk pitch and pitch rate from an IMU (``sensor_msgs/Imu``) in REP 103 axes.

Axes: x forward, y left, z up. Trunk pitch theta_tr (eq. 5.10) is the pitch angle of the
yaw-pitch-roll (ZYX, intrinsic) decomposition of the trunk orientation, positive about +y:
the front goes down, i.e. the trunk leans FORWARD. The yaw of the same decomposition
(positive about +z: turned left) is the heading the controller can hold (not in the thesis).
"""

from __future__ import annotations

import math

# Below this squared norm a quaternion carries no orientation (it is "zero").
_MIN_QUATERNION_NORM_SQUARED = 1e-12

#: An orientation quaternion whose norm differs from 1 by more than this is refused
#: (ValueError): an IMU driver or filter that sends it is broken. Within it (float rounding,
#: a filter's drift between normalisations) the quaternion is normalised.
QUATERNION_NORM_TOLERANCE = 0.01


def _check_quaternion(x: float, y: float, z: float, w: float) -> float:
    """Return the squared norm of (x, y, z, w), raising ValueError if unusable."""
    norm_squared = x * x + y * y + z * z + w * w
    if not math.isfinite(norm_squared):
        raise ValueError(
            f'quaternion (x={x}, y={y}, z={z}, w={w}) is not finite; expected finite '
            'components of a unit quaternion')
    if norm_squared < _MIN_QUATERNION_NORM_SQUARED:
        raise ValueError(
            f'quaternion (x={x}, y={y}, z={z}, w={w}) has zero norm; expected a unit '
            'quaternion')
    norm = math.sqrt(norm_squared)
    if abs(norm - 1.0) > QUATERNION_NORM_TOLERANCE:
        raise ValueError(
            f'quaternion (x={x}, y={y}, z={z}, w={w}) has norm {norm:.6g}; expected a unit '
            f'quaternion (norm within {QUATERNION_NORM_TOLERANCE:g} of 1)')
    return norm_squared


def trunk_pitch_from_quaternion(x: float, y: float, z: float, w: float) -> float:
    """Trunk pitch theta_tr (rad) of orientation quaternion (x, y, z, w), eq. 5.10.

    ZYX (yaw-pitch-roll) decomposition: pitch = asin(2 (w y - z x)) for a unit
    quaternion, in [-pi/2, pi/2]; positive = leaning forward (REP 103, about +y). A
    quaternion whose norm is within QUATERNION_NORM_TOLERANCE of 1 is normalised (the
    formula is divided by the squared norm). Raises ValueError for a zero, non-finite or
    non-unit quaternion.
    """
    norm_squared = _check_quaternion(x, y, z, w)
    sine = 2.0 * (w * y - z * x) / norm_squared
    # Rounding can push |sine| a hair above 1 at pitch = +-90 deg.
    if sine > 1.0:
        sine = 1.0
    elif sine < -1.0:
        sine = -1.0
    return math.asin(sine)


def trunk_yaw_from_quaternion(x: float, y: float, z: float, w: float) -> float:
    """Trunk yaw (heading, rad, in (-pi, pi], > 0 turned left) of quaternion (x, y, z, w).

    ZYX decomposition: yaw = atan2(2 (w z + x y), w^2 + x^2 - y^2 - z^2) (scale invariant,
    so a nearly unit quaternion needs no normalisation). Raises ValueError for a zero,
    non-finite or non-unit quaternion (see :func:`trunk_pitch_from_quaternion`).
    """
    _check_quaternion(x, y, z, w)
    return math.atan2(2.0 * (w * z + x * y), w * w + x * x - y * y - z * z)


def trunk_pitch_rate_from_gyro(x: float, y: float, z: float, w: float,
                               gyro_x: float, gyro_y: float, gyro_z: float) -> float:
    """Trunk pitch rate d(theta_tr)/dt (rad/s) from the IMU gyro, eq. 5.10.

    ``gyro_*`` is the angular velocity in the trunk (IMU) frame, as
    ``sensor_msgs/Imu.angular_velocity`` is defined; (x, y, z, w) is the trunk
    orientation. For the ZYX decomposition the body rates are
    omega_y = pitch_rate cos(roll) + yaw_rate cos(pitch) sin(roll) and
    omega_z = -pitch_rate sin(roll) + yaw_rate cos(pitch) cos(roll), hence exactly
    pitch_rate = omega_y cos(roll) - omega_z sin(roll). To first order in the roll angle
    this is simply the gyro's y component (the roll of a walking trunk is a few degrees).
    Raises ValueError for a zero, non-finite or non-unit quaternion (see
    :func:`trunk_pitch_from_quaternion`) or a non-finite gyro reading.
    """
    _check_quaternion(x, y, z, w)
    if not (math.isfinite(gyro_x) and math.isfinite(gyro_y) and math.isfinite(gyro_z)):
        raise ValueError(
            f'gyro (x={gyro_x}, y={gyro_y}, z={gyro_z}) rad/s is not finite')
    # atan2 is scale invariant, so the quaternion needs no normalisation here.
    roll = math.atan2(2.0 * (w * x + y * z), w * w - x * x - y * y + z * z)
    return gyro_y * math.cos(roll) - gyro_z * math.sin(roll)


def trunk_angles_from_imu(x: float, y: float, z: float, w: float, wx: float, wy: float,
                          wz: float) -> tuple[float, float, float]:
    """(pitch [rad], pitch rate [rad/s], yaw [rad]) of the trunk from the IMU's orientation
    quaternion (x, y, z, w, world frame) and gyro (wx, wy, wz, trunk frame): what the
    controller node and the harness both feed PostureController.compute."""
    return (trunk_pitch_from_quaternion(x, y, z, w),
            trunk_pitch_rate_from_gyro(x, y, z, w, wx, wy, wz),
            trunk_yaw_from_quaternion(x, y, z, w))
