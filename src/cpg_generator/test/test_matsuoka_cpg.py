"""The four-oscillator Matsuoka CPG of eq. 5.1-5.3 with the feedback of eq. 5.8-5.9."""

import itertools
import math
import warnings

import numpy as np
import pytest

from cpg_generator.analysis import amplitude, frequency_hz, phase_lag_deg, run_isolated
from cpg_generator.conditions import OscillationConditionWarning
from cpg_generator.factory import cpg_from_preset
from cpg_generator.matsuoka import INITIAL_ASYMMETRY, CpgDivergedError, MatsuokaCpg
from cpg_generator.params import CPG_JOINT_NAMES, MatsuokaCpgParams

ZEROS = (0.0, 0.0, 0.0, 0.0)
#: An oscillating set found by hand: w_ef above 1 + tau/tau' = 2.5 (eq. 4.21).
OSCILLATING = dict(w_extensor_flexor=2.6)


def quiet_cpg(**values):
    with warnings.catch_warnings():
        warnings.simplefilter('ignore', OscillationConditionWarning)
        return MatsuokaCpg(values)


def test_thesis_preset_warns_naming_eq_4_21():
    with pytest.warns(OscillationConditionWarning) as record:
        cpg = cpg_from_preset('thesis')
    message = str(record[0].message)
    assert 'eq. 4.21' in message
    assert 'value 2,' in message and 'bound 2.5' in message and 'margin -0.5' in message
    assert cpg.conditions['4.21']['holds'] is False
    assert cpg.conditions['matsuoka2011_lower']['holds'] is False
    assert cpg.conditions['matsuoka2011_upper']['holds'] is True
    assert cpg.warning_message == message


def cpg_inhibition(p: MatsuokaCpgParams) -> np.ndarray:
    """W[i, j] >= 0: inhibition of neuron i by neuron j in eq. 5.1 (without feedback).

    Neurons: the extensors of l_hip, l_knee, r_hip, r_knee, then their flexors. Each
    extensor and its flexor inhibit each other (w_ef); within a leg the hip and knee neurons
    of the same kind (w_hk); the two hips' neurons of the same kind (w_lr), and the knees'
    (w_knee_left_right).
    """
    w = np.zeros((8, 8))
    for kind, other in ((0, 4), (4, 0)):
        for joint in range(4):
            w[kind + joint, other + joint] = p.w_extensor_flexor
        for a, b, weight in ((0, 1, p.w_hip_knee), (2, 3, p.w_hip_knee),
                             (0, 2, p.w_left_right), (1, 3, p.w_knee_left_right)):
            w[kind + a, kind + b] = w[kind + b, kind + a] = weight
    return w


def cpg_equilibria(p: MatsuokaCpgParams):
    """Every equilibrium of eq. 5.1-5.3 without feedback, adaptation driven by y (eq. 4.4).

    At rest v = y, so an active neuron (y = u > 0) has (1 + beta) y_i + sum_j W_ij y_j = u0
    and a silent one u0 - sum_j W_ij y_j <= 0: one linear solve per set of active neurons.
    Yields (joint targets y_e - y_f, largest real part of the eigenvalues of the linearised
    dynamics there: < 0 is a stable rest).
    """
    w, beta, u0 = cpg_inhibition(p), p.adaptation_gain, p.tonic_input
    for active in itertools.product((False, True), repeat=8):
        on = np.array(active)
        y = np.zeros(8)
        if on.any():
            y[on] = np.linalg.solve((1 + beta) * np.eye(8)[np.ix_(on, on)] + w[np.ix_(on, on)],
                                    np.full(on.sum(), u0))
        u = u0 - beta * y - w @ y
        if not (np.all(y[on] > 0) and np.all(u[~on] <= 0)):
            continue
        slope = np.diag(on.astype(float))           # dy/du
        jacobian = np.block([
            [(-np.eye(8) - w @ slope) / p.tau_membrane, -beta * np.eye(8) / p.tau_membrane],
            [slope / p.tau_adaptation, -np.eye(8) / p.tau_adaptation]])
        yield y[:4] - y[4:], float(np.linalg.eigvals(jacobian).real.max())


def test_thesis_preset_settles_in_isolation():
    """Table 5.2 (eq. 4.21 fails) without feedback settles to the stable rest of eq. 5.1-5.3.

    The rests, derived above by linear algebra and not from a run: the symmetric one (every
    neuron active, targets 0) is unstable, and there are two stable ones, mirror images:
    hips +-25/22 = +-1.136 rad, knees -+25/44 = -+0.568 rad. The initial asymmetry of
    reset() (left extensors, right flexors ahead) picks the one with the left hip extended.
    """
    with warnings.catch_warnings():
        warnings.simplefilter('ignore', OscillationConditionWarning)
        cpg = cpg_from_preset('thesis')
    rests = list(cpg_equilibria(cpg.params))
    stable = [targets for targets, growth in rests if growth < 0]
    assert len(rests) == 3 and len(stable) == 2
    assert [np.allclose(t, 0) for t, growth in rests if growth > 0] == [True]
    left_extended = next(t for t in stable if t[0] > 0)
    np.testing.assert_allclose(left_extended, [25 / 22, -25 / 44, -25 / 22, 25 / 44],
                               atol=1e-12)
    _, targets = run_isolated(cpg, 20.0, 0.002)
    assert cpg.frequency_hz == 0.0
    last = targets[-2500:]
    assert max(amplitude(last[:, i]) for i in range(4)) < 1e-4
    np.testing.assert_allclose(targets[-1], left_extended, atol=1e-6)


def reference_isolated_run(p: MatsuokaCpgParams, duration: float, dt: float) -> np.ndarray:
    """Joint targets y_e - y_f of eq. 5.1-5.3 without feedback, integrated here on their own.

    A second transcription of the equations in matrix form (cpg_inhibition), with its own
    fixed-step RK4 and the initial state reset() documents; nothing of MatsuokaCpg's
    integration is used.
    """
    w, beta, u0 = cpg_inhibition(p), p.adaptation_gain, p.tonic_input
    from_membrane = p.adaptation_source == 'membrane'

    def derivative(state):
        u, v = state[:8], state[8:]
        y = np.maximum(u, 0.0)
        return np.concatenate([(u0 - u - beta * v - w @ y) / p.tau_membrane,
                               ((u if from_membrane else y) - v) / p.tau_adaptation])

    state = np.zeros(16)
    state[[0, 1, 6, 7]] = INITIAL_ASYMMETRY   # left extensors, right flexors
    steps = int(round(duration / dt))
    out = np.zeros((steps, 4))
    for k in range(steps):
        k1 = derivative(state)
        k2 = derivative(state + 0.5 * dt * k1)
        k3 = derivative(state + 0.5 * dt * k2)
        k4 = derivative(state + dt * k3)
        state = state + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        y = np.maximum(state[:8], 0.0)
        out[k] = y[:4] - y[4:]
    return out


def test_thesis_numbers_with_membrane_driven_adaptation_oscillate_bounded():
    """Eq. 5.2 as printed (v driven by u) with Table 5.2 oscillates, bounded, at 1.6 Hz.

    The thesis gives no frequency for this variant: 1.6 Hz and +-2.25 rad at the hips are
    what the equations give, checked here against a separate integration of them
    (reference_isolated_run, at half the step), not against the code's own output.
    """
    cpg = cpg_from_preset('thesis', adaptation_source='membrane')
    assert cpg.warning_message is None  # the conditions are derived for y-driven adaptation
    _, targets = run_isolated(cpg, 40.0, 0.002)
    early, late = targets[5000:10000, 0], targets[-5000:, 0]
    reference = reference_isolated_run(cpg.params, 40.0, 0.001)[-10000:]
    assert frequency_hz(late, 0.002) == pytest.approx(frequency_hz(reference[:, 0], 0.001),
                                                      rel=1e-3)
    assert amplitude(late) == pytest.approx(amplitude(reference[:, 0]), rel=1e-3)
    assert amplitude(targets[-5000:, 1]) == pytest.approx(amplitude(reference[:, 1]),
                                                          rel=1e-3)
    assert frequency_hz(late, 0.002) == pytest.approx(1.6, abs=0.1)   # README, thesis.yaml
    assert amplitude(late) == pytest.approx(amplitude(early), rel=1e-3)  # neither grows ...
    assert 1.0 < amplitude(late) < 5.0  # ... nor dies
    assert abs(phase_lag_deg(late, targets[-5000:, 2], 0.002)) == pytest.approx(180, abs=2)


def test_membrane_driven_adaptation_can_diverge_and_raises():
    cpg = MatsuokaCpg(dict(adaptation_source='membrane', w_extensor_flexor=4.97,
                           w_hip_knee=3.65, w_left_right=2.43, adaptation_gain=5.97))
    with pytest.raises(CpgDivergedError, match='membrane'):
        for _ in range(20000):
            targets = cpg.step(0.002, ZEROS, ZEROS, False, False)
            assert np.all(np.isfinite(targets))
    assert cpg.diverged
    assert np.all(np.isfinite(cpg.targets))
    with pytest.raises(CpgDivergedError, match='reset'):
        cpg.step(0.001, ZEROS, ZEROS, False, False)
    cpg.reset()
    assert not cpg.diverged
    cpg.step(0.001, ZEROS, ZEROS, False, False)


def test_oscillating_set_rhythm_and_online_frequency():
    cpg = quiet_cpg(**OSCILLATING)
    times, targets = run_isolated(cpg, 12.0, 0.001)
    late = targets[6000:]
    f = frequency_hz(late[:, 0], 0.001)
    assert f > 0.5
    assert cpg.frequency_hz == pytest.approx(f, rel=0.02)
    assert abs(phase_lag_deg(late[:, 0], late[:, 2], 0.001)) == pytest.approx(180.0, abs=2)


def test_rk4_accurate_at_half_and_one_millisecond():
    """Trajectories at 1 ms and 0.5 ms agree with a 0.1 ms reference to < 1e-4 rad."""

    def trace(dt):
        cpg = quiet_cpg(**OSCILLATING, integration_max_step=0.01)
        _, targets = run_isolated(cpg, 3.0, dt)
        return targets[::int(round(0.01 / dt))]

    reference = trace(0.0001)
    for dt in (0.001, 0.0005):
        assert np.max(np.abs(trace(dt) - reference)) < 1e-4


def test_long_dt_is_split_into_substeps():
    one = quiet_cpg(**OSCILLATING)
    many = quiet_cpg(**OSCILLATING)
    one.step(0.01, ZEROS, ZEROS, False, False)
    for _ in range(5):
        many.step(0.002, ZEROS, ZEROS, False, False)
    np.testing.assert_allclose(one.targets, many.targets, atol=1e-12)
    assert one.time == pytest.approx(0.01)


def test_feedback_only_in_stance_with_eq_5_8_signs():
    p = MatsuokaCpgParams(standing_hip_angle=0.1, standing_knee_angle=0.2)
    cpg = quiet_cpg(**p.to_dict())
    angles = (0.3, 0.5, -0.2, 0.4)
    velocities = (1.0, -2.0, 0.5, 0.25)
    cpg.step(0.001, angles, velocities, True, False)
    expected_left = [0.2 * (0.3 - 0.1) + 0.2 * 1.0, 0.5 * (0.5 - 0.2) + 0.5 * -2.0]
    np.testing.assert_allclose(cpg.feedback_extensor, expected_left + [0.0, 0.0])
    np.testing.assert_allclose(cpg.feedback_flexor, -cpg.feedback_extensor)
    cpg.step(0.001, angles, velocities, False, True)
    expected_right = [0.2 * (-0.2 - 0.1) + 0.2 * 0.5, 0.5 * (0.4 - 0.2) + 0.5 * 0.25]
    np.testing.assert_allclose(cpg.feedback_extensor, [0.0, 0.0] + expected_right)


def test_feedback_inhibits_the_extensor_of_an_extended_joint():
    """feed_e > 0 enters eq. 5.1 with a minus sign: the hip target is pushed down."""
    free = quiet_cpg()
    fed = quiet_cpg()
    extended = (0.5, 0.0, 0.0, 0.0)
    for _ in range(50):
        free.step(0.001, ZEROS, ZEROS, False, False)
        fed.step(0.001, extended, ZEROS, True, False)
    assert fed.u_extensor[0] < free.u_extensor[0]
    assert fed.u_flexor[0] > free.u_flexor[0]
    assert fed.targets[0] < free.targets[0]


def test_dt_zero_returns_current_targets_without_integrating():
    cpg = quiet_cpg()
    cpg.step(0.001, ZEROS, ZEROS, False, False)
    before = cpg.targets.copy()
    state = cpg.u_extensor.copy()
    out = cpg.step(0.0, (1.0, 1.0, 1.0, 1.0), ZEROS, True, True)
    np.testing.assert_array_equal(out, before)
    np.testing.assert_array_equal(cpg.u_extensor, state)
    assert cpg.time == pytest.approx(0.001)


@pytest.mark.parametrize('dt, angles, velocities, match', [
    (-0.001, ZEROS, ZEROS, 'dt=-0.001'),
    (math.nan, ZEROS, ZEROS, 'dt=nan'),
    (math.inf, ZEROS, ZEROS, 'dt=inf'),
    (0.001, (0.0, math.nan, 0.0, 0.0), ZEROS, r'joint_angles\[l_knee\]=nan'),
    (0.001, ZEROS, (0.0, 0.0, 0.0, -math.inf), r'joint_velocities\[r_knee\]=-inf'),
    (0.001, (0.0, 0.0, 0.0), ZEROS, 'length-4'),
])
def test_bad_inputs_raise_value_error(dt, angles, velocities, match):
    cpg = quiet_cpg()
    with pytest.raises(ValueError, match=match):
        cpg.step(dt, angles, velocities, True, True)


def test_inf_minus_inf_inputs_are_caught():
    with pytest.raises(ValueError, match='joint_angles'):
        quiet_cpg().step(0.001, (math.inf, -math.inf, 0.0, 0.0), ZEROS, False, False)


def test_numpy_inputs_and_read_only_outputs():
    cpg = quiet_cpg()
    out = cpg.step(np.float64(0.001), np.zeros(4), np.zeros(4), np.bool_(True), False)
    assert out.shape == (4,)
    with pytest.raises(ValueError):
        out[0] = 1.0
    for name in ('u_extensor', 'u_flexor', 'v_extensor', 'v_flexor', 'y_extensor',
                 'y_flexor', 'feedback_extensor', 'feedback_flexor', 'targets'):
        value = getattr(cpg, name)
        assert value.shape == (4,) and not value.flags.writeable, name
    assert isinstance(cpg.tonic_input, float) and cpg.tonic_input == 5.0


def test_targets_are_gain_times_difference_plus_offset():
    cpg = quiet_cpg(output_gain_hip=0.5, output_gain_knee=-0.25, output_offset_hip=0.05,
                    output_offset_knee=0.4)
    for _ in range(100):
        cpg.step(0.001, ZEROS, ZEROS, False, False)
    difference = cpg.y_extensor - cpg.y_flexor
    expected = np.array([0.5, -0.25, 0.5, -0.25]) * difference + [0.05, 0.4, 0.05, 0.4]
    np.testing.assert_allclose(cpg.targets, expected, atol=1e-12)
    np.testing.assert_allclose(cpg.y_extensor, np.maximum(cpg.u_extensor, 0.0))


def test_reset_is_deterministic_and_antiphase():
    cpg = quiet_cpg(**OSCILLATING)
    first = [cpg.step(0.001, ZEROS, ZEROS, False, False).copy() for _ in range(300)]
    cpg.reset()
    assert cpg.time == 0.0 and cpg.frequency_hz == 0.0
    np.testing.assert_allclose(cpg.u_extensor[[0, 2]], [0.1, 0.0])
    np.testing.assert_allclose(cpg.u_flexor[[0, 2]], [0.0, 0.1])
    second = [cpg.step(0.001, ZEROS, ZEROS, False, False).copy() for _ in range(300)]
    np.testing.assert_array_equal(first, second)
    assert first[-1][0] * first[-1][2] < 0.0  # hips on opposite sides


def test_set_parameter_live_without_reset():
    cpg = quiet_cpg()
    for _ in range(200):
        cpg.step(0.001, ZEROS, ZEROS, False, False)
    state = cpg.u_extensor.copy()
    cpg.set_parameter('tonic_input', 6.0)
    cpg.set_parameter('feedback_hip_position_gain', 1.5)
    np.testing.assert_array_equal(cpg.u_extensor, state)
    assert cpg.tonic_input == 6.0 and cpg.params.feedback_hip_position_gain == 1.5
    assert cpg.time == pytest.approx(0.2)
    cpg.step(0.001, (0.1, 0.0, 0.0, 0.0), ZEROS, True, False)
    assert cpg.feedback_extensor[0] == pytest.approx(1.5 * 0.1 + 0.2 * 0.0)
    with pytest.raises(ValueError, match=r'tonic_input=-1 out of range \[0.0, 50.0\] \(rad\)'):
        cpg.set_parameter('tonic_input', -1)
    with pytest.raises(ValueError, match='run time'):
        cpg.set_parameter('tau_membrane', 0.2)
    with pytest.raises(ValueError, match='not a parameter of the matsuoka'):
        cpg.set_parameter('vdp_damping_hip', 1.0)
    with pytest.raises(ValueError, match='unknown'):
        cpg.set_parameter('no_such_thing', 1.0)


def test_higher_tonic_input_scales_amplitude_not_frequency():
    """Eq. 5.1 is homogeneous in (u, v, u0): the isolated CPG's rhythm keeps its frequency."""
    rhythms = []
    for u0 in (2.5, 5.0):
        _, targets = run_isolated(quiet_cpg(tonic_input=u0, **OSCILLATING), 12.0, 0.001)
        late = targets[6000:, 0]
        rhythms.append((frequency_hz(late, 0.001), amplitude(late)))
    assert rhythms[0][0] == pytest.approx(rhythms[1][0], rel=0.01)
    assert rhythms[1][1] == pytest.approx(2.0 * rhythms[0][1], rel=0.02)


def test_order_of_oscillators():
    assert CPG_JOINT_NAMES == ('l_hip_pitch', 'l_knee', 'r_hip_pitch', 'r_knee')
