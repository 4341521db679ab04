"""Parameters of the local controllers (Table 5.3 plus joint limits, saturation, stance).

``PARAMETER_SPECS`` is the single table the ROS node turns into parameter descriptors
(unit and range) and the evaluation harness / parameter search reads for bounds.
Gains default to Table 5.3 of the thesis; the rest are this implementation's choices,
documented per entry.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any

from node_support.joints import JOINT_NAMES
from node_support.spec import ParameterSpec
from node_support.stance import STANCE_SPECS, check_thresholds

_DEG = math.pi / 180.0


def _spec(name, default, unit, lo, hi, description):
    """A controller parameter (node_support.spec.ParameterSpec): a float, changeable at run
    time."""
    return ParameterSpec(name, float, float(default), unit, description, min=float(lo),
                         max=float(hi), runtime=True)


PARAMETER_SPECS: tuple[ParameterSpec, ...] = (
    # Torque generator at hip and knee (eq. 5.4-5.5, Table 5.3).
    _spec('hip_kp', 300.0, 'N m/rad', 0.0, 10000.0,
          'k_ph, hip pitch stiffness towards the CPG target (eq. 5.4)'),
    _spec('hip_kd', 10.0, 'N m s/rad', 0.0, 1000.0,
          'k_dh, hip pitch damping (eq. 5.4)'),
    _spec('knee_kp', 20.0, 'N m/rad', 0.0, 10000.0,
          'k_pk, knee stiffness towards the CPG target (eq. 5.5)'),
    _spec('knee_kd', 0.5, 'N m s/rad', 0.0, 1000.0,
          'k_dk, knee damping (eq. 5.5)'),
    # Posture stabilizer at the ankle (eq. 5.10-5.11, Table 5.3).
    _spec('ankle_kp', 50.0, 'N m/rad', 0.0, 10000.0,
          'k_p1, ankle pitch stiffness towards the level-foot angle (eq. 5.10)'),
    _spec('ankle_kd', 1.0, 'N m s/rad', 0.0, 1000.0,
          'k_d1, ankle pitch damping (eq. 5.10)'),
    _spec('ankle_trunk_kp', 25.0, 'N m/rad', 0.0, 10000.0,
          'k_p2, stance-ankle torque per rad of trunk pitch (eq. 5.10)'),
    _spec('ankle_trunk_kd', 1.0, 'N m s/rad', 0.0, 1000.0,
          'k_d2, stance-ankle torque per rad/s of trunk pitch rate (eq. 5.10; '
          'Table 5.3 prints it as a second k_d1 = 1)'),
    # Ground-pitch estimate for the ankle target (not in the thesis; 0 = eq. 5.11 verbatim).
    _spec('ground_pitch_adaptation', 0.0, '1 (per step)', 0.0, 1.0,
          'share of the gap between the ground-pitch estimate and the stance foot\'s '
          'mean world pitch over a single-support phase that the estimate closes at '
          'the end of the phase; the ankle targets put the sole at the estimate. '
          '0 keeps the sole level (eq. 5.11), 1 follows the last step'),
    _spec('slope_lean_gain', 0.0, 'rad/rad', 0.0, 2.0,
          'trunk pitch the ankle trunk term holds, per rad of the ground-pitch '
          'estimate, leaning into the slope: target -slope_lean_gain * ground_pitch '
          '(forward uphill, backward downhill); 0 holds the trunk upright (eq. 5.10)'),
    _spec('uphill_hip_flexion_gain', 0.0, 'rad/rad', 0.0, 3.0,
          'hip target moved towards flexion (thigh forward) per rad of upslope in the '
          'ground-pitch estimate: target - gain * max(0, -ground_pitch); 0 keeps the '
          'CPG target (eq. 5.6)'),
    _spec('uphill_knee_flexion_gain', 0.0, 'rad/rad', 0.0, 3.0,
          'knee target moved towards flexion per rad of upslope in the ground-pitch '
          'estimate: target + gain * max(0, -ground_pitch); 0 keeps the CPG target '
          '(eq. 5.7)'),
    _spec('downhill_knee_flexion_gain', 0.0, 'rad/rad', 0.0, 3.0,
          'knee target moved towards flexion per rad of downslope in the ground-pitch '
          'estimate: target + gain * max(0, ground_pitch); 0 keeps the CPG target '
          '(eq. 5.7)'),
    # Heading hold (not in the thesis; 0 = off).
    _spec('heading_gain', 0.0, 'rad/rad', 0.0, 1.0,
          'hip pitch target offset per rad of heading error (trunk yaw minus the yaw '
          'of the first control step, wrapped, clamped to 0.5 rad): left +gain * '
          'error, right -gain * error, steering back to the heading the robot started '
          'with; 0 lets the heading drift (the thesis)'),
    # Lateral PD (eq. 5.13-5.14, Table 5.3).
    _spec('hip_roll_kp', 100.0, 'N m/rad', 0.0, 10000.0,
          'k_phr, hip roll stiffness towards 0 (eq. 5.14)'),
    _spec('hip_roll_kd', 1.0, 'N m s/rad', 0.0, 1000.0,
          'k_dhr, hip roll damping (eq. 5.14)'),
    _spec('ankle_roll_kp', 200.0, 'N m/rad', 0.0, 10000.0,
          'k_par, ankle roll stiffness towards 0 (eq. 5.13)'),
    _spec('ankle_roll_kd', 2.0, 'N m s/rad', 0.0, 1000.0,
          'k_dar, ankle roll damping (eq. 5.13)'),
    # Joint limits (section 5.5.5).
    _spec('hip_limit', 30.0 * _DEG, 'rad', 0.01, 0.5 * math.pi,
          'hip pitch targets are clamped to [-hip_limit, hip_limit] '
          '(section 5.5.5: 30 deg)'),
    _spec('knee_limit', 50.0 * _DEG, 'rad', 0.01, 2.6,
          'knee targets are clamped to [0, knee_limit] (section 5.5.5: 50 deg)'),
    _spec('limit_stiffness', 50.0, 'N m/rad', 0.0, 10000.0,
          'one-sided spring pushing a hip or knee back once its measured angle is '
          'past the limit; 0 disables it (e.g. when the simulator enforces ranges)'),
    # Torque saturation, per joint type, same for both legs.
    _spec('hip_torque_limit', 10.0, 'N m', 0.0, 1000.0,
          'saturation of the hip pitch torque'),
    _spec('knee_torque_limit', 10.0, 'N m', 0.0, 1000.0,
          'saturation of the knee torque'),
    _spec('ankle_torque_limit', 5.0, 'N m', 0.0, 1000.0,
          'saturation of the ankle pitch torque'),
    _spec('hip_roll_torque_limit', 10.0, 'N m', 0.0, 1000.0,
          'saturation of the hip roll torque'),
    _spec('ankle_roll_torque_limit', 5.0, 'N m', 0.0, 1000.0,
          'saturation of the ankle roll torque'),
    # Stance: the one rule of every node (node_support.stance).
    *STANCE_SPECS,
    # Fallback when inputs are stale, missing or non-finite.
    _spec('safe_damping', 0.2, 'N m s/rad', 0.0, 10.0,
          'joint damping of the safe output (tau = -safe_damping * velocity, '
          'saturated)'),
)
"""Every parameter of the posture controller, in declaration order."""

TARGET_LAG_RANGE_PERIODS = (0, 10)
"""Range of `target_lag_periods` [control periods] (the node's and gait_eval's)."""

NODE_SPECS: tuple[ParameterSpec, ...] = (
    ParameterSpec('joints', list, list(JOINT_NAMES), '',
                  'output order of /effort_controller/commands (joint names)', item=str),
    ParameterSpec('mode', str, 'sync', '', "'sync' (pair inputs by stamp) or 'realtime' "
                  '(newest inputs)', choices=('sync', 'realtime')),
    ParameterSpec('input_timeout', float, 0.05, 's', 'realtime mode: inputs older than '
                  'this give the safe output (sim time)', 0.001, 60.0),
    ParameterSpec('sync_wait_timeout', float, 1.0, 's', 'sync mode: wait this long for '
                  'the rest of a tick before answering with the safe output (wall clock)',
                  0.001, 60.0),
    ParameterSpec('target_lag_periods', int, 0, '', 'sync mode: answer the state of tick n '
                  'with the CPG targets of the state of tick n - target_lag_periods (the '
                  "first state's until there is one); 1 pipelines the loop: cpg_node and this "
                  'node answer a state side by side, a tick is two hops instead of three '
                  '(gait_eval --target-lag-periods computes the same run); realtime mode '
                  'takes the newest targets', *TARGET_LAG_RANGE_PERIODS),
)
"""posture_controller_node's own parameters (the control law's are PARAMETER_SPECS): pure,
so the in-process harness (gait_tools.harness) leaves out exactly these without importing the
node."""

SPECS_BY_NAME: Mapping[str, ParameterSpec] = {spec.name: spec for spec in PARAMETER_SPECS}
"""``PARAMETER_SPECS`` indexed by name."""

SLOPE_TERMS: Mapping[str, tuple[str, ...]] = {
    'uphill flexion': ('uphill_hip_flexion_gain', 'uphill_knee_flexion_gain'),
    'downhill knee flexion': ('downhill_knee_flexion_gain',),
    'heading hold': ('heading_gain',),
    'ground pitch adaptation': ('ground_pitch_adaptation',),
    'slope lean': ('slope_lean_gain',),
}
"""The controller's terms beyond the thesis that act on a slope, and their gains (each 0 in
the thesis)."""


def slope_term_ablations(values: Mapping[str, Any]) -> list[tuple[str, tuple[str, ...]]]:
    """(label, gains to set to 0) for each of SLOPE_TERMS that is on in `values` (a preset's
    controller parameters; a name it lacks has its default) off alone, then all of them off:
    the runs that say what a slope result owes to each term. A term already off is left out."""
    def on(names):
        return any(float(values.get(n, SPECS_BY_NAME[n].default)) != 0.0 for n in names)
    active = {term: names for term, names in SLOPE_TERMS.items() if on(names)}
    cases = [(f'without {term}', names) for term, names in active.items()]
    if len(active) > 1:
        cases.append(('without all of them',
                      tuple(n for names in active.values() for n in names)))
    return cases


def validate_parameter(name: str, value: Any) -> float:
    """Return ``value`` as a float if it is valid for parameter ``name``.

    Raises ValueError for an unknown name, a non-numeric value, or a value outside the
    spec's inclusive range: ``"name=value out of range [min, max] (unit)"``.
    """
    spec = SPECS_BY_NAME.get(name)
    if spec is None:
        raise ValueError(
            f'unknown posture_controller parameter {name!r}; known: '
            f'{", ".join(SPECS_BY_NAME)}')
    # bool is an int subclass; a True gain is a mistake, not 1.0.
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f'{name}={value!r} is not a number ({spec.unit})')
    number = float(value)
    # Written so that NaN fails the check.
    if not (spec.min <= number <= spec.max):
        raise ValueError(
            f'{name}={number!r} out of range [{spec.min!r}, {spec.max!r}] ({spec.unit})')
    return number


@dataclasses.dataclass(frozen=True)
class PostureControllerParams:
    """A complete, validated, immutable set of posture controller parameters.

    Field names, defaults, units and ranges are those of ``PARAMETER_SPECS``. Construction
    validates every field and the cross-constraint
    ``stance_threshold_off <= stance_threshold_on``; use :meth:`from_dict` to build one
    from a partial mapping and :meth:`replace` to change fields.
    """

    hip_kp: float = SPECS_BY_NAME['hip_kp'].default
    hip_kd: float = SPECS_BY_NAME['hip_kd'].default
    knee_kp: float = SPECS_BY_NAME['knee_kp'].default
    knee_kd: float = SPECS_BY_NAME['knee_kd'].default
    ankle_kp: float = SPECS_BY_NAME['ankle_kp'].default
    ankle_kd: float = SPECS_BY_NAME['ankle_kd'].default
    ankle_trunk_kp: float = SPECS_BY_NAME['ankle_trunk_kp'].default
    ankle_trunk_kd: float = SPECS_BY_NAME['ankle_trunk_kd'].default
    ground_pitch_adaptation: float = SPECS_BY_NAME['ground_pitch_adaptation'].default
    slope_lean_gain: float = SPECS_BY_NAME['slope_lean_gain'].default
    uphill_hip_flexion_gain: float = SPECS_BY_NAME['uphill_hip_flexion_gain'].default
    uphill_knee_flexion_gain: float = SPECS_BY_NAME['uphill_knee_flexion_gain'].default
    downhill_knee_flexion_gain: float = SPECS_BY_NAME['downhill_knee_flexion_gain'].default
    heading_gain: float = SPECS_BY_NAME['heading_gain'].default
    hip_roll_kp: float = SPECS_BY_NAME['hip_roll_kp'].default
    hip_roll_kd: float = SPECS_BY_NAME['hip_roll_kd'].default
    ankle_roll_kp: float = SPECS_BY_NAME['ankle_roll_kp'].default
    ankle_roll_kd: float = SPECS_BY_NAME['ankle_roll_kd'].default
    hip_limit: float = SPECS_BY_NAME['hip_limit'].default
    knee_limit: float = SPECS_BY_NAME['knee_limit'].default
    limit_stiffness: float = SPECS_BY_NAME['limit_stiffness'].default
    hip_torque_limit: float = SPECS_BY_NAME['hip_torque_limit'].default
    knee_torque_limit: float = SPECS_BY_NAME['knee_torque_limit'].default
    ankle_torque_limit: float = SPECS_BY_NAME['ankle_torque_limit'].default
    hip_roll_torque_limit: float = SPECS_BY_NAME['hip_roll_torque_limit'].default
    ankle_roll_torque_limit: float = SPECS_BY_NAME['ankle_roll_torque_limit'].default
    stance_threshold_on: float = SPECS_BY_NAME['stance_threshold_on'].default
    stance_threshold_off: float = SPECS_BY_NAME['stance_threshold_off'].default
    safe_damping: float = SPECS_BY_NAME['safe_damping'].default

    def __post_init__(self) -> None:
        """Validate and normalise every field to float; ValueError on the first bad one."""
        for spec in PARAMETER_SPECS:
            object.__setattr__(self, spec.name,
                               validate_parameter(spec.name, getattr(self, spec.name)))
        check_thresholds(self.stance_threshold_on, self.stance_threshold_off)

    @classmethod
    def from_dict(cls, values: Mapping[str, Any]) -> PostureControllerParams:
        """Defaults overridden by ``values``; ValueError naming any unknown keys."""
        unknown = sorted(set(values) - set(SPECS_BY_NAME))
        if unknown:
            raise ValueError(
                f'unknown posture_controller parameter(s): {", ".join(map(str, unknown))}; '
                f'known: {", ".join(SPECS_BY_NAME)}')
        return cls(**values)

    def to_dict(self) -> dict[str, float]:
        """All parameters as a plain ``{name: value}`` dict in spec order."""
        return {spec.name: getattr(self, spec.name) for spec in PARAMETER_SPECS}

    def replace(self, **changes: Any) -> PostureControllerParams:
        """A copy with ``changes`` applied (validated; ValueError on unknown names)."""
        return self.from_dict({**self.to_dict(), **changes})
