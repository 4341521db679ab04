"""Matsuoka neural oscillators of thesis chapter 4 (section 4.1): the models oscillator_lab
runs and the chapter's figures come from. The walking CPG of section 5.3 is in
:mod:`.matsuoka`, with the sign convention both follow (weights positive for inhibition,
entering with a minus sign).

- :class:`MatsuokaNetwork`: N neurons, any weight matrix (eq. 4.7-4.9, with tau and theta).
- :class:`MatsuokaNeuron`: one neuron under a step stimulus (eq. 4.3-4.5, Fig. 4.1-4.2).
- :func:`two_neuron_oscillator` (eq. 4.17-4.19, Fig. 4.3-4.5) and
  :func:`four_neuron_network` (Fig. 4.6 a and b).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from .conditions import (
    network_conditions,
    single_neuron_conditions,
    two_neuron_conditions,
    warn_if_failed,
)
from .integration import Rk4
from .matsuoka import INITIAL_ASYMMETRY, CpgDivergedError
from .params import ADAPTATION_FROM_MEMBRANE, ADAPTATION_FROM_OUTPUT


class MatsuokaNetwork:
    """Mutually inhibiting network of N Matsuoka neurons (eq. 4.7-4.9, with tau and theta).

    ``weights[i][j]`` >= 0 is the inhibition of neuron i by neuron j (negative values act as
    excitation), ``tonic_inputs[i]`` the constant input u_i. ``adaptation_source`` is
    'output' (v driven by y, eq. 4.8) or 'membrane' (v driven by x, the eq. 5.2 variant).
    Integrated by RK4 in substeps of at most ``max_step`` (default 2 % of the smaller time
    constant).

    The oscillation conditions are evaluated at construction into :attr:`conditions`
    (see :mod:`cpg_generator.conditions`); for two or more neurons a failed eq. 4.20-4.23
    issues an :class:`~cpg_generator.conditions.OscillationConditionWarning` (its text is
    kept in :attr:`warning_message`).
    """

    def __init__(self, weights, tonic_inputs, tau: float = 1.0, tau_adaptation: float = 10.0,
                 adaptation_gain: float = 5.0, threshold: float = 0.0,
                 adaptation_source: str = ADAPTATION_FROM_OUTPUT,
                 initial_membrane: Sequence[float] | None = None,
                 max_step: float | None = None, warn: bool = True, name: str = 'network'):
        w = np.array(weights, dtype=float)
        n = w.shape[0]
        u = np.array(tonic_inputs, dtype=float).reshape(-1)
        if w.shape != (n, n) or u.shape != (n,):
            raise ValueError(f'weights must be square and match tonic_inputs; got {w.shape} '
                             f'and {u.shape}')
        for label, value in (('tau', tau), ('tau_adaptation', tau_adaptation)):
            if not (math.isfinite(value) and value > 0.0):
                raise ValueError(f'{label}={value} must be > 0 (s)')
        if not (math.isfinite(adaptation_gain) and adaptation_gain >= 0.0):
            raise ValueError(f'adaptation_gain={adaptation_gain} must be >= 0')
        if adaptation_source not in (ADAPTATION_FROM_OUTPUT, ADAPTATION_FROM_MEMBRANE):
            raise ValueError(f'adaptation_source={adaptation_source!r} not one of '
                             f"('{ADAPTATION_FROM_OUTPUT}', '{ADAPTATION_FROM_MEMBRANE}')")
        if not (np.all(np.isfinite(w)) and np.all(np.isfinite(u)) and math.isfinite(threshold)):
            raise ValueError('weights, tonic_inputs and threshold must be finite')
        self.size = n
        self.weights = w
        self.tonic_inputs = u
        self.tau = float(tau)
        self.tau_adaptation = float(tau_adaptation)
        self.adaptation_gain = float(adaptation_gain)
        self.threshold = float(threshold)
        self.adaptation_source = adaptation_source
        self.name = name
        self._initial_membrane = (np.zeros(n) if initial_membrane is None
                                  else np.array(initial_membrane, dtype=float).reshape(n))
        self._state = np.zeros(2 * n)
        self._y = np.zeros(n)
        self._inhibition = np.zeros(n)
        step = 0.02 * min(self.tau, self.tau_adaptation) if max_step is None else max_step
        self._rk4 = Rk4(self._derivative, 2 * n, step)
        self.time = 0.0
        self.conditions = self._evaluate_conditions()
        self.warning_message = self._warn() if warn else None
        self.reset()

    def _evaluate_conditions(self) -> dict:
        if self.size == 1:
            return single_neuron_conditions(self.tau, self.tau_adaptation,
                                            self.adaptation_gain)
        if self.size == 2:
            u1, u2 = self.tonic_inputs
            result = two_neuron_conditions(self.tau, self.tau_adaptation,
                                           self.adaptation_gain, u1, u2, self.weights[0, 1],
                                           self.weights[1, 0], self.threshold)
            result.update(network_conditions(self.tau, self.tau_adaptation,
                                             self.adaptation_gain, self.tonic_inputs,
                                             self.weights, self.threshold))
            # the generic 4.22/4.23 entries repeat 4.20/4.21 for two neurons
            for key in ('4.22[1]', '4.22[2]', '4.23[1,2]'):
                result.pop(key, None)
            return result
        return network_conditions(self.tau, self.tau_adaptation, self.adaptation_gain,
                                  self.tonic_inputs, self.weights, self.threshold)

    def _warn(self) -> str | None:
        if self.size == 1 or self.adaptation_source != ADAPTATION_FROM_OUTPUT:
            return None
        if self.size == 2:
            return warn_if_failed(self.conditions, ('4.20a', '4.20b', '4.21'),
                                  f'{self.name}: two-neuron oscillator cannot sustain an '
                                  'oscillation', stacklevel=4)
        keys = [k for k in self.conditions if k.startswith(('4.22', '4.23'))]
        if self.conditions['all_active_equilibrium_exists']['holds']:
            keys.append('all_active_equilibrium_unstable')
        return warn_if_failed(self.conditions, keys,
                              f'{self.name}: condition for sustained oscillation fails',
                              'eq. 4.22-4.23 are sufficient conditions, so oscillation is '
                              'not guaranteed (nor excluded)', stacklevel=4)

    def _derivative(self, state: np.ndarray, out: np.ndarray) -> None:
        n = self.size
        x = state[:n]
        v = state[n:]
        y = self._y
        np.subtract(x, self.threshold, out=y)
        np.maximum(y, 0.0, out=y)
        np.dot(self.weights, y, out=self._inhibition)
        dx = out[:n]
        np.subtract(self.tonic_inputs, x, out=dx)
        dx -= self._inhibition
        dv = out[n:]
        np.multiply(v, self.adaptation_gain, out=dv)
        dx -= dv
        dx /= self.tau
        np.subtract(y if self.adaptation_source == ADAPTATION_FROM_OUTPUT else x, v, out=dv)
        dv /= self.tau_adaptation

    def reset(self) -> None:
        """Back to the initial membrane potentials, zero adaptation, time 0."""
        self._state[:self.size] = self._initial_membrane
        self._state[self.size:] = 0.0
        self.time = 0.0
        self._refresh_output()

    def _refresh_output(self) -> None:
        np.subtract(self._state[:self.size], self.threshold, out=self._y)
        np.maximum(self._y, 0.0, out=self._y)

    @property
    def membrane(self) -> np.ndarray:
        """Membrane potentials x (copy)."""
        return self._state[:self.size].copy()

    @property
    def adaptation(self) -> np.ndarray:
        """Self-adaptation states v (copy)."""
        return self._state[self.size:].copy()

    @property
    def output(self) -> np.ndarray:
        """Firing rates y = max(0, x - theta) (copy)."""
        return self._y.copy()

    def step(self, dt: float) -> np.ndarray:
        """Advance by ``dt`` seconds; return the outputs y (a copy)."""
        self._rk4.advance(self._state, float(dt))
        self.time += dt
        self._refresh_output()
        if not np.all(np.isfinite(self._state)):
            raise CpgDivergedError(f'{self.name}: state not finite at t={self.time:.6g} s')
        return self._y.copy()

    def simulate(self, duration: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """Run from the current state; return times (n+1,) and outputs y (n+1, N), t=0 first."""
        steps = _step_count(duration, dt)
        times = self.time + dt * np.arange(steps + 1)
        outputs = np.empty((steps + 1, self.size))
        outputs[0] = self._y
        for k in range(1, steps + 1):
            self._rk4.advance(self._state, dt)
            self._refresh_output()
            outputs[k] = self._y
        self.time = float(times[-1])
        if not np.all(np.isfinite(self._state)):
            raise CpgDivergedError(f'{self.name}: state not finite after {duration} s')
        return times, outputs


def _step_count(duration: float, dt: float) -> int:
    if not (math.isfinite(dt) and dt > 0.0):
        raise ValueError(f'dt={dt} must be > 0 (s)')
    if not (math.isfinite(duration) and duration > 0.0):
        raise ValueError(f'duration={duration} must be > 0 (s)')
    return int(round(duration / dt))


class MatsuokaNeuron(MatsuokaNetwork):
    """One Matsuoka neuron with threshold and self-adaptation (eq. 4.3-4.5).

    ``stimulus`` is the weighted input sum_j w_j s_j (a step of that height in Fig. 4.1-4.2).
    :attr:`conditions` holds eq. 4.6 (non-oscillating step response).
    """

    def __init__(self, tau: float = 1.0, tau_adaptation: float = 10.0,
                 adaptation_gain: float = 2.0, threshold: float = 0.0, stimulus: float = 1.0,
                 max_step: float | None = None):
        super().__init__([[0.0]], [stimulus], tau, tau_adaptation, adaptation_gain, threshold,
                         max_step=max_step, name='neuron')

    @property
    def stimulus(self) -> float:
        """Current input sum_j w_j s_j."""
        return float(self.tonic_inputs[0])

    @stimulus.setter
    def stimulus(self, value: float) -> None:
        if not math.isfinite(value):
            raise ValueError(f'stimulus={value} must be finite')
        self.tonic_inputs[0] = value

    def step_response(self, duration: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """Response from rest (x = v = 0) to the current stimulus: times and y (1-D)."""
        self.reset()
        times, outputs = self.simulate(duration, dt)
        return times, outputs[:, 0]


def two_neuron_oscillator(tau: float = 1.0, tau_adaptation: float = 10.0,
                          adaptation_gain: float = 5.0, tonic_input: float = 1.0,
                          inhibition: float = 2.0, threshold: float = 0.0,
                          initial_asymmetry: float = INITIAL_ASYMMETRY,
                          adaptation_source: str = ADAPTATION_FROM_OUTPUT,
                          warn: bool = True) -> MatsuokaNetwork:
    """Two mutually inhibiting neurons (eq. 4.17-4.19, Fig. 4.3), u1 = u2, w12 = w21.

    Defaults are Fig. 4.4: tau = 1, tau' = 10, beta = 5, u = 1, w = 2. Neuron 1 starts
    with x = ``initial_asymmetry``, neuron 2 at rest. The oscillator output is y1 - y2.
    """
    weights = [[0.0, inhibition], [inhibition, 0.0]]
    return MatsuokaNetwork(weights, [tonic_input, tonic_input], tau, tau_adaptation,
                           adaptation_gain, threshold, adaptation_source,
                           initial_membrane=[initial_asymmetry, 0.0], warn=warn,
                           name='two-neuron oscillator')


def four_neuron_weights(kind: str, inhibition: float) -> np.ndarray:
    """Weight matrix of the four-neuron networks of Fig. 4.6.

    Neuron order: extensor 1, flexor 1, extensor 2, flexor 2 (two oscillators).

    - ``'a'`` bilaterally symmetric: each neuron is inhibited by its partner in the same
      oscillator and by the neuron of the same type in the other oscillator. Extensor 1 and
      flexor 2 are not connected, nor flexor 1 and extensor 2: these are the two SUBs
      {N1, N3}, {N2, N4} of section 4.1.4 (the thesis numbers the neurons round the ring).
    - ``'b'`` completely symmetric: every neuron inhibits every other one (no SUB exists).
    """
    w = float(inhibition)
    if kind == 'a':
        return np.array([[0.0, w, w, 0.0],
                         [w, 0.0, 0.0, w],
                         [w, 0.0, 0.0, w],
                         [0.0, w, w, 0.0]])
    if kind == 'b':
        return w * (np.ones((4, 4)) - np.eye(4))
    raise ValueError(f"kind={kind!r} not one of ('a', 'b')")


def four_neuron_network(kind: str, tau: float = 1.0, tau_adaptation: float = 10.0,
                        adaptation_gain: float = 5.0, tonic_input: float = 1.0,
                        inhibition: float = 2.0, threshold: float = 0.0,
                        initial_asymmetry: float = INITIAL_ASYMMETRY,
                        warn: bool = True) -> MatsuokaNetwork:
    """Four-neuron network of Fig. 4.6 (``kind`` 'a' or 'b'), equal weights and inputs.

    The four neurons start from distinct membrane potentials (``initial_asymmetry`` times
    1, 0, 0.3, 0.6), so no two neurons are held in step by a symmetric start.
    """
    return MatsuokaNetwork(four_neuron_weights(kind, inhibition), [tonic_input] * 4, tau,
                           tau_adaptation, adaptation_gain, threshold,
                           initial_membrane=[initial_asymmetry * c for c in (1.0, 0.0, 0.3, 0.6)],
                           warn=warn, name=f'four-neuron network {kind}')
