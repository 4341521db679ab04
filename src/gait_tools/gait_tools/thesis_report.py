"""thesis_report: the thesis' figures of chapters 4, 5 and appendix A, drawn here, each beside
its caption with a verdict.

    thesis_report --out DIR [--fast] [--preset NAME] [--vdp-preset NAME]

Writes DIR/index.html, DIR/summary.json and one PNG per figure. For each figure of the
thesis' list of figures in chapters 4, 5 and appendix A (4.1, 4.2, 4.4, 4.5 a-e, 4.7, 4.8,
4.9 a-d, 5.7-5.18, A.2, A.3) a section gives the thesis' caption, our plot, the parameters and
the command that reproduces it, what the thesis says the figure shows, what was measured here
and a verdict: `reproduced` (the thesis' claim holds, measured), `differs` (how, with the
numbers) or `not reproducible` (why). A table at the top counts the verdicts. Two experiments
the thesis reports without a figure of ours elsewhere run here too: the tonic input against
the CPG frequency on the walking robot (Fig. 5.9), and the 10 deg V with each controller term
beyond the thesis off in turn (what Fig. 5.17-5.18 owe to them).

The walking figures come from the in-process closed loop (gait_tools.harness, which computes
the trajectory the ROS graph computes in sync mode) and are drawn by gait_report's figure
functions, so they are the figures `scripts/walk` writes for a recorded run. The chapter 4
figures come from cpg_generator's oscillators (oscillator_lab runs the same networks).

--fast shortens every simulation (seconds instead of a minute): the page and every section are
written, but the verdicts that need a settled gait are measured on too little to mean much
(the page says so at the top). The full page takes a few minutes on two cores.

Exit status: 0 with the page written; 2 for a bad option; 1 when DIR cannot be written.
"""
from __future__ import annotations

import dataclasses
import html
import json
import math
import sys
import time
import warnings
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from biped_sim.ground_contact import GROUND_MODELS  # noqa: E402
from biped_sim.model import JOINT_NAMES  # noqa: E402
from biped_sim.terrain import TerrainSpec  # noqa: E402
from cpg_generator import analysis  # noqa: E402
from cpg_generator.conditions import OscillationConditionWarning  # noqa: E402
from cpg_generator.factory import create_cpg  # noqa: E402
from cpg_generator.speed import nominal_values  # noqa: E402
from cpg_generator.matsuoka_networks import MatsuokaNeuron, two_neuron_oscillator  # noqa: E402
from cpg_generator.van_der_pol import VanDerPolOscillator  # noqa: E402
from node_support.cli import ArgumentParser  # noqa: E402
from posture_controller.parameters import slope_term_ablations  # noqa: E402

from gait_tools import gait_report  # noqa: E402
from gait_tools.gait_search.scoring import climbed  # noqa: E402
from gait_tools.gait_search.space import apply_overrides  # noqa: E402
from gait_tools.harness import ClosedLoop, load_preset  # noqa: E402
from gait_tools.robot_timing import ModelError  # noqa: E402
from gait_tools.series import WalkSeries  # noqa: E402

REPRODUCED, DIFFERS, NOT_REPRODUCIBLE = 'reproduced', 'differs', 'not reproducible'
VERDICTS = (REPRODUCED, DIFFERS, NOT_REPRODUCIBLE)

CAPTIONS = {
    '4.1': 'Step response of a single neuron with different value of self-adaptation rate. '
           'for all curves, tau = 1, beta = 2 and theta = 0',
    '4.2': "Step response of a single neuron with different value of beta. for all curves, "
           "tau = 1, and tau'/beta = 5",
    '4.4': "Output of each neuron of the network, tau = 1, tau' = 10, beta = 5 and u1 = u2 = 1 "
           'and w12 = w21 = 2',
    '4.5': "Output of neuron 1 with various parameters. a: tau = 1, tau' = 10, beta = 5, "
           'u1 = u2 = 1, w12 = w21 = 2. b: beta = 2. c: tau = 2. d: tau\' = 5. e: w12 = w21 = 4',
    '4.7': 'Output of a single Van de Pol Oscillator. mu = 1, g^2 = 1, rho^2 = 1',
    '4.8': 'The limit cycle behavior of a single Van de Pol Oscillator with various initial '
           "conditions: (x, x') = (3, 2), (2, 1) and (-1, 2)",
    '4.9': 'a: mu = 1, g^2 = 1, rho^2 = 1, b: mu = 2, c: rho^2 = 4, d: g^2 = 4',
    '5.7': 'Simulation result',
    '5.8': 'Neural activities of the CPG',
    '5.9': 'NO output with different membrane potentials. From up to down u = 6, u = 5 and '
           'u = 4',
    '5.10': 'Torque generated at hip',
    '5.11': 'Torque generated at knee',
    '5.12': 'Torque generated at ankle',
    '5.13': 'Hip joint angles',
    '5.14': 'Knee joint angles',
    '5.15': 'Ankle joint angles',
    '5.16': 'Limit cycle behavior of the hip joints',
    '5.17': 'Body velocity along the slope',
    '5.18': 'Pattern shift from downslope to upslope',
    'A.2': 'Neural activities of four Van der Pol Bipedal',
    'A.3': 'Stick diagram of bipedal robot',
}
"""The thesis' captions (its list of figures), typos included."""

V_TERRAIN = TerrainSpec('slope_down_up', slope_deg=10.0, transition_m=1.0)
"""The thesis' section 5.8 ground: 10 deg down (1 m here), then 10 deg up."""

TONIC_SCALES = (0.8, 1.0, 1.2)
"""Fig. 5.9: the tonic input u0 times these (the thesis' 4, 5, 6 are 0.8, 1, 1.2 of 5)."""

CPG, CONTROLLER = 'cpg_node', 'posture_controller_node'
ENTRAINED_WITHIN_STEPS = 4
"""Fig. 5.7: the rhythm counts as entrained "within a few steps" when every CPG period from
then on is within 5 % of the settled one after at most this many steps (the thesis: three)."""
STEADY_STRIDE_CV = 0.05
"""A walk whose stride CV is below this repeats each stride: a periodic pattern, a limit
cycle (the walking target: stride_cv < 0.05)."""
WALKING_SPEED_MPS = 0.025
"""Below this mean speed a run without a fall is standing (gait_search's gate)."""


@dataclasses.dataclass(frozen=True)
class Durations:
    """Sim time of each kind of run [s]."""

    level: float = 60.0
    v: float = 60.0
    sweep: float = 30.0
    thesis: float = 20.0
    network_dt: float = 0.01
    """Integration step of the chapter 4 networks [time units of tau]."""
    oscillator: float = 200.0
    """Length of the two-neuron oscillator runs (Fig. 4.4-4.5) [time units of tau]."""


FULL = Durations()
FAST = Durations(level=2.0, v=2.0, sweep=1.0, thesis=0.5, network_dt=0.05, oscillator=100.0)


@dataclasses.dataclass
class Section:
    """One figure of the thesis and ours."""

    figure: str
    image: str | None
    setup: str
    claim: str
    finding: str
    verdict: str
    table: str = ''

    def __post_init__(self):
        if self.verdict not in VERDICTS:
            raise ValueError(f'verdict {self.verdict!r} is none of {VERDICTS}')


def _pct(value: float) -> str:
    return f'{100.0 * value:.1f} %'


def _save(fig, path: Path) -> None:
    fig.savefig(path, dpi=90)
    plt.close(fig)


# ------------------------------------------------------------------------------ chapter 4
def _undershoot(y: np.ndarray) -> float:
    """How far a step response falls below its final value after its peak, relative to the
    peak's height above it (0: over-damped)."""
    final = float(y[-1])
    peak = int(np.argmax(y))
    return max(final - float(y[peak:].min()), 0.0) / max(float(y[peak]) - final, 1e-12)


def fig_4_1(out: Path, d: Durations) -> Section:
    dt = d.network_dt
    fig, ax = plt.subplots(figsize=(7, 3.5))
    rows, mismatched = [], []
    thesis_calm = {10.0: True, 8.0: True, 4.0: False, 2.0: False}
    for tau_prime, calm in thesis_calm.items():
        neuron = MatsuokaNeuron(1.0, tau_prime, 2.0, 0.0, 1.0)
        t, y = neuron.step_response(50.0, dt)
        ax.plot(t, y, label=f"tau' = {tau_prime:g}")
        under = _undershoot(y)
        eq46 = neuron.conditions['4.6']
        measured_calm = under < 1e-6
        rows.append((tau_prime, calm, eq46, under))
        if measured_calm != calm:
            mismatched.append(tau_prime)
    ax.set_xlabel('time')
    ax.set_ylabel('output y')
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    _save(fig, out / 'fig_4_1.png')
    lines = '; '.join(
        f"tau' {tp:g}: undershoot {_pct(u)} of the peak, eq. 4.6 "
        f"{e['value']:g} {'>=' if e['holds'] else '<'} {e['bound']:g}"
        for tp, _, e, u in rows)
    verdict = REPRODUCED if not mismatched else DIFFERS
    finding = (f'{lines}. The undershoot appears exactly where eq. 4.6 fails. ' + (
        f"The thesis' text calls tau' = {', '.join(f'{m:g}' for m in mismatched)} over-damped, "
        'which eq. 4.6 (its own condition) contradicts: the response dips below its final '
        'value, slightly. This page and the test of eq. 4.6 '
        '(src/cpg_generator/test/test_matsuoka_networks.py) follow eq. 4.6.'
        if mismatched else ''))
    return Section('4.1', 'fig_4_1.png', "MatsuokaNeuron(tau 1, tau' 10/8/4/2, beta 2, theta 0), "
                   f'a unit step from rest, 50 s at dt {dt:g}; '
                   '`oscillator_lab --network neuron --tau-prime 8 --plot OUT.png`',
                   "tau' 10 and 8 give an over-damped response, 4 and 2 an oscillation "
                   '(section 4.1.2)', finding, verdict)


def fig_4_2(out: Path, d: Durations) -> Section:
    dt = d.network_dt
    fig, ax = plt.subplots(figsize=(7, 3.5))
    finals = []
    for beta in (0.5, 1.0, 2.0, 4.0):
        t, y = MatsuokaNeuron(1.0, 5.0 * beta, beta, 0.0, 1.0).step_response(60.0, dt)
        ax.plot(t, y, label=f'beta = {beta:g}')
        finals.append((beta, float(y[-1])))
    ax.set_xlabel('time')
    ax.set_ylabel('output y')
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    _save(fig, out / 'fig_4_2.png')
    ok = all(abs(y - 1.0 / (1.0 + b)) < 1e-2 for b, y in finals)
    return Section('4.2', 'fig_4_2.png', "MatsuokaNeuron(tau 1, tau' = 5 beta, beta 0.5/1/2/4), "
                   'unit step, 60 s; `oscillator_lab --network neuron --beta 2 --tau-prime 10 '
                   '--plot OUT.png`',
                   'a larger adaptation beta lowers the settled firing rate (the figure; eq. '
                   '4.3-4.5 give y = u / (1 + beta) at rest)',
                   'settled outputs ' + ', '.join(f'beta {b:g}: {y:.3f} (u/(1+beta) = '
                                                  f'{1 / (1 + b):.3f})' for b, y in finals),
                   REPRODUCED if ok else DIFFERS)


def _two_neuron(dt: float, duration: float, **change) -> tuple[np.ndarray, np.ndarray]:
    kwargs = dict(tau=1.0, tau_adaptation=10.0, adaptation_gain=5.0, tonic_input=1.0,
                  inhibition=2.0, warn=False)
    kwargs.update(change)
    return two_neuron_oscillator(**kwargs).simulate(duration, dt)


def fig_4_4(out: Path, d: Durations) -> Section:
    dt = d.network_dt
    t, y = _two_neuron(dt, d.oscillator)
    fig, ax = plt.subplots(figsize=(8, 3.5))
    ax.plot(t, y[:, 0], label='y1')
    ax.plot(t, y[:, 1], '--', label='y2')
    ax.set_xlim(0, 80)
    ax.set_xlabel('time')
    ax.set_ylabel('neuron output')
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    _save(fig, out / 'fig_4_4.png')
    half = t.size // 2
    summary = analysis.summarize({'y1': y[half:, 0]}, dt,
                                 phase_signals={'y1': y[half:, 0], 'y2': y[half:, 1]})
    lag = summary.phase_lags_deg.get('y1->y2')
    both = float(np.mean(np.minimum(y[half:, 0], y[half:, 1]) > 1e-9))
    ok = summary.oscillating and lag is not None and abs(abs(lag) - 180.0) < 20.0 and both < 0.1
    return Section('4.4', 'fig_4_4.png', "two_neuron_oscillator(tau 1, tau' 10, beta 5, u 1, "
                   f'w 2), {d.oscillator:g} time units at dt {dt:g}; '
                   '`oscillator_lab --network two_neuron --plot OUT.png`',
                   'the two neurons fire in turn, one at a time (mutual inhibition and '
                   'adaptation, section 4.1.3)',
                   f"period {1 / summary.frequency_hz:.2f} (frequency {summary.frequency_hz:.4f}) "
                   f'in time units of tau, y2 lags y1 by {abs(lag):.0f} deg; both fire '
                   f'together {_pct(both)} of the time (the hand-over)'
                   if summary.oscillating else 'no sustained oscillation',
                   REPRODUCED if ok else DIFFERS)


FIG_4_5_PANELS = (('a', {}), ('b', {'adaptation_gain': 2.0}), ('c', {'tau': 2.0}),
                  ('d', {'tau_adaptation': 5.0}), ('e', {'inhibition': 4.0}))
#: What the thesis says each change does to the frequency (section 4.1.3): positive
#: correlation with beta, negative with tau, tau' and w.
FIG_4_5_EXPECTED = {'b': 'lower', 'c': 'lower', 'd': 'higher', 'e': 'lower'}


def fig_4_5(out: Path, d: Durations) -> Section:
    dt = d.network_dt
    fig, axes = plt.subplots(len(FIG_4_5_PANELS), 1, figsize=(8, 8), sharex=True)
    freq = {}
    for ax, (panel, change) in zip(axes, FIG_4_5_PANELS):
        t, y = _two_neuron(dt, d.oscillator, **change)
        ax.plot(t, y[:, 0], 'k', lw=0.8)
        ax.set_xlim(0, 100)
        ax.set_ylabel(panel, rotation=0, labelpad=10)
        ax.grid(alpha=0.3)
        half = t.size // 2
        freq[panel] = analysis.frequency_hz(y[half:, 0], dt)
    axes[-1].set_xlabel('time')
    axes[0].set_title('y1 of neuron 1', fontsize=10)
    fig.tight_layout()
    _save(fig, out / 'fig_4_5.png')
    parts, wrong = [], []
    for panel, expected in FIG_4_5_EXPECTED.items():
        got = 'higher' if freq[panel] > freq['a'] else 'lower'
        parts.append(f"{panel}: {freq[panel]:.4f} ({got}, thesis: {expected})")
        if got != expected:
            wrong.append(panel)
    return Section('4.5', 'fig_4_5.png', "two_neuron_oscillator, panel a as Fig. 4.4, b beta 2, "
                   "c tau 2, d tau' 5, e w 4; "
                   f'{d.oscillator:g} time units each',
                   "the frequency rises with beta and falls with tau, tau' and w (section "
                   '4.1.3)',
                   f"frequency a: {freq['a']:.4f}; " + '; '.join(parts),
                   REPRODUCED if not wrong else DIFFERS)


def _vdp(dt: float, mu: float, rho_squared: float, g_squared: float, state=(1.0, 0.0),
         duration: float = 60.0) -> tuple[np.ndarray, np.ndarray]:
    osc = VanDerPolOscillator(mu, math.sqrt(rho_squared), math.sqrt(g_squared),
                              initial_state=state)
    return osc.simulate(duration, dt)


def fig_4_7(out: Path, d: Durations) -> Section:
    dt = d.network_dt
    t, s = _vdp(dt, 1.0, 1.0, 1.0)
    fig, ax = plt.subplots(figsize=(8, 3.5))
    ax.plot(t, s[:, 0], 'k')
    ax.set_xlabel('time')
    ax.set_ylabel('x')
    ax.grid(alpha=0.3)
    _save(fig, out / 'fig_4_7.png')
    x = s[t.size // 2:, 0]
    ok = x.max() > 0 > x.min()
    return Section('4.7', 'fig_4_7.png', 'VanDerPolOscillator(mu 1, rho 1, g 1) from (1, 0), 60 s '
                   f'at dt {dt:g}; `oscillator_lab --network van_der_pol --plot OUT.png`',
                   'a continuous oscillation through positive and negative values (section '
                   '4.2.1)',
                   f'x swings {x.min():+.3f} .. {x.max():+.3f} at '
                   f'{analysis.frequency_hz(x, dt):.4f} (per time unit)',
                   REPRODUCED if ok else DIFFERS)


FIG_4_8_STATES = ((3.0, 2.0), (2.0, 1.0), (-1.0, 2.0))


def fig_4_8(out: Path, d: Durations) -> Section:
    dt = d.network_dt
    fig, ax = plt.subplots(figsize=(5, 4.5))
    amplitudes, settle = [], []
    for state in FIG_4_8_STATES:
        t, s = _vdp(dt, 1.0, 1.0, 1.0, state, 40.0)
        line, = ax.plot(s[:, 0], s[:, 1], lw=0.8, label=f'from {state}')
        ax.plot(*state, 'o', color=line.get_color(), ms=4)
        late = s[t.size // 2:, 0]
        amplitudes.append(analysis.amplitude(late))
        radius = np.hypot(s[:, 0], s[:, 1])
        final = np.hypot(s[t.size // 2:, 0], s[t.size // 2:, 1])
        inside = (radius >= final.min() * 0.98) & (radius <= final.max() * 1.02)
        outside = np.flatnonzero(~inside)
        settle.append(float(t[outside[-1] + 1]) if outside.size else 0.0)
    ax.set_xlabel('x')
    ax.set_ylabel("x'")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    _save(fig, out / 'fig_4_8.png')
    spread = max(amplitudes) - min(amplitudes)
    return Section('4.8', 'fig_4_8.png', 'VanDerPolOscillator(mu 1, rho 1, g 1) from the three '
                   'initial states, 40 s',
                   'every start falls into the same limit cycle within a few seconds (section '
                   '4.2.1)',
                   'settled amplitudes ' + ', '.join(f'{a:.3f}' for a in amplitudes)
                   + f' (spread {spread:.1e}); within 2 % of the cycle after '
                   + ', '.join(f'{s:.1f}' for s in settle) + ' time units',
                   REPRODUCED if spread < 1e-2 and max(settle) < 20.0 else DIFFERS)


FIG_4_9_PANELS = (('a', 1.0, 1.0, 1.0), ('b', 2.0, 1.0, 1.0), ('c', 1.0, 4.0, 1.0),
                  ('d', 1.0, 1.0, 4.0))


def fig_4_9(out: Path, d: Durations) -> Section:
    dt = d.network_dt
    fig, axes = plt.subplots(4, 1, figsize=(8, 7), sharex=True)
    f, a = {}, {}
    for ax, (panel, mu, rho2, g2) in zip(axes, FIG_4_9_PANELS):
        t, s = _vdp(dt, mu, rho2, g2, duration=60.0)
        ax.plot(t, s[:, 0], 'k', lw=0.8)
        ax.set_ylabel(panel, rotation=0, labelpad=10)
        ax.grid(alpha=0.3)
        late = s[t.size // 2:, 0]
        f[panel], a[panel] = analysis.frequency_hz(late, dt), analysis.amplitude(late)
    axes[-1].set_xlabel('time')
    fig.tight_layout()
    _save(fig, out / 'fig_4_9.png')
    # the thesis: frequency strongly down with rho^2, weakly down with mu, up with g^2;
    # amplitude up with rho^2, about the same with mu and g^2
    checks = {'mu 2 lowers the frequency a little': f['a'] * 0.7 < f['b'] < f['a'],
              'rho^2 4 lowers the frequency strongly': f['c'] < f['b'],
              'g^2 4 raises the frequency': f['d'] > f['a'],
              'rho^2 4 raises the amplitude': a['c'] > 1.5 * a['a'],
              'mu and g^2 leave the amplitude about the same':
                  abs(a['b'] / a['a'] - 1) < 0.1 and abs(a['d'] / a['a'] - 1) < 0.1}
    failed = [k for k, ok in checks.items() if not ok]
    finding = '; '.join(f'{p}: {f[p]:.4f} per time unit, amplitude {a[p]:.3f}'
                        for p, *_ in FIG_4_9_PANELS)
    if failed:
        finding += '. Not so here: ' + '; '.join(failed)
    return Section('4.9', 'fig_4_9.png', 'VanDerPolOscillator, a mu 1 rho^2 1 g^2 1, b mu 2, '
                   'c rho^2 4, d g^2 4, from (1, 0), 60 s',
                   'frequency strongly down with rho^2, weakly down with mu, up with g^2; '
                   'amplitude up with rho^2 only (section 4.2.1)', finding,
                   REPRODUCED if not failed else DIFFERS)


# ------------------------------------------------------------------------------ walking runs
@dataclasses.dataclass
class Run:
    """One closed-loop run (ClosedLoop.run with its trace), its series and gait_report's
    summary and arrays of it."""

    result: dict
    series: WalkSeries
    summary: dict
    arrays: dict
    terrain: TerrainSpec


def _walk(preset: Mapping[str, Mapping[str, Any]], terrain: TerrainSpec, duration: float,
          model: ModelError = ModelError(), record: bool = False) -> dict:
    """ClosedLoop.run of `preset` (a settling CPG's condition warning is the page's finding,
    not a warning)."""
    with warnings.catch_warnings():
        warnings.simplefilter('ignore', OscillationConditionWarning)
        return ClosedLoop(preset, terrain, model=model).run(duration, record=record)


def _run(preset: Mapping[str, Mapping[str, Any]], terrain: TerrainSpec, duration: float) -> Run:
    result = _walk(preset, terrain, duration, record=True)
    series = WalkSeries.from_trace(result)
    summary, arrays = gait_report.summarize(series, terrain)
    return Run(result, series, summary, arrays, terrain)


def _walk_words(r: dict) -> str:
    if r['fell']:
        return f"fell at {r['fall_time_s']:.2f} s"
    if abs(r['mean_speed_mps'] or 0.0) < WALKING_SPEED_MPS:
        return (f"stood {r['sim_time_s']:.0f} s without falling, moving "
                f"{r['distance_m'] * 100:+.1f} cm")
    return (f"walked {r['distance_m']:.2f} m in {r['sim_time_s']:.0f} s "
            f"({r['mean_speed_mps']:.3f} m/s)")


def _segments(r: dict) -> dict:
    return {s['name']: s for s in r.get('segments') or []}


def _climbs(r: dict, up: dict) -> bool:
    """Whether a slope_down_up run crossed the V: no fall, and it walked up the upslope."""
    return not r['fell'] and climbed(up)


def _f(value, digits=3) -> str:
    return 'n/a' if value is None else f'{value:.{digits}f}'


def _settled_period(hip_target: np.ndarray, t: np.ndarray) -> tuple[int | None, list]:
    """(the index of the first CPG period from which on every period is within 5 % of the
    settled one, the median of the last third; None without a rhythm), and the periods [s]
    between the left hip target's up-crossings."""
    if hip_target.size < 4 or np.ptp(hip_target) < 0.02:
        return None, []
    dt = float(np.median(np.diff(t)))
    ups = analysis.up_crossing_times(hip_target, dt)
    periods = np.diff(ups)
    if periods.size < 4:
        return None, list(periods)
    settled = float(np.median(periods[-max(3, periods.size // 3):]))
    off = np.flatnonzero(np.abs(periods / settled - 1.0) > 0.05)
    return (int(off[-1]) + 1 if off.size else 0), list(periods)


def walking_sections(out: Path, preset_name: str, d: Durations,
                     progress: Callable[[str], None]) -> list[Section]:
    preset = load_preset(preset_name)
    cmd = f'`gait_eval --preset {preset_name} --duration {d.level:g}`'
    progress(f'level ground, {d.level:g} s')
    level = _run(preset, TerrainSpec(), d.level)
    r, a = level.result, level.arrays
    sections = []

    # Fig. 5.7: the stick diagram, and the thesis' "stable within three steps"
    gait_report.fig_sticks(a, level.terrain, out / 'fig_5_7.png')
    settled_after, periods = _settled_period(a['hip_target'], a['t'])
    # a CPG period is two steps; the thesis: entrained "after three steps"
    ok = (not r['fell'] and settled_after is not None
          and 2 * settled_after <= ENTRAINED_WITHIN_STEPS)
    sections.append(Section(
        '5.7', 'fig_5_7.png', f'preset {preset_name}, level ground, {d.level:g} s; {cmd}',
        'the first two steps are awkward; after three steps the CPG is entrained and a stable '
        'limit cycle emerges (section 5.7)',
        f'{_walk_words(r)}; stride CV {_f(r["stride_cv"])}; every CPG period is within 5 % of '
        f'the settled one from period {settled_after + 1} on, i.e. after {2 * settled_after} '
        f'steps (of {len(periods)} periods)'
        if settled_after is not None else f'{_walk_words(r)}; no settled rhythm',
        REPRODUCED if ok else DIFFERS))

    # Fig. 5.8: neural activity, jerky at first then stable
    gait_report.fig_neural(level.series, float(a['t'][-1]), out / 'fig_5_8.png')
    steady = (not r['fell'] and r['stride_cv'] is not None
              and r['stride_cv'] < STEADY_STRIDE_CV)
    settles = steady and settled_after is not None and settled_after > 0
    sections.append(Section(
        '5.8', 'fig_5_8.png', f'the same run; {cmd}',
        'the oscillator output is jerky at the start, then settles through the entrainment '
        'with the robot (section 5.7.1)',
        f'first CPG periods {", ".join(f"{p:.3f}" for p in periods[:4])} s, '
        f'last {", ".join(f"{p:.3f}" for p in periods[-3:])} s' if periods else 'no rhythm',
        REPRODUCED if settles else DIFFERS))

    sections.append(tonic_section(out, preset_name, preset, d, progress))

    # Fig. 5.10-5.15: torque and angle of one joint each, both legs, as gait_report draws them
    effort, position = a['effort'], a['position']
    t = a['t']
    first = t <= t[0] + 1.0
    later = t > t[0] + 1.0
    numbers = iter(('5.10', '5.11', '5.12', '5.13', '5.14', '5.15'))
    for field, kind, unit in (('effort', 'torque', 'N m'), ('position', 'angle', 'rad')):
        for joint, label in gait_report.JOINT_PANELS:
            number = next(numbers)
            image = f"fig_{number.replace('.', '_')}.png"
            gait_report.fig_joint_panels(a, field, f'{kind} [{unit}]', kind, out / image,
                                         joints=((joint, label),))
            sections.append(_joint_section(number, image, f'{label} {kind}', unit,
                                           effort if field == 'effort' else position, joint,
                                           first, later, r, steady, cmd))

    gait_report.fig_phase(a, out / 'fig_5_16.png')
    sections.append(Section(
        '5.16', 'fig_5_16.png', f'the level run; {cmd}',
        'both hips start at the origin and converge to a constant swing: a limit cycle '
        '(section 5.7.3)',
        f'{_walk_words(r)}; stride CV {_f(r["stride_cv"])}: the orbit closes on itself each '
        'stride', REPRODUCED if steady else DIFFERS))

    sections += v_sections(out, preset_name, preset, d, progress)
    return sections


def _joint_section(number: str, image: str, what: str, unit: str, data: np.ndarray,
                   joint: str, first: np.ndarray, later: np.ndarray, r: dict, steady: bool,
                   cmd: str) -> Section:
    """Fig. 5.10-5.15: one joint's torque or angle in both legs."""
    cols = [JOINT_NAMES.index(f'{side}_{joint}') for side in 'lr']
    peak_first = float(np.abs(data[first][:, cols]).max())
    peak_later = float(np.abs(data[later][:, cols]).max()) if later.any() else float('nan')
    finding = (f'peak |{what}| {peak_first:.2f} {unit} in the first second, '
               f'{peak_later:.2f} {unit} after it; ')
    if number == '5.12':
        claim = ('a sharp rise in both legs during the first step, as the robot overcomes its '
                 'inertia (section 5.7.2)')
        finding += ('higher in the first second, as in the thesis' if peak_first > peak_later
                    else 'not higher in the first second')
        verdict = REPRODUCED if peak_first > peak_later and not r['fell'] else DIFFERS
    else:
        claim = 'a periodic pattern once the CPG has entrained (sections 5.7, 5.7.3)'
        # the thesis draws the curves without their values: only their shape is compared
        finding += (f'stride CV {_f(r["stride_cv"])}: the pattern repeats each stride; the '
                    'thesis draws the curves without their values, so only their shape is '
                    'compared')
        verdict = REPRODUCED if steady else DIFFERS
    return Section(number, image, f'the level run; {cmd}', claim, finding, verdict)


def tonic_section(out: Path, preset_name: str, preset: Mapping, d: Durations,
                  progress: Callable[[str], None]) -> Section:
    """Fig. 5.9: tonic input u0 swept on the walking robot, output gains held (amplitude
    kept) and not held, against the isolated CPG's frequency."""
    cpg = nominal_values(preset[CPG])   # the gait at its nominal speed, as the sweeps change it
    u0 = float(cpg['tonic_input'])
    rows = []
    for scale in TONIC_SCALES:
        u = u0 * scale
        isolated = create_cpg({**cpg, 'tonic_input': u})
        _, targets = analysis.run_isolated(isolated, 10.0, 0.002)
        f_iso = analysis.frequency_hz(targets[targets.shape[0] // 2:, 0], 0.002)
        for held in (True, False):
            values = {'tonic_input': u}
            if held:   # amplitude ~ u0 (Matsuoka's scale invariance): gains / scale keep it
                values.update(output_gain_hip=float(cpg['output_gain_hip']) / scale,
                              output_gain_knee=float(cpg['output_gain_knee']) / scale)
            progress(f'Fig. 5.9: u0 x{scale:g}, gains {"held" if held else "not held"}')
            result = _walk(apply_overrides(preset, {CPG: values}), TerrainSpec(), d.sweep)
            rows.append((scale, u, held, f_iso, result))
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    for held, style in ((True, 'o-'), (False, 's--')):
        pts = [(u, r['cpg_frequency_hz'] or np.nan, r['mean_speed_mps'] or np.nan)
               for _, u, h, _, r in rows if h == held]
        label = 'output gains held (amplitude kept)' if held else 'output gains not held'
        axes[0].plot([p[0] for p in pts], [p[1] for p in pts], style, label=label)
        axes[1].plot([p[0] for p in pts], [p[2] for p in pts], style, label=label)
    iso = [(u, f) for _, u, h, f, _ in rows if h]
    axes[0].plot([p[0] for p in iso], [p[1] for p in iso], 'k:', label='isolated CPG')
    axes[0].set_ylabel('CPG frequency [Hz]')
    axes[1].set_ylabel('mean speed [m/s]')
    for ax in axes:
        ax.set_xlabel('tonic input u0')
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    _save(fig, out / 'fig_5_9.png')
    table = ('<table><tr><th>u0</th><th>output gains</th><th>isolated CPG [Hz]</th>'
             '<th>walking CPG [Hz]</th><th>speed [m/s]</th><th>result</th></tr>' + ''.join(
                 f'<tr><td>{u:.3g}</td><td>{"held" if h else "not held"}</td>'
                 f'<td>{f:.3f}</td><td>{_f(r["cpg_frequency_hz"])}</td>'
                 f'<td>{_f(r["mean_speed_mps"])}</td><td>{html.escape(_walk_words(r))}</td></tr>'
                 for _, u, h, f, r in rows) + '</table>')

    def frequencies(held):
        return [r['cpg_frequency_hz'] for _, _, h, _, r in rows if h == held]

    def falling(fs):   # the thesis: the bigger u, the lower the frequency, at every step
        return None not in fs and all(b < a for a, b in zip(fs, fs[1:]))
    iso_span = max(f for *_, f, _ in rows) - min(f for *_, f, _ in rows)
    words = [f'{name}: ' + ', '.join(_f(f) for f in frequencies(held)) + ' Hz'
             + (' (falling)' if falling(frequencies(held)) else ' (not falling at every step)')
             for name, held in (('gains not held', False), ('gains held', True))]
    finding = (f'isolated CPG: the same frequency for every u0 (spread {iso_span:.1e} Hz: the '
               'Matsuoka network is scale-invariant, so u only scales its amplitude); on the '
               f'robot, for u0 x{", x".join(f"{s:g}" for s in TONIC_SCALES)}, '
               + '; '.join(words) + '.')
    verdict = REPRODUCED if falling(frequencies(False)) else DIFFERS
    if verdict == REPRODUCED:
        finding += (' A larger u0 lowers the frequency only through the entrainment with the '
                    'body, since the isolated CPG keeps its frequency.')
    else:
        finding += (' The thesis reports a frequency falling with u on the robot; this '
                    "preset's walk does not show it at every step. Whatever moves it is the "
                    'entrainment with the body: the isolated CPG keeps its frequency.')
    return Section('5.9', 'fig_5_9.png', f'preset {preset_name}, tonic input u0 = {u0:g} x '
                   f'{", ".join(f"{s:g}" for s in TONIC_SCALES)} (the thesis: 4, 5, 6), the '
                   'output gains divided by the same factor (held) or not, level ground, '
                   f'{d.sweep:g} s each; `gait_eval --params FILE` with tonic_input (and '
                   'output_gain_hip, output_gain_knee) changed',
                   'a larger u lowers the frequency, "as for the isolated CPG of chapter 4" '
                   '(section 5.7.1)', finding, verdict, table)


def v_sections(out: Path, preset_name: str, preset: Mapping, d: Durations,
               progress: Callable[[str], None]) -> list[Section]:
    cmd = (f'`gait_eval --preset {preset_name} --terrain slope_down_up --slope-deg 10 '
           f'--transition-m 1 --duration {d.v:g}`')
    progress(f'the 10 deg V, {d.v:g} s')
    v = _run(preset, V_TERRAIN, d.v)
    marks = gait_report.segment_times(v.arrays, V_TERRAIN)
    gait_report.fig_velocity(v.arrays, v.summary, out / 'fig_5_17.png', marks=marks,
                             along_slope=True)
    gait_report.fig_frequency(v.arrays, out / 'fig_5_18.png', marks=marks)
    seg = _segments(v.result)
    down, up = seg.get('down', {}), seg.get('up', {})
    crossed = _climbs(v.result, up)
    slower_up_speed = (crossed and up.get('mean_speed_mps') is not None
                       and up['mean_speed_mps'] < down.get('mean_speed_mps', 0))
    f_down, f_up = down.get('cpg_frequency_hz'), up.get('cpg_frequency_hz')
    slower_up_cpg = crossed and f_down and f_up and f_up < f_down
    speeds = (f"downslope {_f(down.get('mean_speed_mps'))} m/s, upslope "
              f"{_f(up.get('mean_speed_mps'))} m/s")
    rhythm = f'CPG {_f(f_down, 2)} Hz down, {_f(f_up, 2)} Hz up'
    ablation, table = ablation_table(preset, d, progress)
    sections = [
        Section('5.17', 'fig_5_17.png', f'preset {preset_name}, 10 deg down for 1 m, then 10 deg '
                f'up, {d.v:g} s; {cmd}',
                'the robot walks down and then up the slope, slowing once it climbs (section '
                '5.8)', f'{_walk_words(v.result)}; {speeds}',
                REPRODUCED if slower_up_speed else DIFFERS),
        Section('5.18', 'fig_5_18.png', f'the same run; {cmd}',
                'the CPG frequency drops from the downslope to the upslope, which slows the '
                'robot (section 5.8)',
                f'{rhythm}. With each controller term beyond the thesis off in turn ({ablation}):'
                ' the table below.', REPRODUCED if slower_up_cpg else DIFFERS, table)]
    return sections


def ablation_table(preset: Mapping, d: Durations,
                   progress: Callable[[str], None]) -> tuple[str, str]:
    """The V with each slope term off in turn and all off (posture_controller.parameters.
    slope_term_ablations: those on in the preset): (a few words, an HTML table)."""
    rows = []
    for label, names in slope_term_ablations(preset[CONTROLLER]):
        progress(f'the V {label}')
        r = _walk(apply_overrides(preset, {CONTROLLER: {n: 0.0 for n in names}}), V_TERRAIN,
                  d.v)
        seg = _segments(r)
        down, up = seg.get('down', {}), seg.get('up', {})
        crossed = _climbs(r, up)
        f_down, f_up = down.get('cpg_frequency_hz'), up.get('cpg_frequency_hz')
        rows.append((label, r, crossed, f_down, f_up,
                     bool(crossed and f_down and f_up and f_up < f_down)))
    table = ('<table><tr><th>run</th><th>result</th><th>crosses</th><th>CPG down [Hz]</th>'
             '<th>CPG up [Hz]</th><th>upslope CPG slower</th></tr>' + ''.join(
                 f'<tr><td>{html.escape(label)}</td><td>{html.escape(_walk_words(r))}</td>'
                 f'<td>{"yes" if c else "no"}</td><td>{_f(fd, 2)}</td><td>{_f(fu, 2)}</td>'
                 f'<td>{"yes" if s else "no"}</td></tr>' for label, r, c, fd, fu, s in rows)
             + '</table>')
    crossing = [label for label, _, c, *_ in rows if c]
    words = (f"{len(crossing)} of {len(rows)} runs cross" if crossing else 'none crosses')
    return words, table


# ------------------------------------------------------------------------------ appendix A
def appendix_sections(out: Path, vdp_preset: str, d: Durations,
                      progress: Callable[[str], None]) -> list[Section]:
    progress(f'preset {vdp_preset}, level ground, {d.level:g} s')
    walk = _run(load_preset(vdp_preset), TerrainSpec(), d.level)
    progress(f'preset vdp_appendix_a, level ground, {d.thesis:g} s')
    table_a1 = _run(load_preset('vdp_appendix_a'), TerrainSpec(), d.thesis)
    gait_report.fig_neural(walk.series, float(walk.arrays['t'][-1]), out / 'fig_a_2.png')
    gait_report.fig_sticks(walk.arrays, walk.terrain, out / 'fig_a_3.png')
    gait_report.fig_sticks(table_a1.arrays, table_a1.terrain, out / 'fig_a_3_table_a1.png',
                           span_s=1.0, every_s=0.05)
    r, t1 = walk.result, table_a1.result
    walks = not r['fell'] and (r['mean_speed_mps'] or 0) > 0.025
    cmd = f'`gait_eval --preset {vdp_preset} --duration {d.level:g}`'
    a1 = (f'Table A.1 verbatim (`gait_eval --preset vdp_appendix_a`): {_walk_words(t1)} '
          '(its hip targets swing -50..50 deg at 2.8 Hz, beyond the 30 deg hip limit, with no '
          'feedback)')
    return [
        Section('A.2', 'fig_a_2.png', f'preset {vdp_preset} (four coupled Van der Pol '
                f'oscillators with feedback), level ground, {d.level:g} s; {cmd}',
                'the outputs of the four oscillators, mapped to the hip and knee ranges, '
                'drive the biped (appendix A)',
                f'{_walk_words(r)}, CPG {_f(r["cpg_frequency_hz"], 2)} Hz. ' + a1,
                REPRODUCED if walks else DIFFERS),
        Section('A.3', 'fig_a_3.png', f'the same run; {cmd}. Table A.1 verbatim: '
                'fig_a_3_table_a1.png', 'a walking cycle of the Van der Pol-driven biped '
                '(appendix A)',
                f'{_walk_words(r)}; stride CV {_f(r["stride_cv"])}. ' + a1 + '.',
                REPRODUCED if walks else NOT_REPRODUCIBLE),
    ]


# ------------------------------------------------------------------------------ the page
def _thesis_preset_note(d: Durations) -> str:
    """The thesis' own parameters on the robot: Tables 5.2 and 5.3 verbatim, and once more
    without the motors' torque limits (the thesis gives none)."""
    thesis = load_preset('thesis')
    unlimited = apply_overrides(thesis, {
        CONTROLLER: {f'{joint}_torque_limit': 1000.0
                     for joint in ('hip', 'knee', 'ankle', 'hip_roll', 'ankle_roll')},
        'biped_sim_node': {'torque_limits': [1000.0] * len(JOINT_NAMES)}})
    r = _walk(thesis, TerrainSpec(), d.thesis)
    free = _walk(unlimited, TerrainSpec(), d.thesis)
    return (f'Tables 5.2 and 5.3 verbatim (`gait_eval --preset thesis --duration {d.thesis:g}`): '
            f'{_walk_words(r)}, CPG {_f(r["cpg_frequency_hz"], 2)} Hz: eq. 4.21 fails (w_ef 2 '
            "< 1 + tau/tau' = 2.5), so the CPG settles and the robot stands. Without the motor "
            'torque limits (10 N m at hips and knees, 5 N m at the ankles here; the thesis '
            f'gives none; limits raised to 1000 N m): {_walk_words(free)}. These two runs '
            "update the controllers every 0.5 ms, the thesis' T_s (the preset's biped_sim_node "
            'section); every other run of this page every 1 ms, the simulator\'s default. The '
            'walking figures below use the searched default preset instead; docs/thesis.md '
            'lists every departure from the text.')


def conditions_table(presets: Sequence[str]) -> str:
    """Every oscillation condition (eq. 4.6, 4.20-4.23, Matsuoka 2011) of each Matsuoka
    preset's CPG, those that fail included (cpg_generator.conditions)."""
    rows = []
    for name in dict.fromkeys(presets):
        cpg = load_preset(name)[CPG]
        if cpg.get('model', 'matsuoka') != 'matsuoka':
            continue
        with warnings.catch_warnings():
            warnings.simplefilter('ignore', OscillationConditionWarning)
            conditions = create_cpg(cpg).conditions
        failed = [key for key, entry in conditions.items() if not entry['holds']]
        rows.append(f'<tr><td>{html.escape(name)}</td><td>{len(conditions) - len(failed)} of '
                    f'{len(conditions)}</td><td>{html.escape(", ".join(failed) or "none")}'
                    '</td></tr>')
    return ('<table><tr><th>preset</th><th>conditions that hold</th><th>fail</th></tr>'
            + ''.join(rows) + '</table>')


def ground_table(presets: Sequence[str], d: Durations,
                 progress: Callable[[str], None]) -> str:
    """Each preset on level ground under both readings of the thesis' ground constants
    (biped_sim.ground_contact.GROUND_MODELS): where 40000 N/m and 100 N s/m act."""
    rows = []
    for name in dict.fromkeys(presets):
        for ground in GROUND_MODELS:
            progress(f'preset {name}, ground_model {ground}, {d.level:g} s')
            r = _walk(load_preset(name), TerrainSpec(), d.level,
                      model=ModelError(ground_model=ground))
            rows.append(f'<tr><td>{html.escape(name)}</td><td>{ground}</td>'
                        f'<td>{html.escape(_walk_words(r))}</td><td>{_f(r["stride_cv"])}</td>'
                        f'<td>{_f(r["cpg_frequency_hz"], 2)}</td></tr>')
    return ('<table><tr><th>preset</th><th>ground_model</th><th>level ground</th>'
            '<th>stride CV</th><th>CPG [Hz]</th></tr>' + ''.join(rows) + '</table>')


def write_page(out: Path, sections: Sequence[Section], intro: str, fast: bool,
               seconds: float, conditions: str = '', ground: str = '') -> None:
    counts = {v: sum(s.verdict == v for s in sections) for v in VERDICTS}
    summary_rows = ''.join(f'<tr><td><a href="#fig-{s.figure}">{s.figure}</a></td>'
                           f'<td class="{s.verdict.replace(" ", "-")}">{s.verdict}</td>'
                           f'<td>{html.escape(s.claim)}</td></tr>' for s in sections)
    body = []
    for s in sections:
        image = (f'<img src="{s.image}" alt="Fig. {s.figure} reproduced">' if s.image else '')
        body.append(f"""<section id="fig-{s.figure}"><h2>Fig. {s.figure}: {html.escape(
            CAPTIONS[s.figure])}</h2>{image}
<p><b>Verdict: <span class="{s.verdict.replace(' ', '-')}">{s.verdict}</span></b></p>
<p><b>Thesis:</b> {_code(s.claim)}</p>
<p><b>Here:</b> {_code(s.finding)}</p>{s.table}
<p class="note"><b>Run:</b> {_code(s.setup)}</p></section>""")
    fast_note = ('<p class="warn">--fast: every simulation is a few seconds long, so the '
                 'walking verdicts below are measured on too little to mean much.</p>'
                 if fast else '')
    (out / 'index.html').write_text(f"""<!doctype html>
<html><head><meta charset="utf-8"><title>The thesis, figure by figure</title>
<style>body{{font-family:sans-serif;max-width:1000px;margin:auto;line-height:1.4}}
img{{max-width:100%}}td,th{{text-align:left;padding:2px 8px;vertical-align:top}}
.reproduced{{color:#176d17}}.differs{{color:#a05a00}}.not-reproducible{{color:#b00020}}
.note{{color:#555;font-size:90%}}.warn{{color:#b00020}}section{{margin-top:2em}}</style></head>
<body><h1>The thesis, figure by figure</h1>
<p>Feng Kai (2006), chapters 4-5 and appendix A. Each figure of the thesis is drawn again
here with the command that draws it, what the thesis says it shows and a verdict on
whether that holds here, measured.</p>{fast_note}
<p>{_code(intro)}</p>
<p>{counts[REPRODUCED]} reproduced, {counts[DIFFERS]} differ, {counts[NOT_REPRODUCIBLE]} not
reproducible (of {len(sections)}). Written in {seconds:.0f} s by
<code>scripts/run gait_tools thesis_report --out DIR{' --fast' if fast else ''}</code>.</p>
<table><tr><th>figure</th><th>verdict</th><th>what the thesis says it shows</th></tr>
{summary_rows}</table>
<h2>Oscillation conditions of each Matsuoka preset</h2>
<p>Eq. 4.6 (a calm step response), 4.20-4.23 (sufficient conditions for an oscillation) and
Matsuoka's (2011) bounds, each evaluated on the preset's isolated CPG
(<code>scripts/run cpg_generator oscillator_lab --network cpg4 --preset NAME</code> prints every
one with its margin). They are sufficient conditions: the default oscillates although eq. 4.22
fails for its hip neurons; the thesis preset settles as eq. 4.21 predicts.</p>
{conditions}
<h2>The ground (section 5.6)</h2>
<p>The thesis gives the ground as a spring-damper of 40000 N/m and 100 N s/m without saying where
they act. Every figure here uses <code>ground_model: total</code> (the simulator's default): the
constants are the totals under the standing robot, 5000 N/m at each of the 8 sole corners, so it
sinks m g / k = 0.69 mm. In <code>per_point</code> they act at each corner, as the thesis'
simulator applies a ground model's constants at each contact point: 0.086 mm of sinkage
(<code>gait_eval --ground-model per_point</code>). The presets were searched on the first; how
they walk on both:</p>
{ground}
{''.join(body)}</body></html>
""")
    (out / 'summary.json').write_text(json.dumps(
        {'fast': fast, 'counts': counts,
         'figures': [{'figure': s.figure, 'verdict': s.verdict, 'finding': s.finding,
                      'image': s.image} for s in sections]}, indent=2) + '\n')


def _code(text: str) -> str:
    """`backticked` parts as <code>, the rest escaped."""
    parts = text.split('`')
    return ''.join(f'<code>{html.escape(p)}</code>' if i % 2 else html.escape(p)
                   for i, p in enumerate(parts))


CHAPTER_4 = (fig_4_1, fig_4_2, fig_4_4, fig_4_5, fig_4_7, fig_4_8, fig_4_9)


def build(out: Path, fast: bool = False, preset: str = 'default',
          vdp_preset: str = 'van_der_pol',
          progress: Callable[[str], None] = lambda line: None) -> list[Section]:
    """Write the page into `out` (created); returns its sections."""
    start = time.perf_counter()
    out.mkdir(parents=True, exist_ok=True)
    d = FAST if fast else FULL
    progress('chapter 4: the oscillators')
    sections = [make(out, d) for make in CHAPTER_4]
    sections += walking_sections(out, preset, d, progress)
    sections += appendix_sections(out, vdp_preset, d, progress)
    order = list(CAPTIONS)
    sections.sort(key=lambda s: order.index(s.figure))
    intro = _thesis_preset_note(d)
    conditions = conditions_table(('thesis', 'lockstep', preset))
    ground = ground_table((preset, vdp_preset), d, progress)
    write_page(out, sections, intro, fast, time.perf_counter() - start, conditions, ground)
    return sections


def main(argv: Sequence[str] | None = None) -> int:
    parser = ArgumentParser(prog='thesis_report', description=__doc__.split('\n\n')[0])
    parser.add_argument('--out', type=Path, required=True, help='folder of the page')
    parser.add_argument('--fast', action='store_true',
                        help='short simulations (the page in seconds; verdicts not meaningful)')
    parser.add_argument('--preset', default='default',
                        help='the Matsuoka preset of the walking figures (default)')
    parser.add_argument('--vdp-preset', default='van_der_pol',
                        help='the Van der Pol preset of Fig. A.2-A.3 (van_der_pol)')
    args = parser.parse_args(argv)
    for name in (args.preset, args.vdp_preset):
        try:
            load_preset(name)
        except (OSError, ValueError) as exc:
            parser.error(f'preset {name!r}: {exc}')

    def progress(line: str) -> None:
        print(f'thesis_report: {line}', file=sys.stderr, flush=True)
    try:
        sections = build(args.out, args.fast, args.preset, args.vdp_preset, progress)
    except OSError as exc:
        print(f'thesis_report: cannot write {exc.filename or args.out}: {exc.strerror or exc}',
              file=sys.stderr)
        return 1
    counts = {v: sum(s.verdict == v for s in sections) for v in VERDICTS}
    print(f'thesis_report: {args.out / "index.html"}: ' + ', '.join(
        f'{n} {v}' for v, n in counts.items()))
    return 0


if __name__ == '__main__':
    sys.exit(main())
