"""The Matsuoka CPG of thesis section 5.3 (the chapter 4 models are in :mod:`.matsuoka_networks`).

Sign convention. The thesis writes the inhibition in eq. 4.7 and 4.17 as ``+ w_ij y_j`` but
says w_ij is the strength of an *inhibitory* connection and always positive; eq. 5.1 and
Matsuoka (1985) subtract it. Everywhere here the weights are positive for inhibition and
enter with a minus sign:

    tau  dx_i/dt = -x_i - sum_j w_ij y_j + u_i - beta v_i     (eq. 4.3 / 4.7 / 4.17)
    tau' dv_i/dt = -v_i + y_i                                  (eq. 4.4 / 4.8 / 4.18)
    y_i = max(0, x_i - theta)                                  (eq. 4.5 / 4.9 / 4.19)

:class:`MatsuokaCpg` is the four-oscillator CPG of eq. 5.1-5.3 with the feedback of eq.
5.8-5.9, the object the ROS node and the walking harness step.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping, Sequence

import numpy as np

from .conditions import (
    network_conditions,
    two_neuron_conditions,
    warn_if_failed,
)
from .exports import ReadOnlyExports
from .frequency_tracker import FrequencyTracker
from .integration import float_rk4
from .params import (
    ADAPTATION_FROM_MEMBRANE,
    ADAPTATION_FROM_OUTPUT,
    CPG_JOINT_NAMES,
    MODEL_MATSUOKA,
    PARAMETER_SPECS,
    MatsuokaCpgParams,
    parameter_names,
    validate_parameter,
)
from .velocity_filter import VelocityFilter

#: Initial membrane potential given to the left extensors and right flexors by ``reset()``:
#: a small deterministic asymmetry, so the network leaves its symmetric equilibrium with the
#: legs in antiphase.
INITIAL_ASYMMETRY = 0.1

#: Sum of |state| above which a CPG counts as diverged (state units, rad).
DIVERGENCE_LIMIT = 1.0e6

#: Largest dt one CPG ``step`` integrates (s). A longer gap (a stalled or restarted input,
#: a corrupt stamp) is refused with ValueError: integrating it with the feedback of one
#: state means nothing, and an unbounded dt is unbounded work (1e7 s would be 5e9 RK4
#: substeps). cpg_node does not integrate over such a gap (see its docstring).
MAX_STEP_DT = 1.0


class CpgDivergedError(RuntimeError):
    """The CPG state grew without bound (e.g. adaptation driven by u with strong weights).

    Raised by ``step``; the state is left at the last finite values and every further
    ``step`` raises until ``reset()``.
    """


# -------------------------------------------------------------------------------- the CPG

def cpg_weight_matrix(params: MatsuokaCpgParams) -> np.ndarray:
    """8 x 8 inhibition matrix of eq. 5.1: neurons = extensors then flexors, each in
    CPG_JOINT_NAMES order (l_hip_pitch, l_knee, r_hip_pitch, r_knee)."""
    coupling = np.zeros((4, 4))
    coupling[0, 1] = coupling[1, 0] = params.w_hip_knee
    coupling[2, 3] = coupling[3, 2] = params.w_hip_knee
    coupling[0, 2] = coupling[2, 0] = params.w_left_right
    coupling[1, 3] = coupling[3, 1] = params.w_knee_left_right
    w = np.zeros((8, 8))
    w[:4, :4] = coupling
    w[4:, 4:] = coupling
    w[:4, 4:] = w[4:, :4] = params.w_extensor_flexor * np.eye(4)
    return w


#: Keys of :func:`cpg_conditions` whose failure means an oscillator cannot oscillate alone.
CPG_OSCILLATOR_CONDITION_KEYS = ('4.20a', '4.20b', '4.21')


def cpg_conditions(params: MatsuokaCpgParams) -> dict[str, dict]:
    """Oscillation conditions of the Matsuoka CPG.

    - Each extensor/flexor oscillator taken alone (eq. 4.20-4.21 and Matsuoka 2011 with
      u1 = u2 = tonic_input, w12 = w21 = w_extensor_flexor), and eq. 4.6 for its neurons.
    - The whole isolated 8-neuron network (no feedback): eq. 4.22 per neuron (numbered 1-4
      extensors, 5-8 flexors, CPG_JOINT_NAMES order), eq. 4.23 per connected pair, and the
      all-active equilibrium (beyond the thesis).
    """
    u0 = params.tonic_input
    result = two_neuron_conditions(params.tau_membrane, params.tau_adaptation,
                                   params.adaptation_gain, u0, u0, params.w_extensor_flexor,
                                   params.w_extensor_flexor)
    result.update(network_conditions(params.tau_membrane, params.tau_adaptation,
                                     params.adaptation_gain, [u0] * 8,
                                     cpg_weight_matrix(params)))
    return result


class MatsuokaCpg:
    """Four Matsuoka oscillators for hip and knee pitch of both legs (eq. 5.1-5.3).

    Oscillator order is :data:`CPG_JOINT_NAMES` (l_hip_pitch, l_knee, r_hip_pitch, r_knee).
    For oscillator i with extensor e and flexor f (eq. 5.1-5.3, with ``adaptation_source``):

        tau  du_e/dt = -u_e - beta v_e - w_ef y_f - sum_j w_ij y_e,j - feed_e + u0
        tau' dv_e/dt = -v_e + y_e          ('output', default; eq. 4.4)
                     = -v_e + u_e          ('membrane': eq. 5.2 as printed)
        y_e = max(0, u_e)

    and the same with e and f swapped. Cross inhibition acts between neurons of the same
    type: hip <-> knee of one leg (w_hip_knee = w_hk = w_kh), left hip <-> right hip
    (w_left_right = w_rl = w_lr) and, beyond the thesis, left knee <-> right knee
    (w_knee_left_right, default 0).

    Feedback (eq. 5.8-5.9), computed inside :meth:`step` from the joint state at the start
    of the step and held over it, active for a leg only while its stance flag is True:

        feed_e = +(K_p (theta - theta_0) + K_d dtheta/dt),   feed_f = -(same)

    with K_hp, K_hd for the hips, K_kp, K_kd for the knees. It enters eq. 5.1 with a minus
    sign, so a joint beyond its standing angle inhibits its extensor and excites its flexor.

    Targets (eq. 5.6-5.7, plus an output gain and offset beyond the thesis, defaults 1, 0):

        theta_hat = gain * (y_e - y_f) + offset    [rad]

    In REP 103 axes a positive target extends the hip but flexes the knee: the knee's
    "extensor" neuron drives the positive knee angle. The names follow eq. 5.1, not anatomy.

    With adaptation driven by y, the Table 5.2 set cannot oscillate per oscillator
    (eq. 4.21: w_ef = 2 < 1 + tau/tau' = 2.5) and the isolated network settles to a fixed
    posture; a warning says so at construction. With adaptation driven by u (eq. 5.2 as
    printed) each neuron is a linear filter that lets u and v go negative; for Table 5.2
    this oscillates with bounded amplitude, but strong inhibition or adaptation makes it
    grow without bound: :meth:`step` then raises :class:`CpgDivergedError` instead of
    returning inf/NaN.

    Integration: classical RK4 in plain floats (no numpy in the hot path), one step per call
    when dt <= integration_max_step, else equal substeps.

    Read-only state (numpy arrays of shape (4,) filled from the current state on each
    access; the same array object is reused by the next access, so copy to keep):
    ``u_extensor, u_flexor`` (membrane potentials, rad), ``v_extensor, v_flexor``
    (adaptation), ``y_extensor, y_flexor`` (outputs),
    ``feedback_extensor, feedback_flexor`` (feed terms of the last step), ``targets``.
    Scalars: ``tonic_input`` (u0), ``frequency_hz`` (online estimate from the up-crossings of
    the left hip output y_e - y_f through its running mean, so a rhythm around a bias
    counts; 0.0 until two crossings are seen, and again when none came for two periods),
    ``time`` (s integrated since reset), ``diverged``.
    """

    model = MODEL_MATSUOKA

    def __init__(self, params: MatsuokaCpgParams | Mapping | None = None, *,
                 warn: bool = True):
        if params is None:
            params = MatsuokaCpgParams()
        elif isinstance(params, Mapping):
            params = MatsuokaCpgParams.from_dict(params)
        elif not isinstance(params, MatsuokaCpgParams):
            raise TypeError(f'params must be MatsuokaCpgParams or a mapping, not '
                            f'{type(params).__name__}')
        self._params = params
        self._targets = np.zeros(4)
        self._targets_view = self._targets.view()
        self._targets_view.flags.writeable = False
        self._export = ReadOnlyExports(4)
        self._feedback = [0.0, 0.0, 0.0, 0.0]
        self._velocity_filter = VelocityFilter()
        self._load_coefficients()
        self._conditions = None
        self.warning_message = None
        if warn and params.adaptation_source == ADAPTATION_FROM_OUTPUT:
            self.warning_message = warn_if_failed(
                self.conditions, CPG_OSCILLATOR_CONDITION_KEYS,
                'MatsuokaCpg: an extensor/flexor oscillator cannot oscillate in isolation '
                f'(u1 = u2 = tonic_input = {params.tonic_input:g}, '
                f'w12 = w21 = w_extensor_flexor = {params.w_extensor_flexor:g})',
                'The coupled network may still settle or oscillate: simulate it '
                '(cpg_generator.analysis.run_isolated)', stacklevel=3)
        self._frequency_tracker = FrequencyTracker()
        self.reset()

    # -- parameters -------------------------------------------------------------------------

    @property
    def params(self) -> MatsuokaCpgParams:
        """The parameter set in force (immutable; change values with set_parameter)."""
        return self._params

    def set_parameter(self, name: str, value) -> None:
        """Change a run-time parameter (tonic input, feedback gains, standing angles, output
        gain/offset) without resetting the state. ValueError for a bad value, an unknown
        name, another model's parameter or one that cannot change at run time."""
        check_runtime_change(MODEL_MATSUOKA, name, value)
        self._params = self._params.replace(**{name: value})
        self._load_coefficients()
        self._update_outputs()

    def set_gait_values(self, values: Mapping[str, float]) -> None:
        """Set the values of a gait table row (cpg_generator.speed, which validated them)
        without resetting the state: time constants too, so the rhythm changes speed."""
        self._params = _with_values(self._params, values)
        self._load_coefficients()
        self._update_outputs()

    @property
    def conditions(self) -> dict[str, dict]:
        """Oscillation conditions of the parameters in force (:func:`cpg_conditions`)."""
        if self._conditions is None or self._conditions[0] is not self._params:
            self._conditions = (self._params, cpg_conditions(self._params))
        return self._conditions[1]

    def _load_coefficients(self) -> None:
        p = self._params
        self._gain_hip = p.output_gain_hip
        self._gain_knee = p.output_gain_knee
        self._offset_hip = p.output_offset_hip
        self._offset_knee = p.output_offset_knee
        self._k_hp = p.feedback_hip_position_gain
        self._k_hd = p.feedback_hip_velocity_gain
        self._k_kp = p.feedback_knee_position_gain
        self._k_kd = p.feedback_knee_velocity_gain
        self._velocity_filter.time_constant_s = p.feedback_velocity_time_constant
        self._hip0 = p.standing_hip_angle
        self._knee0 = p.standing_knee_angle
        self._max_step = p.integration_max_step
        self._rk4 = _make_rk4(p)

    # -- state ------------------------------------------------------------------------------

    def reset(self) -> None:
        """Initial state: all zero except the left extensors and the right flexors, which
        start at INITIAL_ASYMMETRY, so the legs start in antiphase. Clears the divergence
        flag, the time and the frequency estimate."""
        a = INITIAL_ASYMMETRY
        # order: u_e (lh, lk, rh, rk), u_f (...), v_e (...), v_f (...)
        self._state = [a, a, 0.0, 0.0, 0.0, 0.0, a, a] + [0.0] * 8
        self._feedback[:] = (0.0, 0.0, 0.0, 0.0)
        self._velocity_filter.reset()
        self._diverged = False
        self.time = 0.0
        self._update_outputs()
        self._frequency_tracker.reset(self._hip_output)

    def _update_outputs(self) -> None:
        s = self._state
        ye0, ye1, ye2, ye3 = (x if x > 0.0 else 0.0 for x in s[0:4])
        yf0, yf1, yf2, yf3 = (x if x > 0.0 else 0.0 for x in s[4:8])
        self._hip_output = ye0 - yf0
        t = self._targets
        t[0] = self._gain_hip * (ye0 - yf0) + self._offset_hip
        t[1] = self._gain_knee * (ye1 - yf1) + self._offset_knee
        t[2] = self._gain_hip * (ye2 - yf2) + self._offset_hip
        t[3] = self._gain_knee * (ye3 - yf3) + self._offset_knee

    @property
    def u_extensor(self) -> np.ndarray:
        """Membrane potentials u_e (rad), CPG_JOINT_NAMES order."""
        return self._export('u_e', self._state[0:4])

    @property
    def u_flexor(self) -> np.ndarray:
        """Membrane potentials u_f (rad)."""
        return self._export('u_f', self._state[4:8])

    @property
    def v_extensor(self) -> np.ndarray:
        """Self-adaptation states v_e (rad)."""
        return self._export('v_e', self._state[8:12])

    @property
    def v_flexor(self) -> np.ndarray:
        """Self-adaptation states v_f (rad)."""
        return self._export('v_f', self._state[12:16])

    @property
    def y_extensor(self) -> np.ndarray:
        """Extensor outputs y_e = max(0, u_e) (rad)."""
        return self._export('y_e', [x if x > 0.0 else 0.0 for x in self._state[0:4]])

    @property
    def y_flexor(self) -> np.ndarray:
        """Flexor outputs y_f = max(0, u_f) (rad)."""
        return self._export('y_f', [x if x > 0.0 else 0.0 for x in self._state[4:8]])

    @property
    def feedback_extensor(self) -> np.ndarray:
        """feed_e of the last step (eq. 5.8-5.9), rad; 0 for a leg not in stance."""
        return self._export('feed_e', self._feedback)

    @property
    def feedback_flexor(self) -> np.ndarray:
        """feed_f = -feed_e of the last step (rad)."""
        return self._export('feed_f', [-x for x in self._feedback])

    @property
    def targets(self) -> np.ndarray:
        """Joint targets theta_hat (rad), CPG_JOINT_NAMES order (read-only view)."""
        return self._targets_view

    @property
    def tonic_input(self) -> float:
        """u0 in force (rad)."""
        return self._params.tonic_input

    @property
    def frequency_hz(self) -> float:
        """Online oscillation frequency estimate from the left hip output (Hz), 0.0 if none
        (FrequencyTracker)."""
        return self._frequency_tracker.frequency_hz

    @property
    def diverged(self) -> bool:
        """True after a step found the state growing without bound (until reset())."""
        return self._diverged

    # -- stepping ---------------------------------------------------------------------------

    def step(self, dt: float, joint_angles: Sequence[float], joint_velocities: Sequence[float],
             stance_left: bool, stance_right: bool) -> np.ndarray:
        """Advance the CPG by ``dt`` seconds and return the joint targets (4,), rad.

        ``joint_angles`` (rad) and ``joint_velocities`` (rad/s) are length-4 sequences in
        CPG_JOINT_NAMES order; the stance flags switch the feedback of each leg on. dt == 0
        returns the current targets without integrating; dt outside [0, MAX_STEP_DT] or any
        non-finite input raises ValueError (naming it). The returned array is the read-only
        ``targets`` view, overwritten by the next call: copy it to keep it.
        Raises CpgDivergedError if the state grows without bound.
        """
        try:
            a0, a1, a2, a3 = joint_angles
            d0, d1, d2, d3 = joint_velocities
        except (TypeError, ValueError):
            raise ValueError('joint_angles and joint_velocities must be length-4 sequences '
                             f'in {CPG_JOINT_NAMES} order') from None
        dt = float(dt)
        a0 = float(a0)
        a1 = float(a1)
        a2 = float(a2)
        a3 = float(a3)
        d0 = float(d0)
        d1 = float(d1)
        d2 = float(d2)
        d3 = float(d3)
        # one check for all nine inputs: a sum of finite floats is finite, inf or nan spread
        if not math.isfinite(dt + a0 + a1 + a2 + a3 + d0 + d1 + d2 + d3):
            _raise_non_finite(dt, (a0, a1, a2, a3), (d0, d1, d2, d3))
        if not 0.0 <= dt <= MAX_STEP_DT:
            raise ValueError(f'dt={dt} out of range [0, {MAX_STEP_DT}] (s)')
        if self._diverged:
            raise CpgDivergedError('MatsuokaCpg diverged earlier; call reset()')
        if dt == 0.0:
            return self._targets_view
        d0, d1, d2, d3 = self._velocity_filter.update(dt, d0, d1, d2, d3)
        feedback = self._feedback
        if stance_left:
            fe0 = self._k_hp * (a0 - self._hip0) + self._k_hd * d0
            fe1 = self._k_kp * (a1 - self._knee0) + self._k_kd * d1
        else:
            fe0 = fe1 = 0.0
        if stance_right:
            fe2 = self._k_hp * (a2 - self._hip0) + self._k_hd * d2
            fe3 = self._k_kp * (a3 - self._knee0) + self._k_kd * d3
        else:
            fe2 = fe3 = 0.0
        feedback[0] = fe0
        feedback[1] = fe1
        feedback[2] = fe2
        feedback[3] = fe3
        rk4 = self._rk4
        s = self._state
        if dt <= self._max_step:
            s = rk4(s, dt, fe0, fe1, fe2, fe3)
        else:
            substeps = math.ceil(dt / self._max_step - 1e-9)
            h = dt / substeps
            for _ in range(substeps):
                s = rk4(s, h, fe0, fe1, fe2, fe3)
        if not sum(map(abs, s)) < DIVERGENCE_LIMIT:  # also catches nan
            self._diverged = True
            raise CpgDivergedError(
                f'MatsuokaCpg diverged at t={self.time + dt:.6g} s: sum |state| exceeds '
                f'{DIVERGENCE_LIMIT:g} (adaptation_source={self._params.adaptation_source!r}'
                '; adaptation driven by the membrane potential, eq. 5.2 as printed, is not '
                'bounded)')
        self._state = s
        self.time += dt
        self._update_outputs()
        self._frequency_tracker.update(self.time, dt, self._hip_output)
        return self._targets_view


def _with_values(params, values: Mapping[str, float]):
    """A copy of the frozen parameter set `params` with `values` (checked by the caller: the
    gait table validated every row, and a value between two valid ones is valid)."""
    changed = copy.copy(params)
    for name, value in values.items():
        object.__setattr__(changed, name, value)
    return changed


def check_runtime_change(model: str, name: str, value) -> None:
    """Raise ValueError unless ``name`` is a run-time parameter of ``model`` and ``value`` is
    valid for it."""
    if name not in PARAMETER_SPECS:
        validate_parameter(name, value)  # raises: unknown parameter, lists the known ones
    if name not in parameter_names(model):
        raise ValueError(f'{name!r} is not a parameter of the {model} CPG')
    validate_parameter(name, value)
    if not PARAMETER_SPECS[name].runtime:
        raise ValueError(f'{name} cannot change at run time; build a new CPG with it')


def _raise_non_finite(dt, angles, velocities):
    if not math.isfinite(dt):
        raise ValueError(f'dt={dt} must be finite (s)')
    for label, values, unit in (('joint_angles', angles, 'rad'),
                                ('joint_velocities', velocities, 'rad/s')):
        for name, value in zip(CPG_JOINT_NAMES, values):
            if not math.isfinite(value):
                raise ValueError(f'{label}[{name}]={value} must be finite ({unit})')
    # every input finite, but their sum overflowed: name the largest one
    label, name, value, unit = max(
        ((label, name, value, unit) for label, values, unit in (
            ('joint_angles', angles, 'rad'), ('joint_velocities', velocities, 'rad/s'))
         for name, value in zip(CPG_JOINT_NAMES, values)), key=lambda item: abs(item[2]))
    raise ValueError(f'{label}[{name}]={value} is too large: the inputs overflow float '
                     f'arithmetic ({unit})')


def _make_rk4(p: MatsuokaCpgParams):
    """Build the float RK4 step of eq. 5.1-5.3 with the coefficients of ``p`` bound as
    closure constants (attribute look-ups in the hot loop cost more than the arithmetic)."""
    u0 = p.tonic_input
    beta = p.adaptation_gain
    inv_tau = 1.0 / p.tau_membrane
    inv_tau_a = 1.0 / p.tau_adaptation
    wef = p.w_extensor_flexor
    whk = p.w_hip_knee
    wlr = p.w_left_right
    wkk = p.w_knee_left_right
    from_membrane = p.adaptation_source == ADAPTATION_FROM_MEMBRANE

    def derivative(s, fe0, fe1, fe2, fe3):
        ue0, ue1, ue2, ue3, uf0, uf1, uf2, uf3, ve0, ve1, ve2, ve3, vf0, vf1, vf2, vf3 = s
        ye0 = ue0 if ue0 > 0.0 else 0.0
        ye1 = ue1 if ue1 > 0.0 else 0.0
        ye2 = ue2 if ue2 > 0.0 else 0.0
        ye3 = ue3 if ue3 > 0.0 else 0.0
        yf0 = uf0 if uf0 > 0.0 else 0.0
        yf1 = uf1 if uf1 > 0.0 else 0.0
        yf2 = uf2 if uf2 > 0.0 else 0.0
        yf3 = uf3 if uf3 > 0.0 else 0.0
        if from_membrane:
            ae0, ae1, ae2, ae3, af0, af1, af2, af3 = ue0, ue1, ue2, ue3, uf0, uf1, uf2, uf3
        else:
            ae0, ae1, ae2, ae3, af0, af1, af2, af3 = ye0, ye1, ye2, ye3, yf0, yf1, yf2, yf3
        # oscillators: 0 l_hip, 1 l_knee, 2 r_hip, 3 r_knee; feed_f = -feed_e
        return (
            (u0 - ue0 - beta * ve0 - wef * yf0 - whk * ye1 - wlr * ye2 - fe0) * inv_tau,
            (u0 - ue1 - beta * ve1 - wef * yf1 - whk * ye0 - wkk * ye3 - fe1) * inv_tau,
            (u0 - ue2 - beta * ve2 - wef * yf2 - whk * ye3 - wlr * ye0 - fe2) * inv_tau,
            (u0 - ue3 - beta * ve3 - wef * yf3 - whk * ye2 - wkk * ye1 - fe3) * inv_tau,
            (u0 - uf0 - beta * vf0 - wef * ye0 - whk * yf1 - wlr * yf2 + fe0) * inv_tau,
            (u0 - uf1 - beta * vf1 - wef * ye1 - whk * yf0 - wkk * yf3 + fe1) * inv_tau,
            (u0 - uf2 - beta * vf2 - wef * ye2 - whk * yf3 - wlr * yf0 + fe2) * inv_tau,
            (u0 - uf3 - beta * vf3 - wef * ye3 - whk * yf2 - wkk * yf1 + fe3) * inv_tau,
            (ae0 - ve0) * inv_tau_a, (ae1 - ve1) * inv_tau_a,
            (ae2 - ve2) * inv_tau_a, (ae3 - ve3) * inv_tau_a,
            (af0 - vf0) * inv_tau_a, (af1 - vf1) * inv_tau_a,
            (af2 - vf2) * inv_tau_a, (af3 - vf3) * inv_tau_a,
        )

    return float_rk4(derivative)
