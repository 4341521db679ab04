"""The one stance rule: when a foot supports the body (pure Python, no ROS).

The thesis gates the CPG feedback of a leg by its support phase (section 5.5.2, eq. 5.8-5.9)
and runs the ankle posture law on the stance foot, without saying how stance is detected.
Here it is decided from the foot's normal contact force (the wrench's ``force.z``, N, positive
when the ground pushes the foot up) with hysteresis: a foot enters stance when the force rises
above ``stance_threshold_on`` and leaves it when the force falls below
``stance_threshold_off``; in between, and for a non-finite reading, the previous state holds,
so contact chatter at touch-down and lift-off does not toggle the stance leg every
millisecond. cpg_node, posture_controller_node, the in-process harness and the simulator's
gait monitor all decide stance with :class:`StanceDetector` and the same defaults, so they
agree on which leg is in support.
"""
from __future__ import annotations

import math

from node_support.spec import ParameterSpec

STANCE_THRESHOLD_ON_N = 5.0
"""Default force above which a foot enters stance [N] (the robot weighs 27.5 N: a foot
carrying a fifth of it is on the ground)."""
STANCE_THRESHOLD_OFF_N = 2.0
"""Default force below which a foot leaves stance [N]."""
STANCE_FORCE_RANGE_N = (0.0, 1000.0)
"""Allowed values of either threshold [N]."""

STANCE_SPECS = (
    ParameterSpec('stance_threshold_on', float, STANCE_THRESHOLD_ON_N, 'N',
                  'a foot enters stance when its normal force rises above this',
                  *STANCE_FORCE_RANGE_N, runtime=True),
    ParameterSpec('stance_threshold_off', float, STANCE_THRESHOLD_OFF_N, 'N',
                  'a foot leaves stance when its normal force falls below this '
                  '(must be <= stance_threshold_on)', *STANCE_FORCE_RANGE_N, runtime=True),
)
"""The two thresholds as parameters of the nodes that detect stance."""


def check_thresholds(on: float, off: float) -> tuple[float, float]:
    """(on, off) as floats, or ValueError naming the parameter and its allowed range."""
    on = float(on)
    off = float(off)
    low, high = STANCE_FORCE_RANGE_N
    if not (math.isfinite(on) and low <= on <= high):
        raise ValueError(f'stance_threshold_on={on} out of range [{low}, {high}] (N)')
    if not (math.isfinite(off) and low <= off <= on):
        raise ValueError(f'stance_threshold_off={off} out of range '
                         f'[{low}, stance_threshold_on={on}] (N)')
    return on, off


class StanceDetector:
    """The stance rule for one foot (module docstring): hysteresis between
    ``threshold_on_n`` and ``threshold_off_n`` on its normal force [N]."""

    def __init__(self, threshold_on_n: float = STANCE_THRESHOLD_ON_N,
                 threshold_off_n: float = STANCE_THRESHOLD_OFF_N,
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
        self._threshold_on, self._threshold_off = check_thresholds(threshold_on_n,
                                                                   threshold_off_n)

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


class FeetStance:
    """The stance rule for both feet: two :class:`StanceDetector` with the same thresholds."""

    def __init__(self, threshold_on_n: float = STANCE_THRESHOLD_ON_N,
                 threshold_off_n: float = STANCE_THRESHOLD_OFF_N,
                 in_stance: bool = False) -> None:
        self.left = StanceDetector(threshold_on_n, threshold_off_n, in_stance)
        self.right = StanceDetector(threshold_on_n, threshold_off_n, in_stance)

    @property
    def state(self) -> tuple[bool, bool]:
        """(left in stance, right in stance)."""
        return self.left.in_stance, self.right.in_stance

    @property
    def thresholds(self) -> tuple[float, float]:
        """(threshold_on_n, threshold_off_n) [N]."""
        return self.left.threshold_on_n, self.left.threshold_off_n

    def set_thresholds(self, threshold_on_n: float, threshold_off_n: float) -> None:
        """Change both feet's thresholds, keeping their state; ValueError if invalid (the
        left foot's check raises before anything changes)."""
        self.left.set_thresholds(threshold_on_n, threshold_off_n)
        self.right.set_thresholds(threshold_on_n, threshold_off_n)

    def reset(self, in_stance: bool = False) -> None:
        """Force both feet's state."""
        self.left.reset(in_stance)
        self.right.reset(in_stance)

    def update(self, left_force: float, right_force: float) -> tuple[bool, bool]:
        """Feed one normal-force reading per foot (N); returns (left, right) in stance."""
        return self.left.update(left_force), self.right.update(right_force)
