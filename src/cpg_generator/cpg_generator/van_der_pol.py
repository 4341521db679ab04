"""Van der Pol neural oscillators: thesis section 4.2.1 and appendix A.

- :class:`VanDerPolOscillator`: x'' - mu (rho^2 - x^2) x' + g^2 x = q (eq. 4.24 with an
  optional constant drive q, Fig. 4.7-4.9).
- :class:`VanDerPolCpg`: the four coupled oscillators of appendix A (eq. A.1-A.8, Table
  A.1), outputs mapped linearly to the hip and knee angle ranges, with the same ``step``
  interface as :class:`~cpg_generator.matsuoka.MatsuokaCpg`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from .exports import ReadOnlyExports
from .frequency_tracker import FrequencyTracker
from .integration import Rk4, float_rk4
from .matsuoka import (
    DIVERGENCE_LIMIT,
    CpgDivergedError,
    MAX_STEP_DT,
    _raise_non_finite,
    _with_values,
    check_runtime_change,
)
from .params import CPG_JOINT_NAMES, MODEL_VAN_DER_POL, VanDerPolCpgParams
from .velocity_filter import VelocityFilter


class VanDerPolOscillator:
    """One Van der Pol oscillator, x'' - mu (rho^2 - x^2) x' + g^2 x = q (eq. 4.24, q = 0).

    ``damping`` is mu, ``amplitude_scale`` rho (the limit cycle amplitude is about 2 rho),
    ``angular_frequency`` g (rad/s), ``drive`` q. Integrated by RK4 in substeps of at most
    ``max_step``. Every initial state except the equilibrium reaches the same limit cycle
    (Fig. 4.8).
    """

    def __init__(self, damping: float = 1.0, amplitude_scale: float = 1.0,
                 angular_frequency: float = 1.0, drive: float = 0.0,
                 initial_state: Sequence[float] = (1.0, 0.0), max_step: float = 0.01):
        for label, value in (('damping', damping), ('amplitude_scale', amplitude_scale),
                             ('angular_frequency', angular_frequency)):
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f'{label}={value} must be finite and >= 0')
        if not math.isfinite(drive):
            raise ValueError(f'drive={drive} must be finite')
        self.damping = float(damping)
        self.amplitude_scale = float(amplitude_scale)
        self.angular_frequency = float(angular_frequency)
        self.drive = float(drive)
        self._initial = np.array(initial_state, dtype=float).reshape(2)
        self._state = self._initial.copy()
        self._rk4 = Rk4(self._derivative, 2, max_step)
        self.time = 0.0

    def _derivative(self, state: np.ndarray, out: np.ndarray) -> None:
        x = state[0]
        xdot = state[1]
        out[0] = xdot
        out[1] = (self.drive + self.damping * (self.amplitude_scale ** 2 - x * x) * xdot
                  - self.angular_frequency ** 2 * x)

    def reset(self, initial_state: Sequence[float] | None = None) -> None:
        """Back to ``initial_state`` (default: the constructor's), time 0."""
        if initial_state is not None:
            self._initial = np.array(initial_state, dtype=float).reshape(2)
        self._state[:] = self._initial
        self.time = 0.0

    @property
    def state(self) -> tuple[float, float]:
        """(x, dx/dt)."""
        return float(self._state[0]), float(self._state[1])

    def step(self, dt: float) -> float:
        """Advance by ``dt`` seconds; return x."""
        self._rk4.advance(self._state, float(dt))
        self.time += dt
        return float(self._state[0])

    def simulate(self, duration: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """Run from the current state; return times (n+1,) and states (n+1, 2) = (x, x')."""
        if not (math.isfinite(dt) and dt > 0.0 and math.isfinite(duration) and duration > 0):
            raise ValueError(f'duration={duration} and dt={dt} must be > 0 (s)')
        steps = int(round(duration / dt))
        times = self.time + dt * np.arange(steps + 1)
        states = np.empty((steps + 1, 2))
        states[0] = self._state
        for k in range(1, steps + 1):
            self._rk4.advance(self._state, dt)
            states[k] = self._state
        self.time = float(times[-1])
        if not np.all(np.isfinite(states)):
            raise CpgDivergedError('Van der Pol state not finite')
        return times, states


class VanDerPolCpg:
    """Four coupled Van der Pol oscillators for hip and knee pitch (appendix A).

    Oscillators NO1..NO4 are l_hip_pitch, l_knee, r_hip_pitch, r_knee (CPG_JOINT_NAMES);
    Table A.1 gives NO1 = NO3 (hips: mu 1, rho 2, g 17, q 12) and NO2 = NO4 (knees: mu 2,
    rho 1, g 20, q -20). Each oscillator is inhibited by its two neighbours only (NO1 by
    NO2 and NO3, never NO4):

        x_i'' - mu_i (rho_i^2 - xbar_i^2) x_i' + g_i^2 (xbar_i + c_i feed_i) = q_i
        xbar_1 = x_1 - l12 x_2 - l13 x_3      xbar_2 = x_2 - l21 x_1 - l24 x_4
        xbar_3 = x_3 - l31 x_1 - l34 x_4      xbar_4 = x_4 - l42 x_2 - l43 x_3

    The printed eq. A.1-A.8 have typos, corrected here to their evident intent: A.1-A.4 use
    x_a in all four stiffness terms (each oscillator uses its own xbar: x_a, x_b, x_c,
    x_d), A.7 and A.8 are both labelled x_d (the first is x_c), and A.5-A.8 all use
    lambda_21 and lambda_31 (each uses the weights of its own connections, lambda_ij from j
    to i, as Table A.1 lists them). Table A.1: l13 = l31 = 0.2 (hips), l24 = l42 = 0.2
    (knees), l12 = l21 = l34 = l43 = -0.2 (hip-knee).

    Output mapping (appendix A: hip -50..50 deg, knee 25..45 deg): the oscillator state is
    mapped linearly, x_i = -2 rho_i -> angle_min, x_i = +2 rho_i -> angle_max (a lone
    oscillator's limit cycle spans about +-2 rho); the coupled network's actual excursion
    differs somewhat and is not clipped. Then, beyond the thesis,
    target = output_gain * mapped + output_offset (defaults 1, 0).

    Feedback, beyond the thesis (appendix A has none; the ``vdp_appendix_a`` preset sets the
    gains to 0): feed_i = K_p (theta_i - theta_0) + K_d theta_i' as in eq. 5.8-5.9, active in
    stance, divided by the mapping's rad per unit of x (c_i) and added to xbar_i in the
    stiffness term, so a steady feed of F rad shifts that joint's target by about -F rad.

    State attributes (read-only numpy arrays (4,), CPG_JOINT_NAMES order, filled on each
    access into a reused array: copy to keep): ``u_extensor`` = x_i, ``v_extensor`` = x_i',
    ``u_flexor`` = xbar_i (coupled state), ``v_flexor`` = 0, ``y_extensor`` = mapped angle
    (rad), ``y_flexor`` = 0 (so targets = gain * (y_e - y_f) + offset as for Matsuoka),
    ``feedback_extensor`` = feed_i, ``feedback_flexor`` = -feed_i, ``targets``.
    ``tonic_input`` is 0.0 (this model has per oscillator drives q_i instead),
    ``frequency_hz`` is estimated from x_1 (left hip) as in
    the Matsuoka CPG.
    """

    model = MODEL_VAN_DER_POL

    #: Initial (x_1..x_4) of reset(): hips and knees displaced, left/right in antiphase.
    INITIAL_POSITIONS = (1.0, 0.5, -1.0, -0.5)

    def __init__(self, params: VanDerPolCpgParams | Mapping | None = None):
        if params is None:
            params = VanDerPolCpgParams()
        elif isinstance(params, Mapping):
            params = VanDerPolCpgParams.from_dict(params)
        elif not isinstance(params, VanDerPolCpgParams):
            raise TypeError(f'params must be VanDerPolCpgParams or a mapping, not '
                            f'{type(params).__name__}')
        self._params = params
        self._targets = np.zeros(4)
        self._targets_view = self._targets.view()
        self._targets_view.flags.writeable = False
        self._export = ReadOnlyExports(4)
        self._feedback = [0.0, 0.0, 0.0, 0.0]
        self.conditions: dict = {}  # no analytic oscillation conditions in the thesis
        self.warning_message = None
        self._velocity_filter = VelocityFilter()
        self._load_coefficients()
        self._frequency_tracker = FrequencyTracker()
        self.reset()

    @property
    def params(self) -> VanDerPolCpgParams:
        """The parameter set in force."""
        return self._params

    def set_parameter(self, name: str, value) -> None:
        """Change a run-time parameter (feedback gains, standing angles, output gain/offset)
        without resetting the state; ValueError otherwise."""
        check_runtime_change(MODEL_VAN_DER_POL, name, value)
        self._params = self._params.replace(**{name: value})
        self._load_coefficients()
        self._update_outputs()

    def set_gait_values(self, values: Mapping[str, float]) -> None:
        """Set the values of a gait table row (cpg_generator.speed, which validated them)
        without resetting the state."""
        self._params = _with_values(self._params, values)
        self._load_coefficients()
        self._update_outputs()

    def _load_coefficients(self) -> None:
        p = self._params
        rho = (p.vdp_amplitude_scale_hip, p.vdp_amplitude_scale_knee) * 2
        low = (p.vdp_hip_angle_min, p.vdp_knee_angle_min) * 2
        high = (p.vdp_hip_angle_max, p.vdp_knee_angle_max) * 2
        self._map_mid = [0.5 * (lo + hi) for lo, hi in zip(low, high)]
        # rad of target per unit of x
        self._map_scale = [0.5 * (hi - lo) / (2.0 * r) for lo, hi, r in zip(low, high, rho)]
        self._gain = [p.output_gain_hip, p.output_gain_knee] * 2
        self._offset = [p.output_offset_hip, p.output_offset_knee] * 2
        self._k_hp = p.feedback_hip_position_gain
        self._k_hd = p.feedback_hip_velocity_gain
        self._k_kp = p.feedback_knee_position_gain
        self._k_kd = p.feedback_knee_velocity_gain
        self._velocity_filter.time_constant_s = p.feedback_velocity_time_constant
        self._hip0 = p.standing_hip_angle
        self._knee0 = p.standing_knee_angle
        self._inv_scale = [1.0 / c for c in self._map_scale]
        self._max_step = p.integration_max_step
        self._rk4 = _make_rk4(p)

    def reset(self) -> None:
        """Initial state INITIAL_POSITIONS with zero velocities; clears time, divergence flag
        and frequency estimate."""
        self._state = list(self.INITIAL_POSITIONS) + [0.0] * 4
        self._feedback[:] = (0.0, 0.0, 0.0, 0.0)
        self._velocity_filter.reset()
        self._diverged = False
        self.time = 0.0
        self._update_outputs()
        self._frequency_tracker.reset(self._state[0])

    def _mapped(self) -> list[float]:
        s = self._state
        return [m + c * x for m, c, x in zip(self._map_mid, self._map_scale, s[0:4])]

    def _update_outputs(self) -> None:
        mapped = self._mapped()
        t = self._targets
        for i in range(4):
            t[i] = self._gain[i] * mapped[i] + self._offset[i]

    def _coupled(self) -> list[float]:
        p = self._params
        x1, x2, x3, x4 = self._state[0:4]
        lhk = p.vdp_coupling_hip_knee
        lhh = p.vdp_coupling_left_right_hip
        lkk = p.vdp_coupling_left_right_knee
        return [x1 - lhk * x2 - lhh * x3, x2 - lhk * x1 - lkk * x4,
                x3 - lhh * x1 - lhk * x4, x4 - lkk * x2 - lhk * x3]

    @property
    def u_extensor(self) -> np.ndarray:
        """Oscillator states x_i."""
        return self._export('u_e', self._state[0:4])

    @property
    def v_extensor(self) -> np.ndarray:
        """Oscillator velocities x_i' (1/s)."""
        return self._export('v_e', self._state[4:8])

    @property
    def u_flexor(self) -> np.ndarray:
        """Coupled states xbar_i (x_a..x_d of eq. A.5-A.8)."""
        return self._export('u_f', self._coupled())

    @property
    def v_flexor(self) -> np.ndarray:
        """Unused by this model: zeros."""
        return self._export('v_f', (0.0, 0.0, 0.0, 0.0))

    @property
    def y_extensor(self) -> np.ndarray:
        """Mapped outputs (rad) before output gain and offset."""
        return self._export('y_e', self._mapped())

    @property
    def y_flexor(self) -> np.ndarray:
        """Unused by this model: zeros."""
        return self._export('y_f', (0.0, 0.0, 0.0, 0.0))

    @property
    def feedback_extensor(self) -> np.ndarray:
        """feed_i of the last step (rad); 0 for a leg not in stance."""
        return self._export('feed_e', self._feedback)

    @property
    def feedback_flexor(self) -> np.ndarray:
        """-feed_i of the last step (rad)."""
        return self._export('feed_f', [-x for x in self._feedback])

    @property
    def targets(self) -> np.ndarray:
        """Joint targets (rad), CPG_JOINT_NAMES order (read-only view)."""
        return self._targets_view

    @property
    def tonic_input(self) -> float:
        """0.0: this model has no tonic input (its drives are the q_i)."""
        return 0.0

    @property
    def frequency_hz(self) -> float:
        """Online frequency estimate from x_1 (Hz), 0.0 until known (FrequencyTracker)."""
        return self._frequency_tracker.frequency_hz

    @property
    def diverged(self) -> bool:
        """True after a step found the state growing without bound (until reset())."""
        return self._diverged

    def step(self, dt: float, joint_angles: Sequence[float], joint_velocities: Sequence[float],
             stance_left: bool, stance_right: bool) -> np.ndarray:
        """Advance by ``dt`` seconds and return the joint targets (4,), rad.

        Same contract as :meth:`MatsuokaCpg.step`: length-4 inputs in CPG_JOINT_NAMES order,
        dt == 0 returns the current targets, dt outside [0, MAX_STEP_DT] or non-finite
        input -> ValueError,
        CpgDivergedError if the state grows without bound.
        """
        try:
            a0, a1, a2, a3 = joint_angles
            d0, d1, d2, d3 = joint_velocities
        except (TypeError, ValueError):
            raise ValueError('joint_angles and joint_velocities must be length-4 sequences '
                             f'in {CPG_JOINT_NAMES} order') from None
        dt = float(dt)
        a0, a1, a2, a3 = float(a0), float(a1), float(a2), float(a3)
        d0, d1, d2, d3 = float(d0), float(d1), float(d2), float(d3)
        if not math.isfinite(dt + a0 + a1 + a2 + a3 + d0 + d1 + d2 + d3):
            _raise_non_finite(dt, (a0, a1, a2, a3), (d0, d1, d2, d3))
        if not 0.0 <= dt <= MAX_STEP_DT:
            raise ValueError(f'dt={dt} out of range [0, {MAX_STEP_DT}] (s)')
        if self._diverged:
            raise CpgDivergedError('VanDerPolCpg diverged earlier; call reset()')
        if dt == 0.0:
            return self._targets_view
        d0, d1, d2, d3 = self._velocity_filter.update(dt, d0, d1, d2, d3)
        fb = self._feedback
        if stance_left:
            fb[0] = self._k_hp * (a0 - self._hip0) + self._k_hd * d0
            fb[1] = self._k_kp * (a1 - self._knee0) + self._k_kd * d1
        else:
            fb[0] = fb[1] = 0.0
        if stance_right:
            fb[2] = self._k_hp * (a2 - self._hip0) + self._k_hd * d2
            fb[3] = self._k_kp * (a3 - self._knee0) + self._k_kd * d3
        else:
            fb[2] = fb[3] = 0.0
        inv = self._inv_scale
        f0, f1, f2, f3 = fb[0] * inv[0], fb[1] * inv[1], fb[2] * inv[2], fb[3] * inv[3]
        s = self._state
        if dt <= self._max_step:
            s = self._rk4(s, dt, f0, f1, f2, f3)
        else:
            substeps = math.ceil(dt / self._max_step - 1e-9)
            h = dt / substeps
            for _ in range(substeps):
                s = self._rk4(s, h, f0, f1, f2, f3)
        if not sum(map(abs, s)) < DIVERGENCE_LIMIT:
            self._diverged = True
            raise CpgDivergedError(f'VanDerPolCpg diverged at t={self.time + dt:.6g} s: '
                                   f'sum |state| exceeds {DIVERGENCE_LIMIT:g}')
        self._state = s
        self.time += dt
        self._update_outputs()
        self._frequency_tracker.update(self.time, dt, s[0])
        return self._targets_view

def _make_rk4(p: VanDerPolCpgParams):
    """Float RK4 step of eq. A.1-A.8 (typos corrected) with the coefficients of ``p``."""
    mu_h, mu_k = p.vdp_damping_hip, p.vdp_damping_knee
    rho2_h, rho2_k = p.vdp_amplitude_scale_hip ** 2, p.vdp_amplitude_scale_knee ** 2
    g2_h, g2_k = p.vdp_angular_frequency_hip ** 2, p.vdp_angular_frequency_knee ** 2
    q_h, q_k = p.vdp_drive_hip, p.vdp_drive_knee
    lhh = p.vdp_coupling_left_right_hip
    lhk = p.vdp_coupling_hip_knee
    lkk = p.vdp_coupling_left_right_knee

    def derivative(s, f0, f1, f2, f3):
        x1, x2, x3, x4, v1, v2, v3, v4 = s
        xa = x1 - lhk * x2 - lhh * x3
        xb = x2 - lhk * x1 - lkk * x4
        xc = x3 - lhh * x1 - lhk * x4
        xd = x4 - lkk * x2 - lhk * x3
        return (v1, v2, v3, v4,
                q_h + mu_h * (rho2_h - xa * xa) * v1 - g2_h * (xa + f0),
                q_k + mu_k * (rho2_k - xb * xb) * v2 - g2_k * (xb + f1),
                q_h + mu_h * (rho2_h - xc * xc) * v3 - g2_h * (xc + f2),
                q_k + mu_k * (rho2_k - xd * xd) * v4 - g2_k * (xd + f3))

    return float_rk4(derivative)
