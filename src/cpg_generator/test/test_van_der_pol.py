"""Van der Pol oscillator (eq. 4.24, Fig. 4.7-4.9) and the appendix A CPG."""

import math

import numpy as np
import pytest

from cpg_generator.analysis import amplitude, frequency_hz, phase_lag_deg, run_isolated
from cpg_generator.factory import cpg_from_preset
from cpg_generator.matsuoka import CpgDivergedError
from cpg_generator.van_der_pol import VanDerPolCpg, VanDerPolOscillator

DT = 0.01
ZEROS = (0.0, 0.0, 0.0, 0.0)


def settled(mu=1.0, rho_squared=1.0, g_squared=1.0, initial_state=(1.0, 0.0), duration=80.0):
    oscillator = VanDerPolOscillator(mu, math.sqrt(rho_squared), math.sqrt(g_squared),
                                     initial_state=initial_state)
    _, states = oscillator.simulate(duration, DT)
    return states[states.shape[0] // 2:]


def rhythm(**kwargs):
    states = settled(**kwargs)
    return frequency_hz(states[:, 0], DT), amplitude(states[:, 0])


def test_same_limit_cycle_from_fig_4_8_initial_states():
    cycles = [settled(initial_state=s) for s in ((3.0, 2.0), (2.0, 1.0), (-1.0, 2.0))]
    reference = cycles[0]
    for states in cycles:
        assert frequency_hz(states[:, 0], DT) == pytest.approx(
            frequency_hz(reference[:, 0], DT), rel=1e-3)
        for column in (0, 1):
            assert states[:, column].max() == pytest.approx(reference[:, column].max(),
                                                            rel=2e-3)
            assert states[:, column].min() == pytest.approx(reference[:, column].min(),
                                                            rel=2e-3)
    # every settled point of one run lies on the other run's closed curve
    ref_points = reference[::5]
    for states in cycles[1:]:
        gaps = [np.min(np.hypot(*(ref_points - p).T)) for p in states[::50]]
        assert max(gaps) < 0.05


def test_equilibrium_is_the_only_state_that_stays():
    states = settled(initial_state=(0.0, 0.0), duration=20.0)
    assert np.all(states == 0.0)


def test_fig_4_9_trends():
    """Frequency: strong negative with rho^2, weak negative with mu, positive with g^2;
    amplitude grows with rho^2 and hardly changes with mu or g^2."""
    f_a, a_a = rhythm()
    f_b, a_b = rhythm(mu=2.0)
    f_c, a_c = rhythm(rho_squared=4.0)
    f_d, a_d = rhythm(g_squared=4.0)
    assert f_c < f_b < f_a < f_d
    assert (f_a - f_c) > 2.0 * (f_a - f_b)  # rho^2 acts more strongly than mu
    assert f_d > 1.8 * f_a
    assert a_c == pytest.approx(2.0 * a_a, rel=0.05)  # amplitude about 2 rho
    assert a_b == pytest.approx(a_a, rel=0.05)
    assert a_d == pytest.approx(a_a, rel=0.05)
    assert a_a == pytest.approx(2.0, rel=0.02)


def test_appendix_a_cpg_rhythm_and_ranges():
    cpg = cpg_from_preset('vdp_appendix_a')
    _, targets = run_isolated(cpg, 8.0, 0.001)
    late = np.degrees(targets[4000:])
    f = frequency_hz(late[:, 0], 0.001)
    assert 1.0 < f < 5.0
    assert cpg.frequency_hz == pytest.approx(f, rel=0.02)
    for hip in (0, 2):
        assert -60.0 < late[:, hip].min() < -35.0 and 35.0 < late[:, hip].max() < 60.0
    for knee in (1, 3):
        assert 15.0 < late[:, knee].min() < 30.0 and 40.0 < late[:, knee].max() < 55.0
    assert abs(phase_lag_deg(late[:, 0], late[:, 2], 0.001)) == pytest.approx(180.0, abs=5)


def test_vdp_state_attributes():
    cpg = VanDerPolCpg(dict(output_gain_hip=0.5, output_offset_knee=0.1))
    cpg.step(0.001, ZEROS, ZEROS, False, False)
    np.testing.assert_allclose(cpg.targets, np.array([0.5, 1, 0.5, 1]) * cpg.y_extensor
                               + [0.0, 0.1, 0.0, 0.1])
    assert np.all(cpg.y_flexor == 0.0) and np.all(cpg.v_flexor == 0.0)
    x = cpg.u_extensor
    lam = -0.2
    assert cpg.u_flexor[0] == pytest.approx(x[0] - lam * x[1] - 0.2 * x[2])
    assert cpg.tonic_input == 0.0


def test_vdp_feedback_in_stance_shifts_the_joint_down():
    free = VanDerPolCpg()
    fed = VanDerPolCpg()
    for _ in range(30):
        free.step(0.001, ZEROS, ZEROS, True, True)
        fed.step(0.001, (0.3, 0.0, 0.0, 0.0), ZEROS, True, False)
    assert fed.feedback_extensor[0] == pytest.approx(0.2 * 0.3)
    assert fed.targets[0] < free.targets[0]


def test_vdp_step_contract():
    cpg = VanDerPolCpg()
    before = cpg.targets.copy()
    np.testing.assert_array_equal(cpg.step(0.0, ZEROS, ZEROS, False, False), before)
    with pytest.raises(ValueError, match='dt='):
        cpg.step(-1e-3, ZEROS, ZEROS, False, False)
    with pytest.raises(ValueError, match=r'joint_velocities\[l_hip_pitch\]'):
        cpg.step(1e-3, ZEROS, (math.nan, 0.0, 0.0, 0.0), False, False)
    with pytest.raises(ValueError, match='run time'):
        cpg.set_parameter('vdp_damping_hip', 2.0)
    with pytest.raises(ValueError, match='not a parameter of the van_der_pol'):
        cpg.set_parameter('tonic_input', 2.0)


def test_vdp_divergence_raises():
    # negative damping everywhere (rho huge, mu large) with weak stiffness grows fast
    cpg = VanDerPolCpg(dict(vdp_damping_hip=50.0, vdp_amplitude_scale_hip=10.0,
                            vdp_angular_frequency_hip=0.01, vdp_coupling_hip_knee=5.0))
    with pytest.raises(CpgDivergedError):
        for _ in range(100000):
            assert np.all(np.isfinite(cpg.step(0.002, ZEROS, ZEROS, False, False)))


def test_vdp_angle_range_must_be_ordered():
    with pytest.raises(ValueError, match='vdp_knee_angle_min'):
        VanDerPolCpg(dict(vdp_knee_angle_min=0.8, vdp_knee_angle_max=0.4))


def test_vdp_cpg_rk4_accurate_at_half_and_one_millisecond():
    def trace(dt):
        _, targets = run_isolated(VanDerPolCpg(dict(integration_max_step=0.01)), 2.0, dt)
        return targets[::int(round(0.01 / dt))]

    reference = trace(0.0001)
    for dt in (0.001, 0.0005):
        assert np.max(np.abs(trace(dt) - reference)) < 1e-6
