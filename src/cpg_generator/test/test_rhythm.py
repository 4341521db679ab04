"""cpg_generator.rhythm: a Matsuoka CPG asked for by its frequency and amplitudes has them."""
import pytest

from cpg_generator.analysis import amplitude, frequency_hz, run_isolated
from cpg_generator.factory import create_cpg
from cpg_generator.params import load_preset
from cpg_generator.speed import nominal_cpg_values, nominal_values
from cpg_generator.rhythm import (MIN_TAU_S, PROBE_TAU_S, NotOscillating, matsuoka_for_rhythm,
                                  rhythm_of)

DT = 0.002


def measured(values):
    """Frequency [Hz] and hip/knee half-ranges [rad] of the isolated CPG, last half of 16 s."""
    _, targets = run_isolated(create_cpg(values), 16.0, DT)
    last = targets[len(targets) // 2:]
    return frequency_hz(last[:, 0], DT), amplitude(last[:, 0]), amplitude(last[:, 1])


@pytest.mark.parametrize('frequency, hip, knee', [(1.2, 0.3, 0.15), (2.5, 0.4, -0.2)])
def test_the_cpg_asked_for_a_rhythm_has_it(frequency, hip, knee):
    values, probe = matsuoka_for_rhythm(load_preset('default'), frequency, hip, knee)
    assert probe['frequency_hz'] > 0
    f, a_hip, a_knee = measured(values)
    assert f == pytest.approx(frequency, rel=0.02)
    assert a_hip == pytest.approx(hip, rel=0.02)
    assert a_knee == pytest.approx(abs(knee), rel=0.02)
    assert values['output_gain_knee'] * knee > 0   # the sign of the knee amplitude is its phase


def test_only_tau_and_the_output_gains_change_and_the_time_ratio_is_kept():
    preset = nominal_cpg_values(load_preset('default'))   # its nominal gait, as the function
    assert 'tau_membrane' in preset                       # takes a section with a gait table
    values, _ = matsuoka_for_rhythm(preset, 1.5, 0.3, 0.2)
    changed = {k for k in preset if values[k] != preset[k]}
    assert changed <= {'tau_membrane', 'tau_adaptation', 'output_gain_hip', 'output_gain_knee'}
    assert values['tau_adaptation'] / values['tau_membrane'] == pytest.approx(
        preset['tau_adaptation'] / preset['tau_membrane'])


def test_rhythm_of_inverts_matsuoka_for_rhythm():
    values, _ = matsuoka_for_rhythm(load_preset('default'), 1.7, 0.35, 0.25)
    rhythm = rhythm_of(values)
    assert rhythm['frequency_hz'] == pytest.approx(1.7, rel=1e-9)
    assert rhythm['hip_amplitude_rad'] == pytest.approx(0.35, rel=1e-9)
    assert rhythm['knee_amplitude_rad'] == pytest.approx(0.25, rel=1e-9)


def test_a_shape_that_settles_or_a_rhythm_out_of_range_is_refused():
    preset = nominal_values(load_preset('default'))   # its gait table at its nominal speed
    settles = dict(preset, adaptation_gain=0.05)   # beta below tau/tau': no rhythm (eq. 4.21)
    with pytest.raises(NotOscillating, match='settles'):
        matsuoka_for_rhythm(settles, 2.0, 0.3, 0.2)
    probe_f = rhythm_of(preset)['frequency_hz'] * preset['tau_membrane'] / PROBE_TAU_S
    too_fast = 1.01 * PROBE_TAU_S * probe_f / MIN_TAU_S
    with pytest.raises(NotOscillating, match='tau_membrane'):
        matsuoka_for_rhythm(preset, too_fast, 0.3, 0.2)
    with pytest.raises(NotOscillating, match='output_gain_hip'):
        matsuoka_for_rhythm(preset, 2.0, 100.0, 0.2)
