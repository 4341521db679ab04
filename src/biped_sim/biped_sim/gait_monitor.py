"""Gait bookkeeping from the simulator's ground truth: stance, touchdowns, distance, speed.

Pure (no ROS). biped_sim_node publishes it as cpg_msgs/GaitStatus, and the in-process
harness computes its metrics from the same object, so both count steps the same way.
"""
from __future__ import annotations

from node_support.stance import STANCE_THRESHOLD_OFF_N, STANCE_THRESHOLD_ON_N, FeetStance

STANCE_NONE, STANCE_LEFT, STANCE_RIGHT, STANCE_DOUBLE = 0, 1, 2, 3

# A foot must have been unloaded this long for its next loading to count as a touchdown:
# shorter lifts are the foot bouncing on landing or rocking at push-off (measured: 2-10 ms on
# this robot), while a swing lasts about half a gait cycle (~0.2 s at 2.2 Hz).
MIN_AIRBORNE_S = 0.05


class GaitMonitor:
    """Counts touchdowns (a foot going from unloaded to loaded, by the stance rule of
    node_support.stance, after at least `min_airborne_s` in the air) and the trunk's travel.

    `distance` is the trunk's displacement along the walking direction (world +x) since
    `reset`, `speed` the mean forward speed distance / elapsed time. `touchdowns` lists
    (time_ns, foot) with foot 0 = left, 1 = right, in order.
    """

    def __init__(self, stance_threshold_on: float = STANCE_THRESHOLD_ON_N,
                 stance_threshold_off: float = STANCE_THRESHOLD_OFF_N,
                 min_airborne_s: float = MIN_AIRBORNE_S) -> None:
        if not 0.0 <= min_airborne_s <= 1.0:
            raise ValueError(f'min_airborne_s={min_airborne_s} out of range [0, 1] (s)')
        self._feet = FeetStance(stance_threshold_on, stance_threshold_off)
        self._min_airborne_ns = int(round(min_airborne_s * 1e9))
        self.reset(0.0, 0)

    def reset(self, trunk_x: float, time_ns: int, left_loaded: bool = True,
              right_loaded: bool = True) -> None:
        """Start counting from the trunk at `trunk_x` [m] at `time_ns`."""
        self._x0 = float(trunk_x)
        self._t0 = int(time_ns)
        self._feet.left.reset(left_loaded)
        self._feet.right.reset(right_loaded)
        # A foot unloaded at reset counts its first loading as a touchdown.
        self._liftoff_ns = [self._t0 - self._min_airborne_ns] * 2
        self.touchdowns: list[tuple[int, int]] = []
        self.distance = 0.0
        self.speed = 0.0
        self.fallen = False
        self.fall_reason = ''
        self.fall_time_ns: int | None = None

    @property
    def stance(self) -> int:
        """STANCE_NONE, STANCE_LEFT, STANCE_RIGHT or STANCE_DOUBLE."""
        left, right = self._feet.state
        return (STANCE_LEFT if left else 0) + (STANCE_RIGHT if right else 0)

    def update(self, time_ns: int, left_normal_force: float, right_normal_force: float,
               trunk_x: float, fallen: bool = False, fall_reason: str = '') -> None:
        """Account for one control period ending at `time_ns`."""
        for foot, detector, force in ((0, self._feet.left, left_normal_force),
                                      (1, self._feet.right, right_normal_force)):
            was_loaded = detector.in_stance
            loaded = detector.update(force)
            if was_loaded and not loaded:
                self._liftoff_ns[foot] = int(time_ns)
            elif loaded and not was_loaded \
                    and int(time_ns) - self._liftoff_ns[foot] >= self._min_airborne_ns:
                self.touchdowns.append((int(time_ns), foot))
        self.distance = float(trunk_x) - self._x0
        elapsed = (int(time_ns) - self._t0) * 1e-9
        self.speed = self.distance / elapsed if elapsed > 0 else 0.0
        if fallen and not self.fallen:
            self.fallen = True
            self.fall_reason = fall_reason
            self.fall_time_ns = int(time_ns)
