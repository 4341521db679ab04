"""``oscillator_lab``: simulate the oscillators of thesis chapter 4 and the two CPGs.

Usage::

    oscillator_lab --network {neuron,two_neuron,four_neuron_a,four_neuron_b,cpg4,
                              van_der_pol,vdp4}
                   [--tau S] [--tau-prime S] [--beta B] [--u U] [--w W] [--theta T]
                   [--mu M] [--rho-squared R2] [--g-squared G2]
                   [--preset NAME] [--param NAME=VALUE ...]
                   [--duration S] [--dt S] [--json] [--plot OUT.png]

Networks and their outputs (the first output is the reference for frequency, amplitude and
phase):

- ``neuron``: one Matsuoka neuron, step stimulus of height u from rest (eq. 4.3-4.5);
  output y. Defaults Fig. 4.1: tau 1, tau' 10, beta 2, u 1, theta 0.
- ``two_neuron``: eq. 4.17-4.19 with u1 = u2 = u, w12 = w21 = w, from a small asymmetric
  state; output y1 - y2, phase lag y1->y2. Defaults Fig. 4.4: tau 1, tau' 10, beta 5, u 1,
  w 2.
- ``four_neuron_a`` / ``four_neuron_b``: Fig. 4.6 networks (neurons ext1, flex1, ext2,
  flex2), all weights w; output y1 - y2, phase lags y1->y2..y4. Defaults as two_neuron.
- ``cpg4``: the Matsuoka CPG of eq. 5.1-5.3 (preset ``thesis`` unless --preset), no
  feedback; outputs y_e - y_f of l_hip_pitch, l_knee, r_hip_pitch, r_knee. --tau,
  --tau-prime, --beta, --u, --w set tau_membrane, tau_adaptation, adaptation_gain,
  tonic_input, w_extensor_flexor; --param sets any CPG parameter. A preset with a gait table
  (the default) runs its gait at its nominal speed, the table's row there.
- ``van_der_pol``: eq. 4.24 from (x, x') = (1, 0); output x. Defaults Fig. 4.7: mu 1,
  rho^2 1, g^2 1.
- ``vdp4``: the appendix A CPG (preset ``vdp_appendix_a`` unless --preset), no feedback;
  outputs the mapped joint targets (rad).

``--json`` prints one JSON object: ``network``, ``parameters``, ``duration_s``, ``dt_s``,
``output`` (reference name), ``oscillating``, ``frequency_hz``, ``amplitude`` (half the
peak-to-peak of the reference output over the settled second half), ``amplitudes`` (every
output), ``phase_lags_deg`` ("ref->name": lag behind the reference, degrees in (-180, 180];
empty for single outputs and when not oscillating), ``conditions`` (inequality key ->
{inequality, value, bound, holds, margin}; see cpg_generator.conditions) and ``warnings``.
``two_neuron`` and ``cpg4`` add ``matsuoka_2011_frequency_hz`` (the approximation for one
oscillator; null where the Matsuoka 2011 condition fails); ``neuron`` adds
``step_response``. Without --json a short text summary is printed. Diagnostics (the
OscillationConditionWarning text) go to stderr.

``--plot OUT.png`` draws the chapter 4 figures: step responses (Fig. 4.1/4.2), neuron outputs
(Fig. 4.4/4.5), Van der Pol outputs and limit cycles (Fig. 4.7/4.8/4.9), and the CPG traces.

A run keeps every sample: --duration / --dt may be at most MAX_SAMPLES (1e6: about 0.1 GB and
half a minute here), checked before anything is allocated.

Exit status: 0; 2 for a bad flag, value or combination (one line ``oscillator_lab: error:
...`` naming the flag, the value and what is allowed); 130 on Ctrl-C (SIGINT), with one line
``oscillator_lab: interrupted``.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import warnings
from collections.abc import Sequence

import numpy as np

from node_support.cli import ArgumentParser

from . import analysis
from .conditions import matsuoka_2011_frequency_hz
from .factory import split_model_params
from .matsuoka import MatsuokaCpg
from .matsuoka_networks import MatsuokaNeuron, four_neuron_network, two_neuron_oscillator
from .params import CPG_JOINT_NAMES, MODEL_MATSUOKA, MODEL_VAN_DER_POL, load_preset
from .speed import nominal_cpg_values
from .van_der_pol import VanDerPolCpg, VanDerPolOscillator

NETWORKS = ('neuron', 'two_neuron', 'four_neuron_a', 'four_neuron_b', 'cpg4', 'van_der_pol',
            'vdp4')

_MATSUOKA_OPTIONS = ('tau', 'tau_prime', 'beta', 'u', 'w', 'theta')
_APPLICABLE = {
    'neuron': ('tau', 'tau_prime', 'beta', 'u', 'theta'),
    'two_neuron': _MATSUOKA_OPTIONS,
    'four_neuron_a': _MATSUOKA_OPTIONS,
    'four_neuron_b': _MATSUOKA_OPTIONS,
    'cpg4': ('tau', 'tau_prime', 'beta', 'u', 'w', 'preset', 'param'),
    'van_der_pol': ('mu', 'rho_squared', 'g_squared'),
    'vdp4': ('preset', 'param'),
}
_DEFAULTS = {
    'neuron': dict(tau=1.0, tau_prime=10.0, beta=2.0, u=1.0, theta=0.0),
    'two_neuron': dict(tau=1.0, tau_prime=10.0, beta=5.0, u=1.0, w=2.0, theta=0.0),
    'four_neuron_a': dict(tau=1.0, tau_prime=10.0, beta=5.0, u=1.0, w=2.0, theta=0.0),
    'four_neuron_b': dict(tau=1.0, tau_prime=10.0, beta=5.0, u=1.0, w=2.0, theta=0.0),
    'cpg4': dict(preset='thesis'),
    'van_der_pol': dict(mu=1.0, rho_squared=1.0, g_squared=1.0),
    'vdp4': dict(preset='vdp_appendix_a'),
}
_DURATION = {'neuron': 50.0, 'two_neuron': 200.0, 'four_neuron_a': 200.0,
             'four_neuron_b': 200.0, 'cpg4': 20.0, 'van_der_pol': 60.0, 'vdp4': 10.0}
_DT = {'neuron': 0.01, 'two_neuron': 0.01, 'four_neuron_a': 0.01, 'four_neuron_b': 0.01,
       'cpg4': 0.001, 'van_der_pol': 0.01, 'vdp4': 0.001}
MAX_SAMPLES = 1_000_000
"""The most samples (--duration / --dt) of one run: every sample of every output is kept."""
_CPG_OPTION_NAMES = {'tau': 'tau_membrane', 'tau_prime': 'tau_adaptation',
                     'beta': 'adaptation_gain', 'u': 'tonic_input', 'w': 'w_extensor_flexor'}


def build_parser() -> argparse.ArgumentParser:
    """The argument parser (kept separate so tests and docs can inspect it)."""
    parser = ArgumentParser(
        prog='oscillator_lab',
        description='Simulate the oscillators of thesis chapter 4 and the two CPGs.',
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog='Networks and' + __doc__.split('Networks and', 1)[1])
    parser.add_argument('--network', required=True, choices=NETWORKS)
    parser.add_argument('--tau', type=float, help='membrane time constant tau (s)')
    parser.add_argument('--tau-prime', dest='tau_prime', type=float,
                        help="adaptation time constant tau' (s)")
    parser.add_argument('--beta', type=float, help='adaptation gain beta')
    parser.add_argument('--u', type=float, help='tonic input u (step height for neuron)')
    parser.add_argument('--w', type=float, help='mutual inhibition weight w')
    parser.add_argument('--theta', type=float, help='firing threshold theta')
    parser.add_argument('--mu', type=float, help='Van der Pol damping mu')
    parser.add_argument('--rho-squared', dest='rho_squared', type=float,
                        help='Van der Pol rho^2')
    parser.add_argument('--g-squared', dest='g_squared', type=float, help='Van der Pol g^2')
    parser.add_argument('--preset', help='CPG preset name (cpg4, vdp4)')
    parser.add_argument('--param', action='append', default=None, metavar='NAME=VALUE',
                        help='set a CPG parameter (cpg4, vdp4); repeatable')
    parser.add_argument('--duration', type=float, help='simulated time (s)')
    parser.add_argument('--dt', type=float, help='integration / sample step (s)')
    parser.add_argument('--json', action='store_true', help='print one JSON object')
    parser.add_argument('--plot', metavar='OUT.png', help='write a figure to this file')
    return parser


class LabError(ValueError):
    """Bad command line combination or value."""


def _resolve(args: argparse.Namespace) -> dict:
    network = args.network
    applicable = _APPLICABLE[network]
    given = {name: getattr(args, name) for name in
             ('tau', 'tau_prime', 'beta', 'u', 'w', 'theta', 'mu', 'rho_squared',
              'g_squared', 'preset', 'param') if getattr(args, name) is not None}
    misplaced = sorted(set(given) - set(applicable))
    if misplaced:
        flags = ', '.join('--' + name.replace('_', '-') for name in misplaced)
        allowed = ', '.join('--' + name.replace('_', '-') for name in applicable)
        raise LabError(f'{flags} do(es) not apply to --network {network} '
                       f'(applicable: {allowed})')
    settings = dict(_DEFAULTS[network])
    settings.update(given)
    return settings


def _parse_param(text: str) -> tuple[str, object]:
    if '=' not in text:
        raise LabError(f'--param {text!r}: expected NAME=VALUE')
    name, raw = text.split('=', 1)
    try:
        value: object = float(raw)
    except ValueError:
        value = raw
    return name.strip(), value


def _cpg_values(network: str, settings: dict) -> dict:
    # a preset with a gait table: its gait at its nominal speed (the table's row there)
    values = nominal_cpg_values(load_preset(settings['preset']))
    for option, name in _CPG_OPTION_NAMES.items():
        if option in settings:
            values[name] = settings[option]
    for text in settings.get('param') or ():
        name, value = _parse_param(text)
        values[name] = value
    model, own = split_model_params(values)
    wanted = MODEL_MATSUOKA if network == 'cpg4' else MODEL_VAN_DER_POL
    if model != wanted:
        raise LabError(f'preset {settings["preset"]!r} is model={model!r}; --network {network} '
                       f'needs model={wanted!r}')
    return own


def _matsuoka_kwargs(settings: dict) -> dict:
    return dict(tau=settings['tau'], tau_adaptation=settings['tau_prime'],
                adaptation_gain=settings['beta'], threshold=settings['theta'])


def _step_response_summary(y: np.ndarray) -> dict:
    final = float(y[-1])
    peak = float(y.max())
    deviation = y - final
    significant = np.abs(deviation) > 1e-3 * max(peak, 1e-12)
    signs = np.sign(deviation[significant])
    crossings = int(np.count_nonzero(np.diff(signs)))
    return {'peak': peak, 'final': final, 'crossings_of_final_value': crossings,
            'oscillates': crossings >= 2}


def simulate(network: str, settings: dict, duration: float, dt: float) -> dict:
    """Run one network; return a dict with traces, summary inputs and conditions."""
    result: dict = {'extra': {}}
    if network == 'neuron':
        neuron = MatsuokaNeuron(stimulus=settings['u'], **_matsuoka_kwargs(settings))
        times, y = neuron.step_response(duration, dt)
        result.update(times=times, outputs={'y': y}, conditions=neuron.conditions)
        result['extra']['step_response'] = _step_response_summary(y)
    elif network in ('two_neuron', 'four_neuron_a', 'four_neuron_b'):
        kwargs = _matsuoka_kwargs(settings)
        kwargs.update(tonic_input=settings['u'], inhibition=settings['w'])
        if network == 'two_neuron':
            net = two_neuron_oscillator(**kwargs)
            result['extra']['matsuoka_2011_frequency_hz'] = _predicted_frequency(
                net.conditions, settings['tau'], settings['tau_prime'], settings['beta'],
                settings['w'])
        else:
            net = four_neuron_network(network[-1], **kwargs)
        times, y = net.simulate(duration, dt)
        result.update(times=times, outputs={'y1 - y2': y[:, 0] - y[:, 1]},
                      phase_signals={f'y{i + 1}': y[:, i] for i in range(net.size)},
                      neuron_outputs=y, conditions=net.conditions)
    elif network == 'cpg4':
        cpg = MatsuokaCpg(_cpg_values(network, settings))
        steps = int(round(duration / dt))
        ye = np.empty((steps + 1, 4))
        yf = np.empty((steps + 1, 4))
        zeros = (0.0, 0.0, 0.0, 0.0)
        ye[0] = cpg.y_extensor
        yf[0] = cpg.y_flexor
        for k in range(1, steps + 1):
            cpg.step(dt, zeros, zeros, False, False)
            ye[k] = cpg.y_extensor
            yf[k] = cpg.y_flexor
        times = dt * np.arange(steps + 1)
        p = cpg.params
        result.update(times=times, outputs={n: ye[:, i] - yf[:, i]
                                            for i, n in enumerate(CPG_JOINT_NAMES)},
                      y_extensor=ye, y_flexor=yf, conditions=cpg.conditions,
                      parameters=p.to_dict())
        result['extra']['matsuoka_2011_frequency_hz'] = _predicted_frequency(
            cpg.conditions, p.tau_membrane, p.tau_adaptation, p.adaptation_gain,
            p.w_extensor_flexor)
    elif network == 'van_der_pol':
        oscillator = _vdp_from(settings['mu'], settings['rho_squared'], settings['g_squared'])
        times, states = oscillator.simulate(duration, dt)
        result.update(times=times, outputs={'x': states[:, 0]}, states=states, conditions={})
    elif network == 'vdp4':
        cpg = VanDerPolCpg(_cpg_values(network, settings))
        times, targets = analysis.run_isolated(cpg, duration, dt)
        result.update(times=times, outputs={n: targets[:, i]
                                            for i, n in enumerate(CPG_JOINT_NAMES)},
                      conditions={}, parameters=cpg.params.to_dict())
    else:  # argparse restricts the choices
        raise LabError(f'unknown network {network!r}')
    return result


def _predicted_frequency(conditions: dict, tau: float, tau_adaptation: float, beta: float,
                         inhibition: float) -> float | None:
    # the approximation means nothing outside 1 + tau/T < a < 1 + b: report null there
    if not (conditions['matsuoka2011_lower']['holds']
            and conditions['matsuoka2011_upper']['holds']):
        return None
    return matsuoka_2011_frequency_hz(tau, tau_adaptation, beta, inhibition)


def _vdp_from(mu: float, rho_squared: float, g_squared: float,
              initial_state: Sequence[float] = (1.0, 0.0)) -> VanDerPolOscillator:
    if rho_squared < 0.0 or g_squared < 0.0:
        raise LabError(f'rho^2={rho_squared} and g^2={g_squared} must be >= 0')
    return VanDerPolOscillator(mu, math.sqrt(rho_squared), math.sqrt(g_squared),
                               initial_state=initial_state)


def run(argv: Sequence[str] | None = None) -> dict:
    """Parse ``argv``, simulate, optionally plot; return the JSON-ready report dict."""
    args = build_parser().parse_args(argv)
    settings = _resolve(args)
    network = args.network
    duration = _DURATION[network] if args.duration is None else args.duration
    dt = _DT[network] if args.dt is None else args.dt
    if not (math.isfinite(dt) and dt > 0.0):
        raise LabError(f'--dt {dt} must be > 0 (s)')
    # checked before anything is allocated: every sample is kept
    low, high = 4.0 * dt, MAX_SAMPLES * dt
    if not (math.isfinite(duration) and low <= duration <= high):
        raise LabError(f'--duration {duration:g} s is out of range; allowed: [{low:g}, {high:g}] '
                       f's at --dt {dt:g} s (4 to {MAX_SAMPLES} samples)')
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter('always')
        try:
            result = simulate(network, settings, duration, dt)
        except ValueError as exc:   # e.g. a --dt above the CPG's MAX_STEP_DT
            raise LabError(str(exc)) from exc
    messages = [str(w.message) for w in caught]
    summary = analysis.summarize(result['outputs'], dt,
                                 phase_signals=result.get('phase_signals'))
    parameters = result.get('parameters') or {k: v for k, v in settings.items()
                                              if k not in ('param',)}
    report = {
        'network': network,
        'parameters': parameters,
        'duration_s': duration,
        'dt_s': dt,
        'output': next(iter(result['outputs'])),
        'oscillating': summary.oscillating,
        'frequency_hz': summary.frequency_hz,
        'amplitude': summary.amplitude,
        'amplitudes': summary.amplitudes,
        'phase_lags_deg': summary.phase_lags_deg,
        'conditions': result['conditions'],
        'warnings': messages,
    }
    report.update(result['extra'])
    if args.plot:
        from . import lab_plots  # matplotlib only when asked for

        lab_plots.plot(network, settings, result, report, args.plot)
        report['plot'] = args.plot
    report['_json'] = args.json
    return report


def _print_text(report: dict) -> None:
    print(f'network {report["network"]}: output {report["output"]}')
    state = 'oscillating' if report['oscillating'] else 'not oscillating'
    print(f'  {state}; frequency {report["frequency_hz"]:.6g} Hz; '
          f'amplitude {report["amplitude"]:.6g}')
    for name, value in report['amplitudes'].items():
        print(f'  amplitude {name}: {value:.6g}')
    for name, value in report['phase_lags_deg'].items():
        print(f'  phase lag {name}: {value:.1f} deg')
    if report.get('matsuoka_2011_frequency_hz') is not None:
        print(f'  Matsuoka 2011 frequency approximation: '
              f'{report["matsuoka_2011_frequency_hz"]:.6g} Hz')
    for key, entry in report['conditions'].items():
        print(f'  [{"holds" if entry["holds"] else "fails"}] eq. {key}: {entry["inequality"]}: '
              f'{entry["value"]:.6g} vs {entry["bound"]:.6g} (margin {entry["margin"]:+.6g})')
    if 'plot' in report:
        print(f'  figure written to {report["plot"]}')


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``oscillator_lab`` executable; returns the exit status."""
    try:
        report = run(argv)
    except ValueError as error:  # LabError, bad parameter values from the core
        print(f'oscillator_lab: error: {error}', file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print('oscillator_lab: interrupted', file=sys.stderr)
        return 130
    as_json = report.pop('_json')
    for message in report['warnings']:
        print(f'warning: {message}', file=sys.stderr)
    if as_json:
        print(json.dumps(report, allow_nan=False))
    else:
        _print_text(report)
    return 0


if __name__ == '__main__':
    sys.exit(main())
