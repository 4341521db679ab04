"""Walking speed: a preset's gait table, the speed command and its ramp (pure Python).

Beyond the thesis, which has one gait. A **gait table** is rows of forward speed [m/s] ->
values of CPG parameters, linearly interpolated between rows; speed 0 is standing (the first
row: output gains 0, so the targets are the output offsets, the standing pose, while the
oscillators run on). A preset carries it as ``gait_table.speed`` and one ``gait_table.<name>``
list per parameter it varies, any float parameter of the CPG model but the integration step
(:data:`TABLE_COLUMNS`); the preset's plain values hold for the parameters the table does not
name.

The **speed command** (:class:`SpeedCommand`) is what the table is read at, once per control
tick, in cpg_node and in the in-process harness alike (cpg_generator.tick): the commanded
speed comes from the ``speed`` parameter, the ``speed_schedule`` (sim-time seconds: speed,
each from its time on) or a live command (/cmd_vel), the latest of them; it is ramped at
``max_acceleration`` (never jumped; the ramp starts at the first commanded speed, so a run
starts walking from the home pose as a preset without a table does), and with a
``command_timeout`` a live command not renewed for that long means speed 0. Times are the
ticks' stamps (sim time), so a scheduled run is deterministic.
"""
from __future__ import annotations

import bisect
import math
from collections.abc import Mapping, Sequence
from typing import Any

from node_support.spec import ParameterSpec, check

from .params import PARAMETER_SPECS, parameter_names, validate_parameter

#: Prefix of the gait table's parameters: ``gait_table.speed``, ``gait_table.<cpg parameter>``.
TABLE_PREFIX = 'gait_table.'

#: Fastest speed a table may list, and so the largest command [m/s] (the robot's legs are 0.19 m
#: long: 1 m/s is a Froude number of 0.5, a run).
MAX_TABLE_SPEED_MPS = 1.0

#: CPG parameters a gait table may vary: every float parameter but the integration step.
TABLE_COLUMNS = tuple(name for name, spec in PARAMETER_SPECS.items()
                      if spec.type is float and name != 'integration_max_step')

#: The two columns the standing row must hold at 0 (the outputs' amplitude, eq. 5.6-5.7).
STAND_COLUMNS = ('output_gain_hip', 'output_gain_knee')

MAX_SCHEDULE_TIME_S = 1e6
"""The latest time a speed schedule may name [s of sim time]."""

COMMAND_SPECS = (
    ParameterSpec('speed', float, 0.0, 'm/s',
                  "commanded forward speed until a /cmd_vel or a speed_schedule entry says "
                  "otherwise; 0 = stand; at most the gait table's fastest row; presets with a "
                  'table set their nominal speed here', 0.0, MAX_TABLE_SPEED_MPS, runtime=True),
    ParameterSpec('speed_schedule', str, '', '',
                  "commanded speeds by sim time, 'T1:V1,T2:V2,...' [s:m/s], times increasing "
                  'from 0, each speed from its time on; empty: none (speed holds)'),
    ParameterSpec('max_acceleration', float, 0.2, 'm/s^2',
                  'the commanded speed is ramped at this rate, never jumped', 0.001, 10.0,
                  runtime=True),
    ParameterSpec('command_timeout', float, 0.0, 's',
                  'no /cmd_vel for this long (after one came) means speed 0; 0 = off', 0.0,
                  3600.0, runtime=True),
)
"""cpg_node's speed command parameters."""

TABLE_SPECS = (
    ParameterSpec(TABLE_PREFIX + 'speed', list, [], 'm/s',
                  'gait table: the speeds of its rows, increasing from 0 (standing); empty: '
                  'no table, the speed is not commanded', 0.0, MAX_TABLE_SPEED_MPS, item=float),
    *(ParameterSpec(TABLE_PREFIX + name, list, [], PARAMETER_SPECS[name].unit,
                    f'gait table: {name} at each row speed; empty: the plain {name} at every '
                    'speed', PARAMETER_SPECS[name].min, PARAMETER_SPECS[name].max, item=float)
      for name in TABLE_COLUMNS),
)
"""The gait table: its row speeds and one column per CPG parameter it may vary."""

SPEED_SPECS = COMMAND_SPECS + TABLE_SPECS
"""cpg_node's speed parameters and the gait table, one spec each (node_support.spec)."""

SPEED_SPEC_NAMES = tuple(spec.name for spec in SPEED_SPECS)
_SPECS = {spec.name: spec for spec in SPEED_SPECS}


class GaitTable:
    """Rows of speed [m/s] -> CPG parameter values, linear in between (module docstring)."""

    def __init__(self, speeds: Sequence[float], columns: Mapping[str, Sequence[float]]):
        """Validated: ValueError naming the parameter, the row and the problem."""
        speeds = [float(v) for v in speeds]
        if len(speeds) < 2:
            raise ValueError(f'{TABLE_PREFIX}speed={speeds}: a gait table needs at least two '
                             'rows, the first at 0 (standing)')
        if speeds[0] != 0.0:
            raise ValueError(f'{TABLE_PREFIX}speed[0]={speeds[0]:g}: the first row is '
                             'standing, at speed 0')
        for k in range(1, len(speeds)):
            if not speeds[k] > speeds[k - 1]:
                raise ValueError(f'{TABLE_PREFIX}speed[{k}]={speeds[k]:g} is not above '
                                 f'speed[{k - 1}]={speeds[k - 1]:g}: speeds must increase')
        if speeds[-1] > MAX_TABLE_SPEED_MPS:
            raise ValueError(f'{TABLE_PREFIX}speed[{len(speeds) - 1}]={speeds[-1]:g} out of '
                             f'range [0, {MAX_TABLE_SPEED_MPS:g}] (m/s)')
        table = {}
        for name, values in columns.items():
            if name not in TABLE_COLUMNS:
                raise ValueError(f'{TABLE_PREFIX}{name}: not a column a gait table may hold '
                                 f'(one of: {", ".join(TABLE_COLUMNS)})')
            values = list(values)
            if len(values) != len(speeds):
                raise ValueError(f'{TABLE_PREFIX}{name} has {len(values)} values for '
                                 f'{len(speeds)} rows ({TABLE_PREFIX}speed)')
            checked = []
            for row, value in enumerate(values):
                try:
                    checked.append(validate_parameter(name, value))
                except ValueError as exc:
                    raise ValueError(f'{TABLE_PREFIX}{name}[{row}] (speed {speeds[row]:g} '
                                     f'm/s): {exc}') from None
            table[name] = checked
        for name in STAND_COLUMNS:
            if name not in table or table[name][0] != 0.0:
                found = table[name][0] if name in table else 'no column'
                raise ValueError(f'{TABLE_PREFIX}{name}[0]={found}: the standing row (speed 0) '
                                 f'must set {" and ".join(STAND_COLUMNS)} to 0')
        self.speeds = tuple(speeds)
        self.columns = {name: tuple(values) for name, values in table.items()}

    @property
    def max_speed(self) -> float:
        """The fastest row [m/s]: commands are within [0, max_speed]."""
        return self.speeds[-1]

    def row(self, speed: float) -> dict[str, float]:
        """Every column's value at `speed` [m/s], linear between rows, clamped to the range."""
        speeds = self.speeds
        if speed <= 0.0:
            return {name: values[0] for name, values in self.columns.items()}
        if speed >= speeds[-1]:
            return {name: values[-1] for name, values in self.columns.items()}
        k = bisect.bisect_right(speeds, speed) - 1
        w = (speed - speeds[k]) / (speeds[k + 1] - speeds[k])
        return {name: values[k] + w * (values[k + 1] - values[k])
                for name, values in self.columns.items()}

    def to_values(self) -> dict[str, list[float]]:
        """The table as its flat parameters (``gait_table.speed`` first), for a params file."""
        values = {TABLE_PREFIX + 'speed': list(self.speeds)}
        values.update({TABLE_PREFIX + name: list(v) for name, v in self.columns.items()})
        return values


def split_speed_values(values: Mapping[str, Any]) -> tuple[dict[str, Any], dict[str, Any]]:
    """(the speed and gait-table parameters, the rest) of a cpg_node parameter dict."""
    speed = {k: v for k, v in values.items() if k in SPEED_SPEC_NAMES}
    return speed, {k: v for k, v in values.items() if k not in SPEED_SPEC_NAMES}


def table_from_values(values: Mapping[str, Any], model: str) -> GaitTable | None:
    """The gait table of a flat parameter dict (its ``gait_table.*`` keys), None if it has
    none; ValueError naming the parameter and the problem."""
    specs = {spec.name: spec for spec in SPEED_SPECS}
    given = {}
    for key, value in values.items():
        if not key.startswith(TABLE_PREFIX):
            continue
        if key not in specs:
            raise ValueError(f'{key}: not a gait table column (one of: speed, '
                             f'{", ".join(TABLE_COLUMNS)})')
        items = check(specs[key], value)
        if items:
            given[key[len(TABLE_PREFIX):]] = items
    if not given:
        return None
    speeds = given.pop('speed', None)
    if speeds is None:
        raise ValueError(f'{TABLE_PREFIX}speed is empty but {TABLE_PREFIX}'
                         f'{next(iter(given))} is set: a table needs its row speeds')
    foreign = [name for name in given if name not in parameter_names(model)]
    if foreign:
        raise ValueError(f'{TABLE_PREFIX}{foreign[0]}: not a parameter of the {model} CPG')
    return GaitTable(speeds, given)


def parse_schedule(text: str, what: str = 'speed_schedule') -> list[tuple[float, float]]:
    """'T1:V1,T2:V2,...' [s:m/s] as [(T1, V1), ...]; '' is no schedule ([]).

    ValueError naming the entry and the problem: not 'T:V', a value not a finite number, a
    time or speed below 0, the first time not 0, times not increasing, a time past
    MAX_SCHEDULE_TIME_S; the message starts with `what` (the parameter or the flag). Whether
    each speed is within a gait table's range is the SpeedCommand's check.
    """
    text = text.strip()
    if not text:
        return []
    entries = []
    for k, entry in enumerate(text.split(','), start=1):
        time_text, sep, speed_text = entry.partition(':')
        if not sep:
            raise ValueError(f"{what} entry {k} {entry.strip()!r} is not 'T:V' "
                             '(sim-time seconds : speed in m/s)')
        pair = []
        for label, field, unit in (('time', time_text, 's'), ('speed', speed_text, 'm/s')):
            try:
                value = float(field)
            except ValueError:
                raise ValueError(f'{what} entry {k} {entry.strip()!r}: {label} '
                                 f'{field.strip()!r} is not a number ({unit})') from None
            if not math.isfinite(value) or value < 0.0:
                raise ValueError(f'{what} entry {k} {entry.strip()!r}: {label} '
                                 f'{value:g} must be a finite number >= 0 ({unit})')
            pair.append(value)
        time_s, speed = pair
        if k == 1 and time_s != 0.0:
            raise ValueError(f'{what} entry 1 {entry.strip()!r}: the first time must '
                             'be 0 (s)')
        if entries and not time_s > entries[-1][0]:
            raise ValueError(f'{what} entry {k} {entry.strip()!r}: time {time_s:g} s '
                             f'is not after the previous {entries[-1][0]:g} s')
        if time_s > MAX_SCHEDULE_TIME_S:
            raise ValueError(f'{what} entry {k} {entry.strip()!r}: time {time_s:g} s '
                             f'out of range [0, {MAX_SCHEDULE_TIME_S:g}]')
        entries.append((time_s, speed))
    return entries


def check_speed(speed: float, table: GaitTable | None, what: str = 'speed') -> float:
    """`speed` if a command the table can follow, else ValueError naming it and the range."""
    if table is None:
        raise ValueError(f'{what} {speed:g} m/s: this preset has no gait table, so its speed '
                         'cannot be commanded')
    if not (math.isfinite(speed) and 0.0 <= speed <= table.max_speed):
        raise ValueError(f'{what} {speed:g} m/s out of range [0, {table.max_speed:g}] (m/s, '
                         'the gait table)')
    return float(speed)


class SpeedCommand:
    """The commanded speed, its ramp and the gait table row in force (module docstring).

    :meth:`update` once per tick, before the CPG steps (cpg_generator.tick.cpg_tick); a live
    command (cpg_node's /cmd_vel) through :meth:`command`, already checked with
    :meth:`clamp`.
    """

    def __init__(self, table: GaitTable, speed: float, speed_schedule: str = '',
                 max_acceleration: float = 0.2, command_timeout: float = 0.0):
        """ValueError naming a speed outside the table's range or a malformed schedule."""
        self.table = table
        self.speed = check_speed(speed, table)
        self.schedule = [(round(t * 1e9), check_speed(v, table, f'speed_schedule entry {k}: '
                                                                'speed'))
                         for k, (t, v) in enumerate(parse_schedule(speed_schedule), start=1)]
        self.max_acceleration = check(_SPECS['max_acceleration'], max_acceleration)
        self.command_timeout = check(_SPECS['command_timeout'], command_timeout)
        self.reset()

    def reset(self) -> None:
        """Back to the start of a run: the first commanded speed, ramped to already."""
        self.commanded = self.schedule[0][1] if self.schedule else self.speed
        self.ramped = self.commanded
        self._next_entry = 1
        self._last_command_ns = None
        self._applied = None
        self.timed_out = False

    def clamp(self, speed: float) -> float:
        """A live command within the table's range [0, max_speed] (finite input)."""
        return min(max(speed, 0.0), self.table.max_speed)

    def command(self, speed: float, t_ns: int) -> None:
        """A live command (already clamped) that arrived at sim time `t_ns`."""
        self.commanded = speed
        self._last_command_ns = t_ns
        self.timed_out = False

    def set_speed(self, speed: float) -> None:
        """The `speed` parameter changed on a running node: it is the command from now on."""
        self.speed = self.commanded = check_speed(speed, self.table)

    def update(self, t_ns: int, dt: float, cpg) -> None:
        """The command at sim time `t_ns`, ramped over `dt` [s]; the table's row at the ramped
        speed set on `cpg` when it moved."""
        schedule = self.schedule
        while self._next_entry < len(schedule) and schedule[self._next_entry][0] <= t_ns:
            self.commanded = schedule[self._next_entry][1]
            self._next_entry += 1
        if (self.command_timeout and self._last_command_ns is not None and not self.timed_out
                and t_ns - self._last_command_ns > self.command_timeout * 1e9):
            self.commanded = 0.0
            self.timed_out = True
        step = self.max_acceleration * dt
        error = self.commanded - self.ramped
        self.ramped = self.commanded if abs(error) <= step else \
            self.ramped + math.copysign(step, error)
        if self.ramped != self._applied:
            cpg.set_gait_values(self.table.row(self.ramped))
            self._applied = self.ramped


def speed_command_from_values(values: Mapping[str, Any], model: str) -> SpeedCommand | None:
    """The SpeedCommand a cpg_node parameter dict asks for, None without a gait table.

    ValueError names the parameter and the problem (a speed or schedule given to a preset
    without a table included)."""
    table = table_from_values(values, model)
    settings = {name: check(_SPECS[name], values.get(name, _SPECS[name].default))
                for name in ('speed', 'speed_schedule', 'max_acceleration', 'command_timeout')}
    if table is None:
        if settings['speed_schedule']:
            raise ValueError(f"speed_schedule={settings['speed_schedule']!r}: this preset has "
                             'no gait table, so its speed cannot be commanded')
        return None
    return SpeedCommand(table, **settings)


def nominal_values(values: Mapping[str, Any]) -> dict[str, Any]:
    """A cpg_node parameter dict's gait at its `speed` without the table: the table's row at
    `speed` as plain values, no ``gait_table.*`` and no schedule. For tools that change CPG
    values of a preset (a sweep, a search from a base): they change that one gait. A plain
    value set beside a column of the table (a tool's edit; a preset holds each value once,
    gait_tools.harness refuses both) is kept."""
    model = values.get('model', PARAMETER_SPECS['model'].default)
    table = table_from_values(values, model)
    plain = {k: v for k, v in values.items()
             if not k.startswith(TABLE_PREFIX) and k != 'speed_schedule'}
    if table is not None:
        plain = {**table.row(check(_SPECS['speed'], values.get('speed', 0.0))), **plain}
    return plain


def nominal_cpg_values(values: Mapping[str, Any]) -> dict[str, Any]:
    """The CPG parameters alone of a cpg_node section at its nominal speed: nominal_values
    without the speed parameters (what create_cpg takes)."""
    return split_speed_values(nominal_values(values))[1]
