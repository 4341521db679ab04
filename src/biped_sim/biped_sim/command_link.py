"""The wire from a controller to the motors: commands act after a latency, held in between.

Pure (numpy only). On a robot the torque a controller computes from the state at time t
reaches the motors some milliseconds later and stays there until a newer one arrives
(zero-order hold). The in-process harness (gait_tools.harness) models its latency and jitter
with this class, and biped_sim_node delays commands in sync mode with the same class, so the
graph and the harness agree by construction.
"""
from __future__ import annotations

from collections import deque

import numpy as np


class CommandLink:
    """Commands on their way from the controller to the motors, held there (zero-order hold).

    ``send(t_ns, torques)`` is called once per control period with the command computed from
    the state at ``t_ns``; it acts from ``t_ns + latency (+ jitter)``, rounded up to the next
    physics step (the motors change torque only between physics steps), until a newer
    command acts. A command overtaken by a newer one (jitter can reorder them) never acts.
    Before the first command acts the motors give no torque. ``hold(t0_ns, t1_ns)`` yields
    (physics_steps, torques) segments covering [t0_ns, t1_ns). With no latency and no jitter a
    command acts for exactly the control period that follows its state: one segment.
    """

    def __init__(self, physics_step_ns: int, joint_count: int, latency_ns: int = 0,
                 jitter_ns: int = 0, seed: int = 0):
        for name, value in (('physics_step_ns', physics_step_ns), ('latency_ns', latency_ns),
                            ('jitter_ns', jitter_ns)):
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 0:
                raise ValueError(f'{name}={value!r} must be an integer >= 0')
        if physics_step_ns == 0:
            raise ValueError('physics_step_ns must be > 0')
        self.latency_ns = int(latency_ns)
        self.jitter_ns = int(jitter_ns)
        self.physics_step_ns = int(physics_step_ns)
        self._seed = seed
        self._joint_count = joint_count
        self.reset()

    def reset(self) -> None:
        """No command sent, none acting; the jitter sequence starts again."""
        self._rng = np.random.default_rng(self._seed)
        self._pending: deque[tuple[int, int, np.ndarray]] = deque()
        self._acting = np.zeros(self._joint_count)
        self._acting_index = -1
        self._sent = 0

    def send(self, t_ns: int, torques) -> None:
        """Queue the command answering the state at `t_ns`."""
        delay = self.latency_ns
        if self.jitter_ns:
            delay += int(self._rng.integers(0, self.jitter_ns + 1))
        step = self.physics_step_ns
        acts_ns = -(-(t_ns + delay) // step) * step       # ceil to the physics step
        self._pending.append((acts_ns, self._sent, np.array(torques, dtype=float)))
        self._sent += 1

    def _take(self, now_ns: int) -> None:
        kept = deque()
        for acts_ns, index, torques in self._pending:
            if acts_ns <= now_ns:
                if index > self._acting_index:
                    self._acting, self._acting_index = torques, index
            else:
                kept.append((acts_ns, index, torques))
        self._pending = kept

    def hold(self, t0_ns: int, t1_ns: int):
        """Yield (physics_steps, torques) from t0_ns to t1_ns (both on the physics grid)."""
        now = t0_ns
        while now < t1_ns:
            self._take(now)
            later = [acts for acts, index, _ in self._pending
                     if now < acts < t1_ns and index > self._acting_index]
            until = min(later) if later else t1_ns
            yield (until - now) // self.physics_step_ns, self._acting
            now = until
