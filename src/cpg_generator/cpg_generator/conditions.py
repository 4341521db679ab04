"""Oscillation conditions of Matsuoka networks (thesis section 4.1; Matsuoka 1985, 2011).

Every function returns a dict ``{key: entry}`` where each entry is

    {"inequality": text, "value": float, "bound": float, "holds": bool, "margin": float}

``margin`` is positive when the inequality holds (``value - bound`` for ">=" and ">",
``bound - value`` for "<=" and "<"). Keys are stable identifiers other tools rely on:

- ``"4.6"``: non-oscillating step response of one neuron, (tau' - tau)^2 >= 4 tau' tau beta.
- ``"4.20a"``, ``"4.20b"``: no stable state with one neuron of a two-neuron oscillator silent,
  written as w12 u2 / (1 + beta) <= u1 (eq. 4.20 multiplied by u2, which keeps it finite).
- ``"4.21"``: sqrt(w12 w21) >= 1 + tau/tau'.
- ``"4.22[i]"``, ``"4.23[i,j]"``: the same two conditions for a network of any size (eq.
  4.22-4.23, neurons numbered from 1; 4.23 only for connected pairs).
- ``"matsuoka2011_lower"``, ``"matsuoka2011_upper"``: 1 + tau/T < a < 1 + b for the
  symmetric two-neuron oscillator (Matsuoka 2011, Biol. Cybern. 104:297), a the mutual
  inhibition, b = beta, T = tau'.
- ``"all_active_equilibrium_exists"``, ``"all_active_equilibrium_unstable"``: beyond the
  thesis. The equilibrium with every neuron firing and the largest real part of the
  eigenvalues of the linearisation there; when it exists and is stable the network settles
  from states near it.

All conditions assume adaptation driven by the output y (eq. 4.4). A threshold theta enters
as an effective tonic input u - theta (substitute x' = x - theta in eq. 4.3-4.5).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Iterable, Mapping

import numpy as np


class OscillationConditionWarning(UserWarning):
    """A parameter set violates a condition for sustained oscillation (thesis 4.20-4.23)."""


def _entry(inequality: str, value: float, bound: float, relation: str) -> dict:
    value = float(value)
    bound = float(bound)
    if relation in ('>=', '>'):
        margin = value - bound
    else:
        margin = bound - value
    holds = margin > 0.0 if relation in ('>', '<') else margin >= 0.0
    return {'inequality': inequality, 'value': value, 'bound': bound, 'holds': bool(holds),
            'margin': float(margin)}


def single_neuron_conditions(tau: float, tau_adaptation: float,
                             adaptation_gain: float) -> dict[str, dict]:
    """Eq. 4.6: the step response of one neuron does not oscillate.

    Derived from the characteristic polynomial tau tau' s^2 + (tau + tau') s + 1 + beta of
    eq. 4.3-4.4 while the neuron fires.
    """
    return {'4.6': _entry("(tau' - tau)^2 >= 4 tau' tau beta", (tau_adaptation - tau) ** 2,
                          4.0 * tau_adaptation * tau * adaptation_gain, '>=')}


def matsuoka_2011_conditions(tau: float, tau_adaptation: float, adaptation_gain: float,
                             inhibition: float) -> dict[str, dict]:
    """Matsuoka (2011): the symmetric two-neuron oscillator oscillates iff
    1 + tau/T < a < 1 + b (a inhibition weight, b adaptation gain, T = tau')."""
    return {
        'matsuoka2011_lower': _entry("a > 1 + tau/T", inhibition,
                                     1.0 + tau / tau_adaptation, '>'),
        'matsuoka2011_upper': _entry('a < 1 + b', inhibition, 1.0 + adaptation_gain, '<'),
    }


def matsuoka_2011_frequency_hz(tau: float, tau_adaptation: float, adaptation_gain: float,
                               inhibition: float) -> float:
    """Matsuoka (2011) approximation of the two-neuron oscillator's frequency, in Hz.

    omega = (1/T) sqrt(((tau + T) b - tau a) / (tau a)); independent of the tonic input.
    Meaningful only where :func:`matsuoka_2011_conditions` hold; returns 0.0 where the
    radicand is not positive.
    """
    if inhibition <= 0.0:
        return 0.0
    radicand = (((tau + tau_adaptation) * adaptation_gain - tau * inhibition)
                / (tau * inhibition))
    if radicand <= 0.0:
        return 0.0
    return math.sqrt(radicand) / tau_adaptation / (2.0 * math.pi)


def two_neuron_conditions(tau: float, tau_adaptation: float, adaptation_gain: float,
                          u1: float, u2: float, w12: float, w21: float,
                          threshold: float = 0.0) -> dict[str, dict]:
    """Eq. 4.20-4.21 for the two-neuron oscillator (eq. 4.17-4.19), plus eq. 4.6 and, when
    symmetric (w12 = w21), the Matsuoka 2011 bounds."""
    e1 = u1 - threshold
    e2 = u2 - threshold
    result = {
        '4.20a': _entry('w12 u2 / (1 + beta) <= u1', w12 * e2 / (1.0 + adaptation_gain), e1,
                        '<='),
        '4.20b': _entry('w21 u1 / (1 + beta) <= u2', w21 * e1 / (1.0 + adaptation_gain), e2,
                        '<='),
        '4.21': _entry("sqrt(w12 w21) >= 1 + tau/tau'", math.sqrt(max(w12 * w21, 0.0)),
                       1.0 + tau / tau_adaptation, '>='),
    }
    if w12 == w21:
        result.update(matsuoka_2011_conditions(tau, tau_adaptation, adaptation_gain, w12))
    result.update(single_neuron_conditions(tau, tau_adaptation, adaptation_gain))
    return result


def network_conditions(tau: float, tau_adaptation: float, adaptation_gain: float,
                       tonic_inputs: Iterable[float], weights, threshold: float = 0.0,
                       include_equilibrium: bool = True) -> dict[str, dict]:
    """Eq. 4.22-4.23 for a mutually inhibiting network of any size (eq. 4.7-4.9).

    ``weights[i][j]`` is the inhibition of neuron i by neuron j (positive = inhibitory).
    Keys count neurons from 1. With ``include_equilibrium`` the all-active equilibrium checks
    (beyond the thesis) are added.
    """
    w = np.asarray(weights, dtype=float)
    u = np.asarray(list(tonic_inputs), dtype=float) - threshold
    n = w.shape[0]
    if w.shape != (n, n) or u.shape != (n,):
        raise ValueError(f'weights must be ({n}, {n}) and tonic_inputs ({n},); got '
                         f'{w.shape} and {u.shape}')
    result: dict[str, dict] = {}
    for i in range(n):
        load = float(np.dot(w[i], u)) / (1.0 + adaptation_gain)
        result[f'4.22[{i + 1}]'] = _entry('sum_j w_ij u_j / (1 + beta) <= u_i', load, u[i],
                                          '<=')
    bound = 1.0 + tau / tau_adaptation
    for i in range(n):
        for j in range(i + 1, n):
            if w[i, j] != 0.0 or w[j, i] != 0.0:
                result[f'4.23[{i + 1},{j + 1}]'] = _entry(
                    "sqrt(w_ij w_ji) >= 1 + tau/tau'",
                    math.sqrt(max(w[i, j] * w[j, i], 0.0)), bound, '>=')
    if include_equilibrium:
        result.update(all_active_equilibrium_conditions(tau, tau_adaptation, adaptation_gain,
                                                        u, w))
    return result


def all_active_equilibrium_conditions(tau: float, tau_adaptation: float,
                                      adaptation_gain: float, effective_inputs,
                                      weights) -> dict[str, dict]:
    """Beyond the thesis: does the all-firing equilibrium exist, and is it unstable?

    At the equilibrium y = v = x - theta, so ((1 + beta) I + W) y = u - theta. The
    linearisation there is [[-(I + W)/tau, -beta I/tau], [I/tau', -I/tau']]. Oscillation
    needs the equilibrium to be unstable (largest real part > 0), or absent.
    """
    w = np.asarray(weights, dtype=float)
    u = np.asarray(effective_inputs, dtype=float)
    n = w.shape[0]
    eye = np.eye(n)
    y_star = np.linalg.solve((1.0 + adaptation_gain) * eye + w, u)
    result = {'all_active_equilibrium_exists': _entry('min_i y_i* > 0', float(y_star.min()),
                                                      0.0, '>')}
    jacobian = np.block([[-(eye + w) / tau, -adaptation_gain * eye / tau],
                         [eye / tau_adaptation, -eye / tau_adaptation]])
    growth = float(np.linalg.eigvals(jacobian).real.max())
    result['all_active_equilibrium_unstable'] = _entry('max Re(eigenvalue) > 0 [1/s]', growth,
                                                       0.0, '>')
    return result


def failed(conditions: Mapping[str, dict], keys: Iterable[str] | None = None) -> list[str]:
    """Keys of the conditions that do not hold (restricted to ``keys`` if given)."""
    selected = conditions if keys is None else [k for k in keys if k in conditions]
    return [k for k in selected if not conditions[k]['holds']]


def describe(key: str, entry: Mapping) -> str:
    """One-line description of a condition: inequality, values and margin."""
    return (f'eq. {key}: {entry["inequality"]} '
            f'{"holds" if entry["holds"] else "fails"}: value {entry["value"]:.6g}, '
            f'bound {entry["bound"]:.6g}, margin {entry["margin"]:+.6g}')


def warn_if_failed(conditions: Mapping[str, dict], keys: Iterable[str], subject: str,
                   note: str = '', stacklevel: int = 3) -> str | None:
    """Issue one :class:`OscillationConditionWarning` listing the failed ``keys``.

    Returns the message (None when everything holds), so callers can also report it.
    """
    bad = failed(conditions, keys)
    if not bad:
        return None
    message = f'{subject}: ' + '; '.join(describe(k, conditions[k]) for k in bad)
    if note:
        message += f'. {note}'
    warnings.warn(message, OscillationConditionWarning, stacklevel=stacklevel)
    return message
