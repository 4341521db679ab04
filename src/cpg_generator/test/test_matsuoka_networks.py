"""Chapter 4 Matsuoka models measured from simulation (Fig. 4.1-4.6, eq. 4.6, 4.20-4.23)."""

import warnings

import numpy as np
import pytest

from cpg_generator.analysis import amplitude, frequency_hz, phase_lag_deg, summarize
from cpg_generator.conditions import OscillationConditionWarning, matsuoka_2011_frequency_hz
from cpg_generator.matsuoka_networks import (
    MatsuokaNetwork,
    MatsuokaNeuron,
    four_neuron_network,
    two_neuron_oscillator,
)

DT = 0.02
FIG_4_4 = dict(tau=1.0, tau_adaptation=10.0, adaptation_gain=5.0, tonic_input=1.0,
               inhibition=2.0)


def settled_rhythm(duration=160.0, dt=DT, **changes):
    """Frequency (Hz) and amplitude of y1 - y2 over the second half of a run."""
    params = dict(FIG_4_4)
    params.update(changes)
    _, y = two_neuron_oscillator(**params).simulate(duration, dt)
    summary = summarize({'y1 - y2': y[:, 0] - y[:, 1]}, dt)
    assert summary.oscillating, params
    return summary.frequency_hz, summary.amplitude


def test_fig_4_5_trends():
    """Frequency rises with beta and falls with tau, tau' and w (section 4.1.3)."""
    f_a, _ = settled_rhythm()
    f_b, _ = settled_rhythm(adaptation_gain=2.0)
    f_c, _ = settled_rhythm(tau=2.0)
    f_d, _ = settled_rhythm(tau_adaptation=5.0)
    f_e, _ = settled_rhythm(inhibition=4.0)
    assert f_b < 0.9 * f_a  # lower beta: slower
    assert f_c < 0.9 * f_a  # larger tau: slower
    assert f_d > 1.1 * f_a  # smaller tau': faster
    assert f_e < 0.9 * f_a  # stronger inhibition: slower


def test_frequency_independent_of_tonic_input_and_amplitude_linear():
    inputs = (0.5, 1.0, 2.0, 4.0)
    rhythms = [settled_rhythm(tonic_input=u) for u in inputs]
    frequencies = np.array([f for f, _ in rhythms])
    amplitudes = np.array([a for _, a in rhythms])
    assert np.ptp(frequencies) < 1e-3 * frequencies.mean()
    np.testing.assert_allclose(amplitudes / np.array(inputs), amplitudes[1], rtol=1e-3)


def test_fig_4_4_one_neuron_fires_at_a_time():
    """Outside the short hand-overs only one neuron is active, and each leads in turn."""
    _, y = two_neuron_oscillator(**FIG_4_4).simulate(160.0, DT)
    settled = y[y.shape[0] // 2:]
    strong = settled > 0.3 * settled.max()
    assert np.mean(strong[:, 0] & strong[:, 1]) < 0.01
    leader = settled[:, 0] > settled[:, 1]
    assert 0.35 < leader.mean() < 0.65
    assert np.count_nonzero(np.diff(leader.astype(int))) >= 2 * 5  # five or more cycles
    assert np.corrcoef(settled[:, 0], settled[:, 1])[0, 1] < -0.8
    assert abs(phase_lag_deg(settled[:, 0], settled[:, 1], DT)) == pytest.approx(180.0, abs=2)


@pytest.mark.parametrize('tau, tau_adaptation, beta, w', [
    (1.0, 10.0, 5.0, 2.0),   # Fig. 4.5 a
    (2.0, 10.0, 5.0, 2.0),   # Fig. 4.5 c
    (1.0, 5.0, 5.0, 2.0),    # Fig. 4.5 d
    (0.1, 0.5, 4.0, 1.8),    # a walking-speed set
])
def test_matsuoka_2011_frequency_within_5_percent(tau, tau_adaptation, beta, w):
    dt = min(tau, tau_adaptation) / 50.0
    measured, _ = settled_rhythm(duration=30.0 * tau_adaptation, dt=dt, tau=tau,
                                 tau_adaptation=tau_adaptation, adaptation_gain=beta,
                                 inhibition=w)
    predicted = matsuoka_2011_frequency_hz(tau, tau_adaptation, beta, w)
    assert predicted == pytest.approx(measured, rel=0.05)


def test_two_neuron_conditions_warn_and_predict_settling():
    """Eq. 4.21 violated: a warning naming it, and the simulation indeed settles."""
    with pytest.warns(OscillationConditionWarning, match=r'4\.21.*margin -'):
        net = two_neuron_oscillator(tau=1.0, tau_adaptation=2.0, adaptation_gain=5.0,
                                    inhibition=1.2)
    assert not net.conditions['4.21']['holds']
    assert net.conditions['4.21']['bound'] == pytest.approx(1.5)
    _, y = net.simulate(100.0, DT)
    assert amplitude(y[-2000:, 0] - y[-2000:, 1]) < 1e-4


def test_eq_4_20_violation_warns_and_one_neuron_wins():
    with pytest.warns(OscillationConditionWarning, match=r'4\.20a'):
        net = two_neuron_oscillator(adaptation_gain=1.0, inhibition=3.0)
    _, y = net.simulate(100.0, DT)
    assert amplitude(y[-2000:, 0] - y[-2000:, 1]) < 1e-4
    assert min(y[-1]) == 0.0 < max(y[-1])  # one silent, one firing


def test_oscillating_set_gives_no_warning():
    with warnings.catch_warnings():
        warnings.simplefilter('error')
        net = two_neuron_oscillator(**FIG_4_4)
    assert net.warning_message is None
    assert all(net.conditions[k]['holds'] for k in ('4.20a', '4.20b', '4.21'))


@pytest.mark.parametrize('tau_prime', [10.0, 8.0, 4.0, 2.0])
def test_eq_4_6_predicts_step_response_oscillation(tau_prime):
    """Fig. 4.1: tau 1, beta 2. An undershoot below the final value is the oscillation.

    This follows eq. 4.6, not the thesis' text, which calls tau' = 8 over-damped: eq. 4.6
    fails there (49 < 64) and the response dips 0.1 % of its peak below its final value
    (thesis_report's Fig. 4.1 verdict says the same)."""
    neuron = MatsuokaNeuron(tau=1.0, tau_adaptation=tau_prime, adaptation_gain=2.0)
    _, y = neuron.step_response(80.0, 0.01)
    final = y[-1]
    undershoot = final - y[np.argmax(y):].min()
    predicted_calm = neuron.conditions['4.6']['holds']
    if predicted_calm:
        assert undershoot < 1e-6
    else:
        assert undershoot > 1e-4


def test_fig_4_2_small_beta_follows_constant_input():
    """Fig. 4.2 (tau'/beta = 5): the settled output is u / (1 + beta)."""
    for beta in (0.5, 2.0):
        _, y = MatsuokaNeuron(1.0, 5.0 * beta, beta, stimulus=1.0).step_response(120.0, 0.02)
        assert y[-1] == pytest.approx(1.0 / (1.0 + beta), rel=1e-3)


def test_threshold_acts_as_lower_input():
    """y = max(0, x - theta): with x shifted by theta the response is that of input u - theta."""
    shifted = MatsuokaNetwork([[0.0]], [1.5], 1.0, 10.0, 2.0, threshold=0.5,
                              initial_membrane=[0.5])
    plain = MatsuokaNetwork([[0.0]], [1.0], 1.0, 10.0, 2.0)
    _, y = shifted.simulate(60.0, 0.02)
    _, y0 = plain.simulate(60.0, 0.02)
    np.testing.assert_allclose(y, y0, atol=1e-9)


def test_four_neuron_network_a_oscillators_in_antiphase():
    _, y = four_neuron_network('a').simulate(200.0, DT)
    s = y[y.shape[0] // 2:]
    assert frequency_hz(s[:, 0] - s[:, 1], DT) > 0.0
    assert abs(phase_lag_deg(s[:, 0], s[:, 2], DT)) == pytest.approx(180.0, abs=3)  # ext1/ext2
    assert phase_lag_deg(s[:, 0], s[:, 3], DT) == pytest.approx(0.0, abs=3)  # SUB {N1, N3}


def test_four_neuron_network_b_fires_in_four_phases():
    _, y = four_neuron_network('b', inhibition=1.5).simulate(200.0, DT)
    s = y[y.shape[0] // 2:]
    lags = sorted(phase_lag_deg(s[:, 0], s[:, i], DT) % 360.0 for i in (1, 2, 3))
    np.testing.assert_allclose(lags, [90.0, 180.0, 270.0], atol=5.0)


def test_network_conditions_of_fig_4_6():
    net = four_neuron_network('a', warn=False)
    keys = [k for k in net.conditions if k.startswith('4.23')]
    assert len(keys) == 4  # the ring has four connections
    assert '4.23[1,4]' not in keys and '4.23[2,3]' not in keys  # the two SUBs
    with pytest.warns(OscillationConditionWarning, match=r'4\.22'):
        four_neuron_network('b', inhibition=2.5)


def test_network_rejects_bad_shapes_and_values():
    with pytest.raises(ValueError, match='square'):
        MatsuokaNetwork([[0.0, 1.0]], [1.0])
    with pytest.raises(ValueError, match='tau='):
        MatsuokaNetwork([[0.0]], [1.0], tau=0.0)
    with pytest.raises(ValueError, match='dt='):
        MatsuokaNeuron().simulate(1.0, -0.1)
