"""Gait metrics, one definition for the in-process harness (gait_eval) and the bag report.

Pure (numpy only). Inputs are plain time series, so the same functions work on a run in
memory and on a recorded bag:

- touchdowns: (time_s, foot) with foot 0 = left, 1 = right, as counted by
  biped_sim.gait_monitor.GaitMonitor;
- trunk x positions over time (ground truth);
- the left hip target of the CPG over time (for its frequency).
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

# Strides before this many touchdowns belong to the start-up transient (thesis 5.7: "after
# three steps the CPG is fully entrained").
SETTLE_STEPS = 3
MIN_STRIDES_FOR_CV = 5


def stride_periods(touchdowns: Sequence[tuple[float, int]], skip_steps: int = SETTLE_STEPS
                   ) -> list[float]:
    """Stride periods [s]: time between successive touchdowns of the same foot.

    Only strides that start at or after touchdown number `skip_steps` (0-based) count.
    """
    periods = []
    last = {}
    for index, (time_s, foot) in enumerate(touchdowns):
        if foot in last and last[foot][0] >= skip_steps:
            periods.append(time_s - last[foot][1])
        last[foot] = (index, time_s)
    return periods


def stride_cv(touchdowns: Sequence[tuple[float, int]]) -> float | None:
    """Coefficient of variation of the stride period after the first three steps.

    None if fewer than five such strides (too few to call a limit cycle steady).
    """
    periods = stride_periods(touchdowns)
    if len(periods) < MIN_STRIDES_FOR_CV:
        return None
    mean = float(np.mean(periods))
    return float(np.std(periods) / mean) if mean > 0 else None


def step_frequency(touchdowns: Sequence[tuple[float, int]]) -> float:
    """Steps per second after the start-up steps: touchdowns / time between them [Hz]."""
    times = [t for t, _ in touchdowns][SETTLE_STEPS:]
    if len(times) < 2 or times[-1] <= times[0]:
        return 0.0
    return (len(times) - 1) / (times[-1] - times[0])


def oscillation_frequency(times: np.ndarray, signal: np.ndarray,
                          min_amplitude: float = 0.01) -> float:
    """Frequency [Hz] of a signal from its up-crossings of its mid-range.

    The mid-range and amplitude come from the 2nd and 98th percentiles. A crossing counts
    when the signal rises from below mid - amplitude/4 to above mid + amplitude/4, so noise
    on a settled signal is not an oscillation. The frequency is (crossings - 1) / (time from
    the first to the last). 0.0 for fewer than two crossings or an amplitude below
    `min_amplitude` (in the signal's unit; rad for joint targets).
    """
    times = np.asarray(times, dtype=float)
    signal = np.asarray(signal, dtype=float)
    if signal.size < 3:
        return 0.0
    low, high = np.percentile(signal, [2.0, 98.0])
    amplitude = 0.5 * (high - low)
    if amplitude < min_amplitude:
        return 0.0
    centre, band = 0.5 * (high + low), 0.25 * amplitude
    below = signal < centre - band
    above = signal > centre + band
    crossings = []
    armed = False
    for index in np.flatnonzero(below | above):
        if below[index]:
            armed = True
        elif armed:
            crossings.append(times[index])
            armed = False
    if len(crossings) < 2:
        return 0.0
    return float((len(crossings) - 1) / (crossings[-1] - crossings[0]))


def mean_speed(times: np.ndarray, trunk_x: np.ndarray) -> float:
    """Mean forward speed [m/s] over a window: x displacement / elapsed time."""
    if len(times) < 2 or times[-1] <= times[0]:
        return 0.0
    return float((trunk_x[-1] - trunk_x[0]) / (times[-1] - times[0]))


def segment_metrics(times: np.ndarray, trunk_x: np.ndarray, hip_target: np.ndarray,
                    boundaries: Sequence[tuple[str, float, float]]) -> list[dict]:
    """Per terrain segment (name, x_start, x_end): CPG frequency and mean speed.

    A sample belongs to the segment its trunk x lies in. A segment the robot never reached
    gets null figures.
    """
    out = []
    for name, x_start, x_end in boundaries:
        inside = (trunk_x >= x_start) & (trunk_x < x_end)
        if inside.sum() < 3:
            out.append({'name': name, 'cpg_frequency_hz': None, 'mean_speed_mps': None,
                        'duration_s': 0.0})
            continue
        t, x, h = times[inside], trunk_x[inside], hip_target[inside]
        out.append({'name': name,
                    'cpg_frequency_hz': oscillation_frequency(t, h),
                    'mean_speed_mps': mean_speed(t, x),
                    'duration_s': float(t[-1] - t[0])})
    return out


def command_segments(times: np.ndarray, trunk_x: np.ndarray, commanded: np.ndarray,
                     fall_time_s: float | None) -> list[dict] | None:
    """One entry per commanded speed in force [m/s], from the per-tick command `commanded`
    (a new segment where it changes; a speed schedule's entries up to the end of the run or the
    fall), each ``{start_s, end_s, commanded_mps, mean_speed_mps, fell}``: the forward speed of
    the trunk over the segment's second half (None if the robot fell in it), and whether the
    fall came in it. None when nothing was commanded (no gait table: every value NaN)."""
    times = np.asarray(times, dtype=float)
    commanded = np.asarray(commanded, dtype=float)
    if commanded.size == 0 or np.isnan(commanded).all():
        return None
    starts = [0] + [k for k in range(1, commanded.size) if commanded[k] != commanded[k - 1]]
    ends = starts[1:] + [commanded.size - 1]
    result = []
    for first, last in zip(starts, ends):
        start_s, end_s = float(times[first]), float(times[last])
        fell = fall_time_s is not None and last == commanded.size - 1
        middle = 0.5 * (start_s + end_s)
        speed = None
        if not fell and end_s > start_s:
            speed = float((trunk_x[last] - np.interp(middle, times, trunk_x))
                          / (end_s - middle))
        result.append({'start_s': start_s, 'end_s': end_s,
                       'commanded_mps': float(commanded[first]), 'mean_speed_mps': speed,
                       'fell': bool(fell)})
    return result


def summary(*, fell: bool, fall_time_s: float | None, sim_time_s: float, distance_m: float,
            touchdowns: Sequence[tuple[float, int]], times: np.ndarray, hip_target: np.ndarray,
            segments: list[dict] | None, wall_time_s: float | None,
            command_segments: list[dict] | None = None) -> dict:
    """The gait_eval / gait_report summary: the documented keys, in the documented order."""
    return {
        'fell': bool(fell),
        'fall_time_s': fall_time_s,
        'sim_time_s': sim_time_s,
        'distance_m': distance_m,
        'mean_speed_mps': distance_m / sim_time_s if sim_time_s > 0 else 0.0,
        'steps': len(touchdowns),
        'step_frequency_hz': step_frequency(touchdowns),
        'cpg_frequency_hz': oscillation_frequency(times, hip_target),
        'stride_cv': stride_cv(touchdowns),
        'segments': segments,
        'command_segments': command_segments,
        'wall_time_s': wall_time_s,
        'real_time_factor': (sim_time_s / wall_time_s) if wall_time_s else None,
    }


def summary_rows(r: Mapping) -> list[tuple[str, str]]:
    """A summary (see `summary`) as (label, value with its unit) rows, each number rounded to
    what it means: the one readable form that gait_eval prints and gait_report tabulates."""
    def fmt(value, unit='', digits=3):
        return 'n/a' if value is None else f'{value:.{digits}f}{unit}'
    rows = [
        ('fell', f"yes, at {fmt(r['fall_time_s'], ' s', 2)}" if r['fell'] else 'no'),
        ('sim time', fmt(r['sim_time_s'], ' s', 2)),
        ('distance', fmt(r['distance_m'], ' m')),
        ('mean speed', fmt(r['mean_speed_mps'], ' m/s')),
        ('steps', f"{r['steps']} ({fmt(r['step_frequency_hz'], ' Hz', 2)})"),
        ('CPG frequency', fmt(r['cpg_frequency_hz'], ' Hz', 2)),
        ('stride CV', fmt(r['stride_cv'])),
    ]
    for seg in r['segments'] or []:
        rows.append((f"  {seg['name']}", f"CPG {fmt(seg['cpg_frequency_hz'], ' Hz', 2)}, "
                                         f"speed {fmt(seg['mean_speed_mps'], ' m/s')}"))
    for seg in r.get('command_segments') or []:
        rows.append((f"  {seg['start_s']:g}-{seg['end_s']:g} s",
                     f"commanded {fmt(seg['commanded_mps'], ' m/s')}, second half "
                     f"{fmt(seg['mean_speed_mps'], ' m/s')}" + (', fell' if seg['fell'] else '')))
    if r['wall_time_s'] is not None:
        rows.append(('wall time', f"{fmt(r['wall_time_s'], ' s', 2)} (real-time factor "
                                  f"{fmt(r['real_time_factor'], '', 1)})"))
    return rows


#: The numbers comparison_rows sets side by side: (label, key, unit, digits).
COMPARED = (('sim time', 'sim_time_s', ' s', 2), ('distance', 'distance_m', ' m', 3),
            ('mean speed', 'mean_speed_mps', ' m/s', 3), ('steps', 'steps', '', 0),
            ('step frequency', 'step_frequency_hz', ' Hz', 2),
            ('CPG frequency', 'cpg_frequency_hz', ' Hz', 2), ('stride CV', 'stride_cv', '', 3),
            ('real-time factor', 'real_time_factor', '', 1))


def comparison_rows(a: Mapping, b: Mapping) -> list[tuple[str, str, str, str]]:
    """Two summaries side by side as (label, A, B, B - A) rows, rounded as summary_rows
    rounds them; the difference is 'n/a' where either lacks the number."""
    def fmt(value, unit, digits):
        return 'n/a' if value is None else f'{value:.{digits}f}{unit}'

    def fell(r):
        return f"yes, at {fmt(r['fall_time_s'], ' s', 2)}" if r['fell'] else 'no'
    rows = [('fell', fell(a), fell(b), '')]
    for label, key, unit, digits in COMPARED:
        x, y = a.get(key), b.get(key)
        difference = 'n/a' if x is None or y is None else f'{y - x:+.{digits}f}{unit}'
        rows.append((label, fmt(x, unit, digits), fmt(y, unit, digits), difference))
    segments_b = {seg['name']: seg for seg in b.get('segments') or []}
    for seg in a.get('segments') or []:
        other = segments_b.get(seg['name'])
        if other is None:
            continue
        for label, key, unit, digits in (('CPG', 'cpg_frequency_hz', ' Hz', 2),
                                         ('speed', 'mean_speed_mps', ' m/s', 3)):
            x, y = seg[key], other[key]
            difference = 'n/a' if x is None or y is None else f'{y - x:+.{digits}f}{unit}'
            rows.append((f"  {seg['name']}: {label}", fmt(x, unit, digits),
                         fmt(y, unit, digits), difference))
    return rows
