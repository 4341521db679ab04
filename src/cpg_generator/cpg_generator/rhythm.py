"""A Matsuoka CPG asked for by its rhythm: gait frequency and joint amplitudes in, tau and
output gains out.

The Matsuoka network is time-scale invariant: tau, tau' -> c tau, c tau' divides its frequency by
c and leaves its waveform alone; and the hip and knee targets are the neuron outputs times the
output gains. So one run of a network shape (tau'/tau, beta, the weights, u0) alone, at a probe
tau of PROBE_TAU_S with unit gains and no feedback, measures its frequency f_p and hip/knee
half-ranges A_h, A_k, and the network of any rhythm follows:

    tau = PROBE_TAU_S f_p / frequency_hz,  tau' = (tau'/tau) tau,
    output_gain_hip = hip_amplitude_rad / A_h,  output_gain_knee = knee_amplitude_rad / A_k

(the amplitudes of the isolated CPG, before the joint limits and the feedback; a negative knee
amplitude flips the knee's phase). The thesis sets tau and tau' by hand (Table 5.1) and says
there is no systematic way to find the parameters (section 6.2); gait_tools' gait_search searches
the shape and asks for the rhythm through :func:`matsuoka_for_rhythm`.

    from cpg_generator.rhythm import matsuoka_for_rhythm
    from cpg_generator.params import load_preset
    values, probe = matsuoka_for_rhythm(load_preset('default'), frequency_hz=1.8,
                                        hip_amplitude_rad=0.4, knee_amplitude_rad=0.2)
    # values: the preset with tau_membrane, tau_adaptation and the output gains replaced
"""
from __future__ import annotations

import warnings
from collections.abc import Mapping
from typing import Any

from .analysis import amplitude, frequency_hz, is_oscillating, run_isolated
from .conditions import OscillationConditionWarning
from .factory import create_cpg
from .speed import nominal_cpg_values

PROBE_TAU_S = 0.05
"""tau of the probe run that measures a network shape's frequency and amplitudes [s]."""
PROBE_DURATION_S = 12.0
"""Length of the probe run [s]; its last half is measured."""
PROBE_DT_S = 0.002
MIN_TAU_S = 0.01
"""Shortest tau accepted [s] (the CPG integrates in steps of up to 2 ms)."""
MAX_OUTPUT_GAIN = 10.0
"""Largest |output gain| (the parameter's range); a shape whose knee barely moves needs more."""
MIN_PROBE_AMPLITUDE = 0.02
"""Smallest half-range (with unit output gain) of the probe's hip output that counts as an
oscillation."""
FEEDBACK_GAINS = ('feedback_hip_position_gain', 'feedback_hip_velocity_gain',
                  'feedback_knee_position_gain', 'feedback_knee_velocity_gain')


class NotOscillating(ValueError):
    """The network shape does not oscillate alone, or the rhythm needs values out of range."""


def extensor_flexor_bounds(tau: float, tau_adaptation: float,
                           adaptation_gain: float) -> tuple[float, float]:
    """(lo, hi) of w_ef for a two-neuron oscillation: 1 + tau/tau' < w_ef < 1 + beta.

    Eq. 4.21 and Matsuoka (2011); empty (lo >= hi) when beta <= tau/tau'.
    """
    return 1.0 + tau / tau_adaptation, 1.0 + adaptation_gain


def probe_network(cpg_values: Mapping[str, Any], duration_s: float = PROBE_DURATION_S,
                  dt: float = PROBE_DT_S) -> dict[str, float]:
    """Run a CPG alone (no feedback) and measure its last half.

    Returns {'frequency_hz' (0.0 unless a sustained rhythm, cpg_generator.analysis
    .is_oscillating), 'hip_amplitude', 'knee_amplitude'} (half-ranges of the left hip and knee
    targets).
    """
    with warnings.catch_warnings():
        warnings.simplefilter('ignore', OscillationConditionWarning)
        cpg = create_cpg(dict(cpg_values))
    _, targets = run_isolated(cpg, duration_s, dt)
    hip = targets[len(targets) // 2:, 0]
    knee = targets[len(targets) // 2:, 1]
    frequency = 0.0
    if is_oscillating(hip, dt, MIN_PROBE_AMPLITUDE * abs(cpg_values.get('output_gain_hip', 1.0))):
        frequency = frequency_hz(hip, dt)
    return {'frequency_hz': frequency, 'hip_amplitude': amplitude(hip),
            'knee_amplitude': amplitude(knee)}


def probe_shape(network: Mapping[str, Any], adaptation_time_ratio: float) -> dict[str, float]:
    """probe_network of the shape of `network` (Matsuoka values; its tau, tau', output gains,
    offsets and feedback gains are not used) with tau'/tau = `adaptation_time_ratio`, at tau =
    PROBE_TAU_S with unit output gains, no offsets and no feedback. Raises NotOscillating when
    the shape settles."""
    values = dict(network, tau_membrane=PROBE_TAU_S,
                  tau_adaptation=adaptation_time_ratio * PROBE_TAU_S,
                  output_gain_hip=1.0, output_gain_knee=1.0, output_offset_hip=0.0,
                  output_offset_knee=0.0)
    for name in FEEDBACK_GAINS:
        if name in values:
            values[name] = 0.0
    probe = probe_network(values)
    if probe['frequency_hz'] <= 0.0:
        raise NotOscillating('the isolated network settles (no sustained rhythm)')
    return probe


def matsuoka_for_rhythm(network: Mapping[str, Any], frequency_hz: float,
                        hip_amplitude_rad: float, knee_amplitude_rad: float,
                        adaptation_time_ratio: float | None = None
                        ) -> tuple[dict[str, Any], dict[str, float]]:
    """The Matsuoka values of `network` with tau_membrane, tau_adaptation, output_gain_hip and
    output_gain_knee set for an isolated CPG of `frequency_hz` [Hz] whose hip and knee targets
    swing +-`hip_amplitude_rad` and +-`knee_amplitude_rad` [rad] about the output offsets (see
    the module's docstring), and the probe's measurements.

    tau'/tau is `adaptation_time_ratio`, or the network's own. Everything else (weights, beta,
    u0, offsets, feedback gains) is kept; a cpg_node section with a gait table is its nominal
    gait (speed.nominal_cpg_values). Raises NotOscillating when the shape does not
    oscillate or the rhythm needs a tau below MIN_TAU_S or an output gain beyond
    +-MAX_OUTPUT_GAIN.
    """
    network = nominal_cpg_values(network)
    if adaptation_time_ratio is None:
        adaptation_time_ratio = (float(network['tau_adaptation'])
                                 / float(network['tau_membrane']))
    probe = probe_shape(network, adaptation_time_ratio)
    tau = PROBE_TAU_S * probe['frequency_hz'] / float(frequency_hz)
    if tau < MIN_TAU_S:
        raise NotOscillating(f'tau_membrane={tau:.4f} s below {MIN_TAU_S} s')
    values = dict(network, tau_membrane=tau, tau_adaptation=adaptation_time_ratio * tau)
    for joint, wanted in (('hip', hip_amplitude_rad), ('knee', knee_amplitude_rad)):
        gain = float(wanted) / max(probe[f'{joint}_amplitude'], 1e-9)
        if abs(gain) > MAX_OUTPUT_GAIN:
            raise NotOscillating(f'output_gain_{joint}={gain:.2f} beyond +-{MAX_OUTPUT_GAIN} '
                                 f'(the {joint} output barely moves)')
        values[f'output_gain_{joint}'] = gain
    return values, probe


def rhythm_of(values: Mapping[str, Any]) -> dict[str, float]:
    """The inverse of matsuoka_for_rhythm: {'frequency_hz', 'hip_amplitude_rad',
    'knee_amplitude_rad'} of the isolated CPG of the Matsuoka `values`, measured through the
    same probe (so matsuoka_for_rhythm of the result gives back the same tau and gains).
    Raises NotOscillating when its shape settles."""
    values = nominal_cpg_values(values)
    tau = float(values['tau_membrane'])
    probe = probe_shape(values, float(values['tau_adaptation']) / tau)
    return {'frequency_hz': PROBE_TAU_S * probe['frequency_hz'] / tau,
            'hip_amplitude_rad': float(values['output_gain_hip']) * probe['hip_amplitude'],
            'knee_amplitude_rad': float(values['output_gain_knee']) * probe['knee_amplitude']}
