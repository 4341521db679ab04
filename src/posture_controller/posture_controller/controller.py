"""The posture controller: torque generator, ankle posture stabilizer and lateral PD.

Composes the laws of :mod:`posture_controller.laws` (section 5.5 of the thesis) into one
call that maps the robot state and the CPG targets to the ten joint torques. The ROS node
and the in-process evaluation harness both use this class, so they compute the same thing.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from node_support.stance import FeetStance

from .joints import (
    CPG_JOINT_NAMES, CPG_L_HIP, CPG_L_KNEE, CPG_R_HIP, CPG_R_KNEE, JOINT_NAMES,
    L_ANKLE_PITCH, L_ANKLE_ROLL, L_HIP_PITCH, L_HIP_ROLL, L_KNEE,
    R_ANKLE_PITCH, R_ANKLE_ROLL, R_HIP_PITCH, R_HIP_ROLL, R_KNEE,
)
from .laws import (
    DOUBLE_SUPPORT_TRUNK_SHARE, ankle_joint_torque, ankle_trunk_torque, clamp, foot_pitch,
    heading_error, heading_hip_offsets, hip_pitch_torque, knee_torque, lateral_pd_torque,
    saturate, slope_flexion_targets,
)
from .parameters import SPECS_BY_NAME, PostureControllerParams

_N_JOINTS = len(JOINT_NAMES)
_N_TARGETS = len(CPG_JOINT_NAMES)

_LEFT_FORCE_FAULT = 'left_normal_force is not finite; left stance state held'
_RIGHT_FORCE_FAULT = 'right_normal_force is not finite; right stance state held'
_BOTH_FORCES_FAULT = _LEFT_FORCE_FAULT + '; ' + _RIGHT_FORCE_FAULT


GROUND_PITCH_LIMIT: float = 0.5
"""Bound of the ground-pitch estimate (rad, about 29 deg: the simulator's steepest slope is
30 deg). A foot tipped further than this is not standing on ground of that slope."""

GROUND_PITCH_MIN_PHASE_NS: int = 50_000_000
"""Single-support phases shorter than this (50 ms, in the states' own time) do not update the
ground-pitch estimate: they are a foot bouncing at touch-down, not a foot standing on the
ground (measured at 1 kHz: such phases last 2-10 ms)."""

DEFAULT_STEP_NS: int = 1_000_000
"""The time between two states that :meth:`PostureController.compute` assumes when its caller
gives none (the thesis' 1 kHz loop, T_s = 1 ms)."""


class GroundPitchEstimate:
    """The ground's pitch under the feet, learnt one step at a time from the stance foot.

    During single support the stance foot is held by the ground, so its world pitch
    (trunk pitch plus the leg's joint angles, :func:`posture_controller.laws.foot_pitch`)
    is the ground's slope along the walking direction, give or take the rocking on heel and
    toe. :meth:`update` averages it over each single-support phase; when the phase ends
    (the other foot lands, or the foot lifts) the estimate moves ``adaptation`` of the way
    to that mean, and is clamped to +-``GROUND_PITCH_LIMIT`` (a phase shorter than
    ``GROUND_PITCH_MIN_PHASE_NS`` is a bounce and leaves it). Needs only what a real robot
    measures (IMU pitch, joint encoders, foot force sensors); no terrain map. Per step, not
    per second, and the phases are timed by the states' own clock, so the rate of the control
    loop does not matter.
    """

    def __init__(self, adaptation: float = 0.0) -> None:
        self.adaptation = adaptation
        self.reset()

    def reset(self) -> None:
        """Back to level ground, no phase open."""
        self.value = 0.0
        """Current estimate (rad, > 0 toe down: the ground falls in the walking direction)."""
        self._leg = 0  # stance leg of the open phase: -1 left, +1 right, 0 none
        self._sum = 0.0
        self._count = 0
        self._length_ns = 0  # the open phase's time so far

    def update(self, left_stance: bool, right_stance: bool,
               left_pitch: float, right_pitch: float, dt_ns: int = DEFAULT_STEP_NS) -> float:
        """One control step: the stance states, both feet's world pitch (rad) and the time
        since the previous step (ns)."""
        leg = 0
        if left_stance != right_stance:
            leg = -1 if left_stance else 1
        if leg != self._leg:
            if self._length_ns >= GROUND_PITCH_MIN_PHASE_NS:   # so _count > 0 too
                mean = self._sum / self._count
                self.value = clamp(self.value + self.adaptation * (mean - self.value),
                                   -GROUND_PITCH_LIMIT, GROUND_PITCH_LIMIT)
            self._leg = leg
            self._sum = 0.0
            self._count = 0
            self._length_ns = 0
        if leg:
            pitch = left_pitch if leg < 0 else right_pitch
            if math.isfinite(pitch):
                self._sum += pitch
                self._count += 1
                self._length_ns += max(0, int(dt_ns))
        return self.value


def _as_float_list(values: Any, length: int, name: str) -> list[float]:
    """``values`` (numpy array or sequence) as a list of ``length`` numbers."""
    try:
        items = values.tolist()
    except AttributeError:
        items = list(values)
    if len(items) != length:
        raise ValueError(f'{name} has {len(items)} values; expected {length}')
    return items


class PostureController:
    """Joint torques of the thesis' local controllers (section 5.5).

    Per call (:meth:`compute`):

    - Hip and knee pitch: torque generator PD to the CPG targets, eq. 5.4-5.7 (the knee
      law uses the knee angle and rate: eq. 5.5's typo fixed), targets clamped to the
      joint limits of section 5.5.5 (hip within +-``hip_limit``, knee within
      [0, ``knee_limit``]), plus a one-sided ``limit_stiffness`` spring when the measured
      angle is past a limit (the core cannot know whether the simulator or robot enforces
      joint ranges; set ``limit_stiffness`` to 0 where it does).
    - Ankle pitch, per leg, from the stance rule (node_support.stance) on the foot normal
      forces:

      * single support, stance leg: posture stabilizer eq. 5.10 with the level-foot target
        -(theta_tr + theta_h + theta_k) (eq. 5.11 in REP 103 axes) and the trunk term with
        the sign derived in :mod:`posture_controller.laws`
        (``+k_p2 theta_tr + k_d2 dtheta_tr``).
      * swing leg (the thesis is silent): the joint line of eq. 5.10 only, same level-foot
        target, no trunk term. A free foot cannot push on the ground, so a trunk term
        there would only spin the 0.1 kg foot and tilt it before touch-down; a level sole
        lands flat, so the stance law starts with theta_hat_a - theta_a close to 0.
      * double support (the thesis is silent): both ankles run the stance law, each with
        ``DOUBLE_SUPPORT_TRUNK_SHARE`` (1/2) of the trunk term. The summed restoring
        torque on the body is then the same as in single support, and it stays
        continuous when a foot lands or lifts (one ankle hands half of it to the other)
        instead of doubling the trunk loop gain for part of the gait.
      * neither foot in stance (lifted, falling, before the first contact): both ankles
        use the swing law.
      * with ``ground_pitch_adaptation`` > 0, every ankle target is offset by the
        :class:`GroundPitchEstimate` (the sole parallel to the learnt slope instead of level;
        not in the thesis), and with ``slope_lean_gain`` > 0 the trunk term holds the trunk
        at ``-slope_lean_gain * ground_pitch`` instead of upright (leaning into the slope).
      * on an upslope of the estimate, ``uphill_hip_flexion_gain`` and
        ``uphill_knee_flexion_gain`` > 0 bend the hip and knee targets further, and on a
        downslope ``downhill_knee_flexion_gain`` > 0 the knee targets
        (:func:`posture_controller.laws.slope_flexion_targets`; not in the thesis).
      * with ``heading_gain`` > 0 and a ``trunk_yaw``, opposite hip target offsets steer
        back to the yaw of the first step (:func:`posture_controller.laws.heading_hip_offsets`;
        not in the thesis).
    - Hip and ankle roll on both legs, always: lateral PD eq. 5.13-5.14.
    - Every torque saturated to its per-joint limit (:attr:`torque_limits`).

    Non-finite state or targets: :meth:`compute` returns :meth:`safe_output` and sets
    :attr:`last_fault`. It never returns NaN or inf. The returned array is preallocated
    and overwritten by the next call: copy it to keep it.
    """

    def __init__(self, params: PostureControllerParams | None = None) -> None:
        """Create the controller with ``params`` (defaults: Table 5.3 and the specs)."""
        if params is None:
            params = PostureControllerParams()
        self._params = params
        self._stance = FeetStance(params.stance_threshold_on, params.stance_threshold_off)
        self._ground = GroundPitchEstimate(params.ground_pitch_adaptation)
        self._heading_reference: float | None = None
        self._torques = np.zeros(_N_JOINTS)
        self._torque_limits: list[float] = [0.0] * _N_JOINTS
        self.last_fault: str | None = None
        """Why the last :meth:`compute` deviated from the nominal laws, or None.

        Set to a reason when an input was non-finite: state or targets (the safe output
        was returned, see :attr:`last_output_safe`) or a normal force (the stance state
        was held and the laws ran)."""
        self.last_output_safe: bool = False
        """True if the last :meth:`compute` returned :meth:`safe_output`."""
        self._apply_params(params)

    # ----------------------------------------------------------------- parameters

    @property
    def params(self) -> PostureControllerParams:
        """The parameters in force (immutable; change them with :meth:`set_parameter`)."""
        return self._params

    def set_parameter(self, name: str, value: Any) -> float:
        """Change one parameter live; returns the validated value.

        Raises ValueError (naming parameter, value and range) for an unknown name, an
        out-of-range value or a violated cross-constraint; nothing changes then.
        """
        spec = SPECS_BY_NAME.get(name)
        if spec is not None and not spec.runtime:
            raise ValueError(f'parameter {name!r} cannot be changed at run time')
        new_params = self._params.replace(**{name: value})
        self._apply_params(new_params)
        return getattr(new_params, name)

    def _apply_params(self, params: PostureControllerParams) -> None:
        """Copy ``params`` into plain float attributes read by the hot path."""
        self._params = params
        self._stance.set_thresholds(params.stance_threshold_on, params.stance_threshold_off)
        self._ground.adaptation = params.ground_pitch_adaptation
        limits = self._torque_limits
        for leg_offset in (0, 5):
            limits[leg_offset + L_HIP_ROLL] = params.hip_roll_torque_limit
            limits[leg_offset + L_HIP_PITCH] = params.hip_torque_limit
            limits[leg_offset + L_KNEE] = params.knee_torque_limit
            limits[leg_offset + L_ANKLE_PITCH] = params.ankle_torque_limit
            limits[leg_offset + L_ANKLE_ROLL] = params.ankle_roll_torque_limit

    @property
    def torque_limits(self) -> np.ndarray:
        """Per-joint torque saturation (N m) in ``JOINT_NAMES`` order (a copy)."""
        return np.array(self._torque_limits)

    # ----------------------------------------------------------------- stance

    @property
    def left_in_stance(self) -> bool:
        """Stance state of the left foot after the last :meth:`compute`."""
        return self._stance.left.in_stance

    @property
    def right_in_stance(self) -> bool:
        """Stance state of the right foot after the last :meth:`compute`."""
        return self._stance.right.in_stance

    @property
    def ground_pitch(self) -> float:
        """The ground-pitch estimate the ankle targets use (rad, > 0 downhill)."""
        return self._ground.value

    @property
    def heading_reference(self) -> float | None:
        """The yaw (rad) the heading term holds: that of the first :meth:`compute` given a
        ``trunk_yaw`` since construction or :meth:`reset`; None before."""
        return self._heading_reference

    def reset(self) -> None:
        """Forget the stance states, the ground estimate, the held heading and the last
        fault (e.g. on a simulation reset)."""
        self._stance.reset()
        self._ground.reset()
        self._heading_reference = None
        self._torques[:] = 0.0
        self.last_fault = None
        self.last_output_safe = False

    # ----------------------------------------------------------------- outputs

    def safe_output(self, velocities: Sequence[float] | np.ndarray | None = None
                    ) -> np.ndarray:
        """Fallback torques for stale, missing or non-finite inputs.

        Pure joint damping ``tau_i = -safe_damping * dtheta_i``, saturated to the torque
        limits, with zero torque for a joint whose velocity is non-finite (and for all
        joints when ``velocities`` is None). No stiffness: holding a stale target could
        drive the robot somewhere wrong, while damping only brakes motion, like the
        damping mode of a real robot's safety layer. Writes the preallocated output.
        """
        out = self._torques
        if velocities is None:
            out[:] = 0.0
            return out
        rates = _as_float_list(velocities, _N_JOINTS, 'velocities')
        damping = self._params.safe_damping
        limits = self._torque_limits
        for index in range(_N_JOINTS):
            rate = rates[index]
            if math.isfinite(rate):
                out[index] = saturate(-damping * rate, limits[index])
            else:
                out[index] = 0.0
        return out

    def compute(self, positions: Sequence[float] | np.ndarray,
                velocities: Sequence[float] | np.ndarray,
                cpg_targets: Sequence[float] | np.ndarray,
                trunk_pitch: float, trunk_pitch_rate: float,
                left_normal_force: float, right_normal_force: float,
                trunk_yaw: float | None = None, dt_ns: int = DEFAULT_STEP_NS) -> np.ndarray:
        """Joint torques (N m, shape (10,), ``JOINT_NAMES`` order) for one control step.

        ``positions`` (rad) and ``velocities`` (rad/s): 10 values in ``JOINT_NAMES`` order.
        ``cpg_targets`` (rad): 4 values in ``CPG_JOINT_NAMES`` order (eq. 5.6-5.7).
        ``trunk_pitch`` (rad, > 0 leaning forward) and ``trunk_pitch_rate`` (rad/s): see
        :mod:`posture_controller.orientation`. ``*_normal_force`` (N, > 0 pushing the foot
        up) feed the stance detectors. ``trunk_yaw`` (rad, > 0 turned left, see
        :func:`posture_controller.orientation.trunk_yaw_from_quaternion`) feeds the heading
        term; None (no heading known) leaves it out. ``dt_ns``: the time from the previous
        state given to compute to this one (ns, from the states' stamps; 0 for the first; a
        negative one counts as 0), which times the ground-pitch estimate's phases. Raises
        ValueError for wrong array lengths.
        """
        q = _as_float_list(positions, _N_JOINTS, 'positions')
        dq = _as_float_list(velocities, _N_JOINTS, 'velocities')
        target = _as_float_list(cpg_targets, _N_TARGETS, 'cpg_targets')

        # Stance first, so it tracks the feet even through a step with a bad state.
        left_stance, right_stance = self._stance.update(left_normal_force, right_normal_force)

        # One finiteness test for all inputs: a sum is finite only if every term is.
        yaw = 0.0 if trunk_yaw is None else trunk_yaw
        if not math.isfinite(sum(q) + sum(dq) + sum(target) + trunk_pitch + trunk_pitch_rate
                             + yaw):
            self.last_fault = _describe_non_finite(q, dq, target, trunk_pitch,
                                                   trunk_pitch_rate, yaw)
            self.last_output_safe = True
            return self.safe_output(dq)

        fault = None
        if not math.isfinite(left_normal_force):
            fault = _LEFT_FORCE_FAULT
        if not math.isfinite(right_normal_force):
            fault = _RIGHT_FORCE_FAULT if fault is None else _BOTH_FORCES_FAULT

        p = self._params
        limit = self._torque_limits
        out = self._torques

        # The ground-pitch estimate (learnt at the end of each single-support phase).
        ground = self._ground.update(
            left_stance, right_stance,
            foot_pitch(trunk_pitch, q[L_HIP_PITCH], q[L_KNEE], q[L_ANKLE_PITCH]),
            foot_pitch(trunk_pitch, q[R_HIP_PITCH], q[R_KNEE], q[R_ANKLE_PITCH]), dt_ns)

        # Hip and knee pitch: eq. 5.4-5.7 with the limits of section 5.5.5, the targets bent
        # further on a slope (uphill_*_flexion_gain, downhill_knee_flexion_gain) and the
        # hips offset to hold the heading (heading_gain); with those gains 0, the CPG
        # targets as they are.
        l_hip, l_knee = slope_flexion_targets(target[CPG_L_HIP], target[CPG_L_KNEE], ground,
                                              p.uphill_hip_flexion_gain,
                                              p.uphill_knee_flexion_gain,
                                              p.downhill_knee_flexion_gain)
        r_hip, r_knee = slope_flexion_targets(target[CPG_R_HIP], target[CPG_R_KNEE], ground,
                                              p.uphill_hip_flexion_gain,
                                              p.uphill_knee_flexion_gain,
                                              p.downhill_knee_flexion_gain)
        if trunk_yaw is not None:
            if self._heading_reference is None:
                self._heading_reference = trunk_yaw
            left_offset, right_offset = heading_hip_offsets(
                heading_error(trunk_yaw, self._heading_reference), p.heading_gain)
            l_hip += left_offset
            r_hip += right_offset
        out[L_HIP_PITCH] = saturate(hip_pitch_torque(
            l_hip, q[L_HIP_PITCH], dq[L_HIP_PITCH], p.hip_kp, p.hip_kd,
            p.hip_limit, p.limit_stiffness), limit[L_HIP_PITCH])
        out[R_HIP_PITCH] = saturate(hip_pitch_torque(
            r_hip, q[R_HIP_PITCH], dq[R_HIP_PITCH], p.hip_kp, p.hip_kd,
            p.hip_limit, p.limit_stiffness), limit[R_HIP_PITCH])
        out[L_KNEE] = saturate(knee_torque(
            l_knee, q[L_KNEE], dq[L_KNEE], p.knee_kp, p.knee_kd,
            p.knee_limit, p.limit_stiffness), limit[L_KNEE])
        out[R_KNEE] = saturate(knee_torque(
            r_knee, q[R_KNEE], dq[R_KNEE], p.knee_kp, p.knee_kd,
            p.knee_limit, p.limit_stiffness), limit[R_KNEE])

        # Ankle pitch: eq. 5.10-5.11; the trunk term goes to the foot(feet) on the ground.
        if left_stance and right_stance:
            left_share = right_share = DOUBLE_SUPPORT_TRUNK_SHARE
        else:
            left_share = 1.0 if left_stance else 0.0
            right_share = 1.0 if right_stance else 0.0
        # The trunk term holds the trunk upright (eq. 5.10), or leaning into the slope.
        trunk_torque = ankle_trunk_torque(trunk_pitch + p.slope_lean_gain * ground,
                                          trunk_pitch_rate, p.ankle_trunk_kp, p.ankle_trunk_kd)
        out[L_ANKLE_PITCH] = saturate(ankle_joint_torque(
            q[L_ANKLE_PITCH], dq[L_ANKLE_PITCH], trunk_pitch, q[L_HIP_PITCH], q[L_KNEE],
            p.ankle_kp, p.ankle_kd, ground) + left_share * trunk_torque, limit[L_ANKLE_PITCH])
        out[R_ANKLE_PITCH] = saturate(ankle_joint_torque(
            q[R_ANKLE_PITCH], dq[R_ANKLE_PITCH], trunk_pitch, q[R_HIP_PITCH], q[R_KNEE],
            p.ankle_kp, p.ankle_kd, ground) + right_share * trunk_torque,
            limit[R_ANKLE_PITCH])

        # Lateral plane: eq. 5.13 (ankle roll) and 5.14 (hip roll), both legs always.
        out[L_HIP_ROLL] = saturate(lateral_pd_torque(
            q[L_HIP_ROLL], dq[L_HIP_ROLL], p.hip_roll_kp, p.hip_roll_kd), limit[L_HIP_ROLL])
        out[R_HIP_ROLL] = saturate(lateral_pd_torque(
            q[R_HIP_ROLL], dq[R_HIP_ROLL], p.hip_roll_kp, p.hip_roll_kd), limit[R_HIP_ROLL])
        out[L_ANKLE_ROLL] = saturate(lateral_pd_torque(
            q[L_ANKLE_ROLL], dq[L_ANKLE_ROLL], p.ankle_roll_kp, p.ankle_roll_kd),
            limit[L_ANKLE_ROLL])
        out[R_ANKLE_ROLL] = saturate(lateral_pd_torque(
            q[R_ANKLE_ROLL], dq[R_ANKLE_ROLL], p.ankle_roll_kp, p.ankle_roll_kd),
            limit[R_ANKLE_ROLL])

        # Finite but huge inputs can still make inf - inf = NaN inside a law; saturation
        # passes NaN through, so one last check keeps NaN off the actuators.
        if not math.isfinite(out.sum()):
            self.last_fault = 'a law produced a non-finite torque (inputs too large)'
            self.last_output_safe = True
            return self.safe_output(dq)
        self.last_fault = fault
        self.last_output_safe = False
        return out


def _describe_non_finite(q: list[float], dq: list[float], target: list[float],
                         trunk_pitch: float, trunk_pitch_rate: float,
                         trunk_yaw: float = 0.0) -> str:
    """Name every non-finite input (only called on the fault path)."""
    bad = [f'positions[{name}]={value}' for name, value in zip(JOINT_NAMES, q)
           if not math.isfinite(value)]
    bad += [f'velocities[{name}]={value}' for name, value in zip(JOINT_NAMES, dq)
            if not math.isfinite(value)]
    bad += [f'cpg_targets[{name}]={value}' for name, value in zip(CPG_JOINT_NAMES, target)
            if not math.isfinite(value)]
    if not math.isfinite(trunk_pitch):
        bad.append(f'trunk_pitch={trunk_pitch}')
    if not math.isfinite(trunk_pitch_rate):
        bad.append(f'trunk_pitch_rate={trunk_pitch_rate}')
    if not math.isfinite(trunk_yaw):
        bad.append(f'trunk_yaw={trunk_yaw}')
    if not bad:
        return 'inputs too large (their sum overflows); safe output used'
    return 'non-finite input: ' + ', '.join(bad) + '; safe output used'
