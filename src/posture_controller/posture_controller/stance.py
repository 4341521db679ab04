"""Stance (support-phase) detection from the foot's normal contact force."""

from __future__ import annotations

import math


class StanceDetector:
    """Two-threshold (hysteresis) contact switch on a foot's normal force.

    The foot enters stance when the normal force rises above ``threshold_on_n`` and leaves
    it when the force falls below ``threshold_off_n`` (<= ``threshold_on_n``); in between
    the previous state is kept, so contact chatter at touch-down and lift-off does not
    toggle the stance leg every millisecond. The force is in newtons, positive when the
    ground pushes the foot up. A non-finite reading keeps the previous state.
    """

    def __init__(self, threshold_on_n: float, threshold_off_n: float,
                 in_stance: bool = False) -> None:
        """Create a detector; it starts in swing unless ``in_stance`` is True."""
        self.set_thresholds(threshold_on_n, threshold_off_n)
        self._in_stance = bool(in_stance)

    @property
    def threshold_on_n(self) -> float:
        """Normal force (N) above which the foot enters stance."""
        return self._threshold_on

    @property
    def threshold_off_n(self) -> float:
        """Normal force (N) below which the foot leaves stance."""
        return self._threshold_off

    @property
    def in_stance(self) -> bool:
        """Current state: True while the foot is in stance (support phase)."""
        return self._in_stance

    def set_thresholds(self, threshold_on_n: float, threshold_off_n: float) -> None:
        """Change both thresholds, keeping the current state; ValueError if invalid."""
        on = float(threshold_on_n)
        off = float(threshold_off_n)
        if not (math.isfinite(on) and on >= 0.0):
            raise ValueError(f'threshold_on_n={on} out of range [0, inf) (N)')
        if not (math.isfinite(off) and 0.0 <= off <= on):
            raise ValueError(
                f'threshold_off_n={off} out of range [0, threshold_on_n={on}] (N)')
        self._threshold_on = on
        self._threshold_off = off

    def reset(self, in_stance: bool = False) -> None:
        """Force the state (e.g. when the simulation is reset)."""
        self._in_stance = bool(in_stance)

    def update(self, normal_force: float) -> bool:
        """Feed one normal-force reading (N) and return the stance state."""
        # A dropped or corrupt reading says nothing about contact: hold the state.
        if not math.isfinite(normal_force):
            return self._in_stance
        if self._in_stance:
            if normal_force < self._threshold_off:
                self._in_stance = False
        elif normal_force > self._threshold_on:
            self._in_stance = True
        return self._in_stance
