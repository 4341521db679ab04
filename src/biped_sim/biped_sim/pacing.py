"""Realtime mode's pacing: which control periods are due on the wall clock, and how many went
without a fresh command (pure Python: biped_sim_node feeds it the wall clock).

Control period k is due at wall time ``start + k * period``. A timer that fires late steps the
periods it missed back to back (each counts as *late*), except that more than
MAX_CATCH_UP periods behind (e.g. after the machine stalled) it skips to the newest one: a robot
cannot catch up on seconds of control either. A period is *stale* when no command arrived
between the publication of the state before it and the step: the robot acted on an older
command. The command latency (the time from a state's publication to the next command's
arrival, a lower bound for a command that answers an older state) is kept for the newest
LATENCY_SAMPLES commands.
"""
from __future__ import annotations

import collections
import dataclasses

import numpy as np

MAX_CATCH_UP = 100
"""Periods behind the wall clock beyond which the pacer skips instead of catching up."""
LATENCY_SAMPLES = 100_000
"""Command latencies kept (the newest), so a long run's memory stays bounded."""


@dataclasses.dataclass
class StepCounts:
    """Control periods stepped, those without a fresh command (stale) and those stepped
    behind the wall clock (late, catching up)."""

    periods: int = 0
    stale: int = 0
    late: int = 0

    def minus(self, other: StepCounts) -> StepCounts:
        return StepCounts(self.periods - other.periods, self.stale - other.stale,
                          self.late - other.late)


class RealtimePacer:
    """The wall-clock schedule of the control periods and its bookkeeping (module docstring).
    Times are seconds of one monotonic clock."""

    def __init__(self, period_s: float) -> None:
        self.period_s = float(period_s)
        self.steps_done = 0
        self._start = 0.0
        self.counts = StepCounts()
        self._at_report = StepCounts()
        self.latencies: collections.deque[float] = collections.deque(maxlen=LATENCY_SAMPLES)

    def start(self, now: float) -> None:
        """Schedule from `now` on, keeping the count of periods done (also to resume after a
        pause: the next period is due one period after `now`'s slot)."""
        self._start = now - self.steps_done * self.period_s

    def due(self, now: float) -> int:
        """How many periods to step at `now` (0 if none is due; at most MAX_CATCH_UP + 1
        behind, beyond that 1: the skipped ones are counted as done)."""
        due = int((now - self._start) / self.period_s)
        behind = due - self.steps_done
        if behind > MAX_CATCH_UP:
            self.steps_done = due - 1
            behind = 1
        return max(0, behind)

    def stepped(self, stale: bool, late: bool) -> None:
        """Account for one period stepped: `stale` without a fresh command, `late` behind
        the wall clock."""
        self.steps_done += 1
        counts = self.counts
        counts.periods += 1
        counts.stale += bool(stale)
        counts.late += bool(late)

    def command_latency(self, seconds: float) -> None:
        """Record the latency of one command [s]."""
        self.latencies.append(seconds)

    def report(self, total: bool = False) -> str:
        """The stale share since the last report (which this starts anew) or, with `total`,
        over the whole run with the command latency's p50 and p99."""
        if total:
            counts = self.counts
        else:
            counts = self.counts.minus(self._at_report)
            self._at_report = dataclasses.replace(self.counts)
        share = 100.0 * counts.stale / max(1, counts.periods)
        text = (f'{counts.stale} of {counts.periods} control periods ({share:.2f} %) stepped '
                f'without a fresh command ({counts.late} stepped late, catching up)')
        if total and self.latencies:
            p50, p99 = np.percentile(self.latencies, [50, 99]) * 1e3
            text += (f'; command latency (state published to command received) p50 '
                     f'{p50:.2f} ms, p99 {p99:.2f} ms over {len(self.latencies)} commands')
        return text
