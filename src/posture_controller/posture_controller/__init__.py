"""Posture controller of the CPG biped: the thesis' local controllers (section 5.5).

Pure core (numpy only): :class:`PostureController` maps joint state, CPG targets, trunk
pitch (and, optionally, yaw) and foot forces to the ten joint torques. The ROS node wraps it.
"""

from .controller import PostureController
from .joints import CPG_JOINT_NAMES, JOINT_NAMES, JointIndexCache, joint_index_map
from .laws import DOUBLE_SUPPORT_TRUNK_SHARE, TRUNK_TERM_SIGN
from .orientation import (
    trunk_angles_from_imu, trunk_pitch_from_quaternion, trunk_pitch_rate_from_gyro,
    trunk_yaw_from_quaternion,
)
from .parameters import (
    PARAMETER_SPECS, SPECS_BY_NAME, ParameterSpec, PostureControllerParams,
    validate_parameter,
)

__all__ = [
    'CPG_JOINT_NAMES', 'DOUBLE_SUPPORT_TRUNK_SHARE', 'JOINT_NAMES', 'PARAMETER_SPECS',
    'SPECS_BY_NAME', 'TRUNK_TERM_SIGN', 'JointIndexCache', 'ParameterSpec',
    'PostureController', 'PostureControllerParams', 'joint_index_map',
    'trunk_angles_from_imu', 'trunk_pitch_from_quaternion', 'trunk_pitch_rate_from_gyro',
    'trunk_yaw_from_quaternion',
    'validate_parameter',
]
