"""The local control laws of section 5.5, as scalar functions of plain floats.

Axes and signs (REP 103, the workspace contract): pitch joints turn about +y, roll joints
about +x, right-handed. Hip pitch > 0 swings the thigh backward, knee > 0 is flexion,
ankle pitch > 0 turns the toe down, trunk pitch > 0 leans the trunk forward. A positive
joint torque acts on the distal link about the joint axis (and, by reaction, the
opposite torque acts on the proximal link).

Sign of the trunk term of the ankle law (eq. 5.10)
--------------------------------------------------
The thesis writes the stance-ankle law as
``tau_a = k_p1 (theta_hat_a - theta_a) + k_d1 (0 - dtheta_a)
+ k_p2 (0 - theta_tr) + k_d2 (0 - dtheta_tr)``. Only the first line is a joint-level PD,
whose sign is fixed by the joint's own coordinate. The trunk line must be derived from
the model:

1. Stance foot flat on the ground: the ground holds the foot. The ankle motor puts
   ``+tau_a`` about +y on the foot (pressed into the ground, which pushes back) and the
   reaction ``-tau_a`` about +y on the shank, i.e. on everything above the ankle.
2. With the hip and knee held by their PDs, the body above the ankle pivots about the
   ankle as one inverted pendulum (first order) whose pitch about +y is theta_tr, and
   gravity adds ``+m g h theta_tr``: leaning forward tips it further forward.
3. To restore an upright trunk, the torque ON THE BODY must oppose the lean:
   ``M_body = k_p2 (0 - theta_tr) + k_d2 (0 - dtheta_tr)``. That is the thesis term,
   read as the torque the trunk must feel. The motor command is its reaction:
   ``tau_a = -M_body = +k_p2 theta_tr + k_d2 dtheta_tr`` (``TRUNK_TERM_SIGN = -1``
   applied to the thesis term).
4. Check: a forward lean (theta_tr > 0) gives tau_a > 0, a toe-down (plantar-flexing)
   torque, which moves the centre of pressure toward the toe and pitches the body
   backward, as a person standing does. Taken literally in these axes the thesis sign
   adds to gravity's toppling stiffness m g h (about 5.5 N m/rad here) and the standing
   robot falls (measured: within 0.6 s; test_trunk_sign_physics.py).

The thesis' eq. 5.11 (theta_hat_a = theta_h + theta_k) belongs to its own joint
conventions. In REP 103 axes the foot's pitch in the world is
``theta_tr + theta_h + theta_k + theta_a``, so the sole is level when
``theta_hat_a = -(theta_tr + theta_h + theta_k)`` (:func:`level_foot_ankle_target`). With the
foot flat on the ground this target equals the measured ankle angle, so the joint term
only acts when the foot rocks on an edge.

On a slope (section 5.8) a level sole is the wrong target: the flat stance foot is pitched
by the ground angle, so the joint term pushes on it all stance long, and the swing foot
lands on its heel (downhill) or toe (uphill) edge. The thesis changes nothing on the slope.
This implementation can offset the target by an estimate of the ground pitch
(``ground_pitch``, same sign as a foot pitch: > 0 toe down, i.e. downhill in the walking
direction), which :class:`posture_controller.controller.GroundPitchEstimate` learns from
the stance foot; with the estimate at 0 (its default, and on level ground) the target is
eq. 5.11's. The same estimate can bend the legs more on a slope
(:func:`slope_flexion_targets`).
"""

from __future__ import annotations

import math

TRUNK_TERM_SIGN: float = -1.0
"""Factor applied to the thesis' trunk term ``k_p2 (0 - theta_tr) + k_d2 (0 - dtheta_tr)``
of eq. 5.10 to get the stance-ankle motor torque in REP 103 axes. Not a tuning knob: it
is the reaction-torque sign derived in this module's docstring."""

DOUBLE_SUPPORT_TRUNK_SHARE: float = 0.5
"""Share of the trunk term each stance ankle applies in double support (see
``PostureController``): the two shares add up to the single-support torque."""


def saturate(value: float, limit: float) -> float:
    """Clamp ``value`` into ``[-limit, limit]``; a NaN passes through for the caller to see."""
    if value > limit:
        return limit
    if value < -limit:
        return -limit
    return value


def clamp(value: float, lower: float, upper: float) -> float:
    """Clamp ``value`` into ``[lower, upper]``; a NaN passes through for the caller to see."""
    if value > upper:
        return upper
    if value < lower:
        return lower
    return value


def limit_avoidance_torque(angle: float, lower: float, upper: float,
                           stiffness: float) -> float:
    """One-sided spring ``-stiffness * (angle - limit)`` once ``angle`` is past a limit.

    Section 5.5.5 limits the hip to 30 deg and the knee to 50 deg. The PD target is
    clamped inside the limits; this spring adds a push back for the case where the
    measured angle is past the limit anyway (the knee PD is soft: 20 N m/rad). Zero inside
    ``[lower, upper]``.
    """
    if angle > upper:
        return -stiffness * (angle - upper)
    if angle < lower:
        return -stiffness * (angle - lower)
    return 0.0


def hip_pitch_torque(target: float, angle: float, rate: float, kp: float, kd: float,
                     hip_limit: float, limit_stiffness: float) -> float:
    """Hip torque generator, eq. 5.4: ``k_ph (theta_hat_h - theta_h) + k_dh (0 - dtheta_h)``.

    ``target`` is the CPG output theta_hat_h = y_e - y_f (eq. 5.6), clamped into
    ``[-hip_limit, hip_limit]`` (section 5.5.5) before the PD, plus
    :func:`limit_avoidance_torque` outside the same range. Not saturated here.
    """
    target = clamp(target, -hip_limit, hip_limit)
    return (kp * (target - angle) - kd * rate
            + limit_avoidance_torque(angle, -hip_limit, hip_limit, limit_stiffness))


def knee_torque(target: float, angle: float, rate: float, kp: float, kd: float,
                knee_limit: float, limit_stiffness: float) -> float:
    """Knee torque generator, eq. 5.5 corrected: ``k_pk (theta_hat_k - theta_k) - k_dk dtheta_k``.

    The printed eq. 5.5 uses the hip angle and rate; the knee law uses the knee's own
    (typo fixed). ``target`` is theta_hat_k = y_e - y_f (eq. 5.7), clamped into
    ``[0, knee_limit]`` (flexion only, section 5.5.5), plus
    :func:`limit_avoidance_torque` outside the same range. Not saturated here.
    """
    target = clamp(target, 0.0, knee_limit)
    return (kp * (target - angle) - kd * rate
            + limit_avoidance_torque(angle, 0.0, knee_limit, limit_stiffness))


def foot_pitch(trunk_pitch: float, hip_angle: float, knee_angle: float,
               ankle_angle: float) -> float:
    """World pitch of a foot (rad, > 0 toe down): the sum of the trunk pitch and the leg's
    pitch joint angles (see the module docstring)."""
    return trunk_pitch + hip_angle + knee_angle + ankle_angle


def level_foot_ankle_target(trunk_pitch: float, hip_angle: float, knee_angle: float,
                            ground_pitch: float = 0.0) -> float:
    """Ankle angle theta_hat_a that puts the sole parallel to the ground, eq. 5.11 in REP 103
    axes: ``ground_pitch - (theta_tr + theta_h + theta_k)``.

    With ``ground_pitch`` = 0 (level ground) the sole is level, as in the thesis; otherwise
    the foot's world pitch (:func:`foot_pitch`) is ``ground_pitch``.
    """
    return ground_pitch - (trunk_pitch + hip_angle + knee_angle)


def ankle_joint_torque(ankle_angle: float, ankle_rate: float, trunk_pitch: float,
                       hip_angle: float, knee_angle: float, kp: float, kd: float,
                       ground_pitch: float = 0.0) -> float:
    """Joint-level line of eq. 5.10: ``k_p1 (theta_hat_a - theta_a) + k_d1 (0 - dtheta_a)``.

    With theta_hat_a from :func:`level_foot_ankle_target`. Used on the stance ankle and,
    alone, on the swing ankle. Not saturated here.
    """
    target = ground_pitch - (trunk_pitch + hip_angle + knee_angle)
    return kp * (target - ankle_angle) - kd * ankle_rate


def ankle_trunk_torque(trunk_pitch: float, trunk_pitch_rate: float,
                       kp: float, kd: float) -> float:
    """Trunk line of eq. 5.10 as a stance-ankle motor torque: ``+k_p2 theta_tr + k_d2 dtheta_tr``.

    ``TRUNK_TERM_SIGN * (k_p2 (0 - theta_tr) + k_d2 (0 - dtheta_tr))``: the thesis term
    is the restoring torque the body must feel; the ankle motor applies its reaction (sign
    derived in the module docstring). Meaningful only with the foot on the ground.
    """
    return TRUNK_TERM_SIGN * (kp * (0.0 - trunk_pitch) + kd * (0.0 - trunk_pitch_rate))


def slope_flexion_targets(hip_target: float, knee_target: float, ground_pitch: float,
                          uphill_hip_gain: float, uphill_knee_gain: float,
                          downhill_knee_gain: float) -> tuple[float, float]:
    """CPG hip and knee targets bent further on a slope (not in the thesis).

    On an upslope, ``uphill = max(0, -ground_pitch)`` (rad, > 0 when the ground rises in the
    walking direction): ``(hip_target - uphill_hip_gain * uphill, knee_target +
    uphill_knee_gain * uphill)``. The whole leg pattern moves forward and the knees bend more,
    so the swing foot clears the rising ground and lands ahead, as people walk uphill with
    more hip and knee flexion.

    On a downslope, ``downhill = max(0, ground_pitch)``: ``(hip_target, knee_target +
    downhill_knee_gain * downhill)``. The knees bend more and the body walks lower, as people
    walk downhill: the swing foot reaches the falling ground ahead instead of landing short,
    so the robot walks down instead of stepping in place at the top (measured in gait_eval:
    with 0, every searched gait descended the 10 deg slope at 0.04-0.05 m/s, 3 times slower
    than its level speed).

    Level ground leaves the targets unchanged; so do gains of 0 (the thesis: the CPG targets
    as they are, eq. 5.6-5.7).
    """
    if ground_pitch < 0.0:
        uphill = -ground_pitch
        return hip_target - uphill_hip_gain * uphill, knee_target + uphill_knee_gain * uphill
    return hip_target, knee_target + downhill_knee_gain * ground_pitch


HEADING_ERROR_LIMIT: float = 0.5
"""Largest heading error (rad, about 29 deg) the heading term acts on: a robot turned
further (e.g. by a push) is steered back at the same, bounded rate."""


def heading_error(yaw: float, reference: float) -> float:
    """``yaw - reference`` wrapped into [-pi, pi), then clamped to +-HEADING_ERROR_LIMIT."""
    error = (yaw - reference + math.pi) % (2.0 * math.pi) - math.pi
    return clamp(error, -HEADING_ERROR_LIMIT, HEADING_ERROR_LIMIT)


def heading_hip_offsets(error: float, gain: float) -> tuple[float, float]:
    """Hip pitch target offsets (left, right) that steer back to the held heading (not in
    the thesis, which walks a plane: this biped has no hip yaw joint).

    ``(+gain * error, -gain * error)``: turned right of the reference (error < 0), the left
    leg's pattern moves forward and the right leg's back, so the left foot lands further
    ahead than the right and the robot turns back left (sign measured in gait_eval: with the
    opposite sign the robot turned away from a 0.2 rad reference). 0 gain: no offsets.
    """
    offset = gain * error
    return offset, -offset


def lateral_pd_torque(angle: float, rate: float, kp: float, kd: float) -> float:
    """Lateral (frontal-plane) PD towards zero roll, eq. 5.13 (ankle) and 5.14 (hip).

    ``k_p (0 - theta) + k_d (0 - dtheta)``. Not saturated here.
    """
    return kp * (0.0 - angle) + kd * (0.0 - rate)
