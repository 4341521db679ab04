"""Gait bookkeeping from the simulator's ground truth: stance, touchdowns, distance, speed.

Pure (no ROS). biped_sim_node publishes it as cpg_msgs/GaitStatus, and the in-process
harness computes its metrics from the same object, so both count steps the same way.
"""
from __future__ import annotations

STANCE_NONE, STANCE_LEFT, STANCE_RIGHT, STANCE_DOUBLE = 0, 1, 2, 3

# A foot is loaded above TOUCHDOWN_FORCE_N and unloaded below LIFTOFF_FORCE_N (the robot
# weighs 27.5 N); the gap keeps contact chatter from counting as steps.
TOUCHDOWN_FORCE_N = 5.0
LIFTOFF_FORCE_N = 2.0
# A foot must have been unloaded this long for its next loading to count as a touchdown:
# shorter lifts are the foot bouncing on landing or rocking at push-off (measured: 2-10 ms on
# this robot), while a swing lasts about half a gait cycle (~0.2 s at 2.2 Hz).
MIN_AIRBORNE_S = 0.05


class GaitMonitor:
    """Counts touchdowns (a foot going from unloaded to loaded after at least
    `min_airborne_s` in the air) and the trunk's travel.

    `distance` is the trunk's displacement along the walking direction (world +x) since
    `reset`, `speed` the mean forward speed distance / elapsed time. `touchdowns` lists
    (time_ns, foot) with foot 0 = left, 1 = right, in order.
    """

    def __init__(self, touchdown_force_n: float = TOUCHDOWN_FORCE_N,
                 liftoff_force_n: float = LIFTOFF_FORCE_N,
                 min_airborne_s: float = MIN_AIRBORNE_S) -> None:
        if not 0.0 <= liftoff_force_n <= touchdown_force_n:
            raise ValueError(f'need 0 <= liftoff_force_n={liftoff_force_n} <= '
                             f'touchdown_force_n={touchdown_force_n} (N)')
        if not 0.0 <= min_airborne_s <= 1.0:
            raise ValueError(f'min_airborne_s={min_airborne_s} out of range [0, 1] (s)')
        self.touchdown_force_n = float(touchdown_force_n)
        self.liftoff_force_n = float(liftoff_force_n)
        self._min_airborne_ns = int(round(min_airborne_s * 1e9))
        self.reset(0.0, 0)

    def reset(self, trunk_x: float, time_ns: int, left_loaded: bool = True,
              right_loaded: bool = True) -> None:
        """Start counting from the trunk at `trunk_x` [m] at `time_ns`."""
        self._x0 = float(trunk_x)
        self._t0 = int(time_ns)
        self._loaded = [bool(left_loaded), bool(right_loaded)]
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
        return (STANCE_LEFT if self._loaded[0] else 0) + (STANCE_RIGHT if self._loaded[1] else 0)

    def update(self, time_ns: int, left_normal_force: float, right_normal_force: float,
               trunk_x: float, fallen: bool = False, fall_reason: str = '') -> None:
        """Account for one control period ending at `time_ns`."""
        for foot, force in ((0, left_normal_force), (1, right_normal_force)):
            if self._loaded[foot]:
                if force < self.liftoff_force_n:
                    self._loaded[foot] = False
                    self._liftoff_ns[foot] = int(time_ns)
            elif force > self.touchdown_force_n:
                self._loaded[foot] = True
                if int(time_ns) - self._liftoff_ns[foot] >= self._min_airborne_ns:
                    self.touchdowns.append((int(time_ns), foot))
        self.distance = float(trunk_x) - self._x0
        elapsed = (int(time_ns) - self._t0) * 1e-9
        self.speed = self.distance / elapsed if elapsed > 0 else 0.0
        if fallen and not self.fallen:
            self.fallen = True
            self.fall_reason = fall_reason
            self.fall_time_ns = int(time_ns)
