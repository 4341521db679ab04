"""Figures of ``oscillator_lab --plot`` (thesis Fig. 4.1/4.2, 4.4/4.5, 4.7/4.8/4.9, 5.8, A.2).

Imported only when a plot is requested, so the pure core does not need matplotlib.
"""

from __future__ import annotations

import math

import matplotlib

matplotlib.use('Agg')  # files only; never open a window
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .matsuoka_networks import MatsuokaNeuron, two_neuron_oscillator  # noqa: E402
from .params import CPG_JOINT_NAMES  # noqa: E402
from .van_der_pol import VanDerPolOscillator  # noqa: E402

#: Fig. 4.5 panels: changes from panel a (tau 1, tau' 10, beta 5, u 1, w 2).
FIG_4_5_VARIANTS = (('a', {}), ('b: beta = 2', {'adaptation_gain': 2.0}),
                    ('c: tau = 2', {'tau': 2.0}), ("d: tau' = 5", {'tau_adaptation': 5.0}),
                    ('e: w = 4', {'inhibition': 4.0}))
#: Fig. 4.9 panels: (label, mu, rho^2, g^2).
FIG_4_9_VARIANTS = (('a: mu 1, rho^2 1, g^2 1', 1.0, 1.0, 1.0), ('b: mu = 2', 2.0, 1.0, 1.0),
                    ('c: rho^2 = 4', 1.0, 4.0, 1.0), ('d: g^2 = 4', 1.0, 1.0, 4.0))
#: Fig. 4.8 initial states (x, x').
FIG_4_8_INITIAL_STATES = ((3.0, 2.0), (2.0, 1.0), (-1.0, 2.0))


def _title(report: dict) -> str:
    rhythm = (f'{report["frequency_hz"]:.4g} Hz, amplitude {report["amplitude"]:.4g}'
              if report['oscillating'] else 'no sustained oscillation')
    return f'{report["network"]}: {rhythm}'


def _plot_neuron(settings, result, report, fig):
    axes = fig.subplots(1, 3)
    times = result['times']
    axes[0].plot(times, result['outputs']['y'], 'k')
    axes[0].set_title(f'this run: tau {settings["tau"]:g}, tau\' {settings["tau_prime"]:g}, '
                      f'beta {settings["beta"]:g}', fontsize=9)
    duration = float(times[-1])
    dt = float(times[1] - times[0])
    for tau_prime in (10.0, 8.0, 4.0, 2.0):
        neuron = MatsuokaNeuron(1.0, tau_prime, 2.0, 0.0, settings['u'])
        t, y = neuron.step_response(duration, dt)
        axes[1].plot(t, y, label=f"tau' = {tau_prime:g}")
    axes[1].set_title('Fig. 4.1: tau 1, beta 2, theta 0', fontsize=9)
    for beta in (0.5, 1.0, 2.0, 4.0):
        neuron = MatsuokaNeuron(1.0, 5.0 * beta, beta, 0.0, settings['u'])
        t, y = neuron.step_response(duration, dt)
        axes[2].plot(t, y, label=f'beta = {beta:g}')
    axes[2].set_title("Fig. 4.2: tau 1, tau'/beta = 5", fontsize=9)
    for ax in axes:
        ax.set_xlabel('time [s]')
        ax.set_ylabel('output y')
        ax.grid(alpha=0.3)
    axes[1].legend(fontsize=8)
    axes[2].legend(fontsize=8)


def _plot_two_neuron(settings, result, report, fig):
    grid = fig.add_gridspec(len(FIG_4_5_VARIANTS), 2)
    ax = fig.add_subplot(grid[:, 0])
    y = result['neuron_outputs']
    ax.plot(result['times'], y[:, 0], label='y1')
    ax.plot(result['times'], y[:, 1], label='y2', linestyle='--')
    ax.set_title(f'Fig. 4.4: tau {settings["tau"]:g}, tau\' {settings["tau_prime"]:g}, beta '
                 f'{settings["beta"]:g}, u {settings["u"]:g}, w {settings["w"]:g}', fontsize=9)
    ax.set_xlabel('time [s]')
    ax.set_ylabel('neuron output')
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    duration = min(float(result['times'][-1]), 100.0)
    for row, (label, change) in enumerate(FIG_4_5_VARIANTS):
        kwargs = dict(tau=1.0, tau_adaptation=10.0, adaptation_gain=5.0, tonic_input=1.0,
                      inhibition=2.0, warn=False)
        kwargs.update(change)
        t, out = two_neuron_oscillator(**kwargs).simulate(duration, 0.01)
        axis = fig.add_subplot(grid[row, 1])
        axis.plot(t, out[:, 0], 'k', linewidth=0.8)
        axis.set_ylabel(label.split(':')[0], rotation=0, labelpad=10)
        axis.text(0.99, 0.85, label, transform=axis.transAxes, ha='right', fontsize=8,
                  bbox=dict(facecolor='white', alpha=0.8, edgecolor='none'))
        axis.grid(alpha=0.3)
        if row == 0:
            axis.set_title('Fig. 4.5: y1 of neuron 1', fontsize=9)
        if row < len(FIG_4_5_VARIANTS) - 1:
            axis.tick_params(labelbottom=False)
        else:
            axis.set_xlabel('time [s]')


def _plot_four_neuron(settings, result, report, fig):
    y = result['neuron_outputs']
    axes = fig.subplots(y.shape[1], 1, sharex=True)
    labels = ('y1 extensor 1', 'y2 flexor 1', 'y3 extensor 2', 'y4 flexor 2')
    for i, ax in enumerate(axes):
        ax.plot(result['times'], y[:, i], 'k', linewidth=0.8)
        ax.set_ylabel(labels[i], fontsize=8)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel('time [s]')


def _plot_cpg4(settings, result, report, fig):
    axes = fig.subplots(4, 1, sharex=True)
    times = result['times']
    for i, ax in enumerate(axes):
        ax.plot(times, result['y_extensor'][:, i], label='y_e', linewidth=0.8)
        ax.plot(times, result['y_flexor'][:, i], label='y_f', linewidth=0.8)
        ax.plot(times, result['outputs'][CPG_JOINT_NAMES[i]], 'k', label='y_e - y_f')
        ax.set_ylabel(f'{CPG_JOINT_NAMES[i]}\n[rad]', fontsize=8)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, ncol=3, loc='upper right')
    axes[-1].set_xlabel('time [s]')


def _plot_van_der_pol(settings, result, report, fig):
    grid = fig.add_gridspec(len(FIG_4_9_VARIANTS), 3)
    ax = fig.add_subplot(grid[:, 0])
    ax.plot(result['times'], result['states'][:, 0], 'k')
    ax.set_title(f'Fig. 4.7: mu {settings["mu"]:g}, rho^2 {settings["rho_squared"]:g}, '
                 f'g^2 {settings["g_squared"]:g}', fontsize=9)
    ax.set_xlabel('time [s]')
    ax.set_ylabel('x')
    ax.grid(alpha=0.3)
    cycle = fig.add_subplot(grid[:, 1])
    duration = min(float(result['times'][-1]), 40.0)
    for state in FIG_4_8_INITIAL_STATES:
        oscillator = VanDerPolOscillator(settings['mu'], math.sqrt(settings['rho_squared']),
                                         math.sqrt(settings['g_squared']),
                                         initial_state=state)
        _, states = oscillator.simulate(duration, 0.01)
        cycle.plot(states[:, 0], states[:, 1], linewidth=0.8, label=f'from {state}')
        cycle.plot(*state, 'o', markersize=4, color=cycle.lines[-1].get_color())
    cycle.set_title('Fig. 4.8: limit cycle', fontsize=9)
    cycle.set_xlabel('x')
    cycle.set_ylabel("x'")
    cycle.legend(fontsize=8)
    cycle.grid(alpha=0.3)
    for row, (label, mu, rho_squared, g_squared) in enumerate(FIG_4_9_VARIANTS):
        axis = fig.add_subplot(grid[row, 2])
        oscillator = VanDerPolOscillator(mu, math.sqrt(rho_squared), math.sqrt(g_squared))
        t, states = oscillator.simulate(duration, 0.01)
        axis.plot(t, states[:, 0], 'k', linewidth=0.8)
        axis.text(0.99, 0.8, label, transform=axis.transAxes, ha='right', fontsize=8,
                  bbox=dict(facecolor='white', alpha=0.8, edgecolor='none'))
        axis.grid(alpha=0.3)
        if row == 0:
            axis.set_title('Fig. 4.9', fontsize=9)
        if row < len(FIG_4_9_VARIANTS) - 1:
            axis.tick_params(labelbottom=False)
        else:
            axis.set_xlabel('time [s]')


def _plot_vdp4(settings, result, report, fig):
    axes = fig.subplots(4, 1, sharex=True)
    for i, ax in enumerate(axes):
        ax.plot(result['times'], np.degrees(result['outputs'][CPG_JOINT_NAMES[i]]), 'k',
                linewidth=0.8)
        ax.set_ylabel(f'{CPG_JOINT_NAMES[i]}\n[deg]', fontsize=8)
        ax.grid(alpha=0.3)
    axes[0].set_title('Fig. A.2: four coupled Van der Pol oscillators', fontsize=9)
    axes[-1].set_xlabel('time [s]')


_PLOTTERS = {'neuron': _plot_neuron, 'two_neuron': _plot_two_neuron,
             'four_neuron_a': _plot_four_neuron, 'four_neuron_b': _plot_four_neuron,
             'cpg4': _plot_cpg4, 'van_der_pol': _plot_van_der_pol, 'vdp4': _plot_vdp4}


def plot(network: str, settings: dict, result: dict, report: dict, path: str) -> None:
    """Draw the figure of ``network`` from a simulation result and save it to ``path``."""
    fig = plt.figure(figsize=(14, 7), layout='constrained')
    _PLOTTERS[network](settings, result, report, fig)
    fig.suptitle(_title(report))
    fig.savefig(path, dpi=100)
    plt.close(fig)
