"""The oscillator_lab command line interface."""

import json

import pytest

from cpg_generator.oscillator_lab import main

JSON_KEYS = {'oscillating', 'frequency_hz', 'amplitude', 'phase_lags_deg', 'conditions'}


def run_json(capsys, *argv):
    assert main(['--json', *argv]) == 0
    out = capsys.readouterr().out
    return json.loads(out)


def _two_neuron_frequency(tau=1.0, tau_a=10.0, beta=5.0, u=1.0, w=2.0, dt=0.002):
    """Frequency [Hz] of eq. 4.17-4.19 (Fig. 4.4's values) integrated here, independently of
    the package's integrator: a plain RK4 of the four states at a step 10x finer than the
    lab's, up-crossings of y1 - y2 over the settled second half of 240 s."""
    import numpy as np

    def rhs(s):
        y1, y2 = max(s[0], 0.0), max(s[2], 0.0)
        return np.array([(-s[0] - beta * s[1] - w * y2 + u) / tau, (-s[1] + y1) / tau_a,
                         (-s[2] - beta * s[3] - w * y1 + u) / tau, (-s[3] + y2) / tau_a])
    state = np.array([0.1, 0.0, 0.0, 0.0])
    steps = int(240.0 / dt)
    out = np.empty(steps)
    for n in range(steps):
        k1 = rhs(state)
        k2 = rhs(state + 0.5 * dt * k1)
        k3 = rhs(state + 0.5 * dt * k2)
        k4 = rhs(state + dt * k3)
        state = state + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        out[n] = max(state[0], 0.0) - max(state[2], 0.0)
    t = dt * np.arange(1, steps + 1)
    half = t >= 120.0
    tt, oo = t[half], out[half]
    up = tt[1:][(oo[:-1] < 0) & (oo[1:] >= 0)]
    return (len(up) - 1) / (up[-1] - up[0])


def test_two_neuron_json(capsys):
    report = run_json(capsys, '--network', 'two_neuron', '--duration', '120', '--dt', '0.02')
    assert JSON_KEYS <= set(report)
    assert report['oscillating'] is True
    assert report['frequency_hz'] == pytest.approx(_two_neuron_frequency(), rel=0.01)
    assert report['matsuoka_2011_frequency_hz'] == pytest.approx(report['frequency_hz'],
                                                                 rel=0.05)
    assert abs(report['phase_lags_deg']['y1->y2']) == pytest.approx(180.0, abs=2)
    for entry in report['conditions'].values():
        assert set(entry) >= {'value', 'bound', 'holds'}
    assert report['conditions']['4.21']['holds'] is True


def test_two_neuron_options_change_the_run(capsys):
    report = run_json(capsys, '--network', 'two_neuron', '--w', '1.05', '--tau-prime', '10',
                      '--duration', '120', '--dt', '0.02')
    assert report['conditions']['4.21']['holds'] is False
    assert report['oscillating'] is False
    assert report['matsuoka_2011_frequency_hz'] is None
    assert any('4.21' in w for w in report['warnings'])


def test_cpg4_thesis_reports_no_oscillation_and_warns(capsys):
    assert main(['--network', 'cpg4', '--json', '--duration', '10']) == 0
    captured = capsys.readouterr()
    report = json.loads(captured.out)
    assert report['oscillating'] is False and report['frequency_hz'] == 0.0
    assert report['conditions']['4.21'] == pytest.approx(
        {'inequality': "sqrt(w12 w21) >= 1 + tau/tau'", 'value': 2.0, 'bound': 2.5,
         'holds': False, 'margin': -0.5})
    assert 'eq. 4.21' in captured.err
    assert report['parameters']['tonic_input'] == 5.0


def test_cpg4_param_override_oscillates(capsys):
    report = run_json(capsys, '--network', 'cpg4', '--param', 'w_extensor_flexor=2.6',
                      '--duration', '10')
    assert report['oscillating'] is True
    assert abs(report['phase_lags_deg']['l_hip_pitch->r_hip_pitch']) == pytest.approx(
        180.0, abs=2)


def test_a_preset_with_a_gait_table_runs_its_nominal_gait(capsys):
    # the default's CPG values are a table by speed: the lab runs the row at its nominal speed
    from cpg_generator.params import load_preset
    from cpg_generator.speed import nominal_cpg_values
    row = nominal_cpg_values(load_preset('default'))
    nominal = run_json(capsys, '--network', 'cpg4', '--preset', 'default', '--duration', '10')
    assert nominal['oscillating'] is True
    # both time constants doubled halve the frequency (eq. 5.1-5.2 are time-scale invariant)
    slower = run_json(capsys, '--network', 'cpg4', '--preset', 'default', '--duration', '10',
                      '--param', f"tau_membrane={2 * row['tau_membrane']}",
                      '--param', f"tau_adaptation={2 * row['tau_adaptation']}")
    assert slower['frequency_hz'] == pytest.approx(nominal['frequency_hz'] / 2, rel=0.02)


def test_single_output_networks(capsys):
    report = run_json(capsys, '--network', 'neuron', '--tau-prime', '2', '--duration', '30')
    assert report['oscillating'] is False and report['phase_lags_deg'] == {}
    assert report['step_response']['oscillates'] is True
    assert report['conditions']['4.6']['holds'] is False
    report = run_json(capsys, '--network', 'van_der_pol', '--g-squared', '4')
    assert report['frequency_hz'] == pytest.approx(0.30, abs=0.03)
    report = run_json(capsys, '--network', 'vdp4', '--duration', '4')
    assert report['oscillating'] and len(report['phase_lags_deg']) == 3


@pytest.mark.parametrize('argv, message', [
    (['--network', 'cpg4', '--theta', '0.1'], '--theta'),
    (['--network', 'neuron', '--w', '2'], '--w'),
    (['--network', 'cpg4', '--preset', 'vdp_appendix_a'], "needs model='matsuoka'"),
    (['--network', 'cpg4', '--param', 'tonic_input'], 'NAME=VALUE'),
    (['--network', 'two_neuron', '--dt', '0'], '--dt'),
])
def test_bad_combinations_exit_2(capsys, argv, message):
    assert main(argv) == 2
    assert message in capsys.readouterr().err


def test_plot_writes_png(tmp_path, capsys):
    out = tmp_path / 'fig.png'
    assert main(['--network', 'neuron', '--duration', '20', '--dt', '0.05',
                 '--plot', str(out)]) == 0
    assert out.read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'
    assert 'figure written' in capsys.readouterr().out
