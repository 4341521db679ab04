"""cpg_generator.speed: the gait table's schema, the schedule, the ramp and the timeout."""
import math

import numpy as np
import pytest

from cpg_generator.factory import create_cpg
from cpg_generator.speed import (GaitTable, SpeedCommand, nominal_values, parse_schedule,
                                 speed_command_from_values, table_from_values)

ROWS = {'output_gain_hip': [0.0, 0.5, 1.0], 'output_gain_knee': [0.0, 0.3, 0.6],
        'tau_membrane': [0.06, 0.06, 0.04]}
TABLE = GaitTable([0.0, 0.1, 0.2], ROWS)


def test_rows_are_interpolated_linearly_and_clamped_to_the_range():
    assert TABLE.row(0.1) == {'output_gain_hip': 0.5, 'output_gain_knee': 0.3,
                              'tau_membrane': 0.06}
    assert TABLE.row(0.15)['tau_membrane'] == pytest.approx(0.05)
    assert TABLE.row(0.05)['output_gain_hip'] == pytest.approx(0.25)
    assert TABLE.row(-1.0) == TABLE.row(0.0) and TABLE.row(9.0) == TABLE.row(0.2)
    assert TABLE.max_speed == 0.2


@pytest.mark.parametrize('speeds, columns, message', [
    ([0.0], ROWS, 'at least two rows'),
    ([0.05, 0.1, 0.2], ROWS, 'speed[0]=0.05: the first row is standing'),
    ([0.0, 0.2, 0.2], ROWS, 'speed[2]=0.2 is not above speed[1]=0.2'),
    ([0.0, 0.1], ROWS, 'output_gain_hip has 3 values for 2 rows'),
    ([0.0, 0.1, 0.2], {**ROWS, 'tau_membrane': [0.06, 0.06, -1.0]},
     'gait_table.tau_membrane[2] (speed 0.2 m/s): tau_membrane=-1.0 out of range'),
    ([0.0, 0.1, 0.2], {**ROWS, 'output_gain_hip': [0.1, 0.5, 1.0]},
     'gait_table.output_gain_hip[0]=0.1: the standing row'),
    ([0.0, 0.1, 0.2], {'output_gain_hip': [0.0, 1.0, 1.0]}, 'output_gain_knee[0]=no column'),
    ([0.0, 0.1, 0.2], {**ROWS, 'integration_max_step': [0.001] * 3}, 'not a column'),
])
def test_a_bad_table_is_refused_naming_the_column_and_the_row(speeds, columns, message):
    with pytest.raises(ValueError, match='gait_table') as caught:
        GaitTable(speeds, columns)
    assert message in str(caught.value)


def test_the_table_from_flat_parameters_and_its_problems():
    flat = {'gait_table.speed': [0.0, 0.1, 0.2],
            **{f'gait_table.{k}': v for k, v in ROWS.items()}, 'gait_table.w_hip_knee': []}
    table = table_from_values(flat, 'matsuoka')
    assert table.columns.keys() == ROWS.keys()        # an empty column is no column
    assert table_from_values({'gait_table.speed': []}, 'matsuoka') is None
    with pytest.raises(ValueError, match='gait_table.speed is empty'):
        table_from_values({'gait_table.output_gain_hip': [0.0, 1.0]}, 'matsuoka')
    with pytest.raises(ValueError, match='not a parameter of the van_der_pol CPG'):
        table_from_values(flat, 'van_der_pol')
    with pytest.raises(ValueError, match='gait_table.nope: not a gait table column'):
        table_from_values({**flat, 'gait_table.nope': [1, 2, 3]}, 'matsuoka')


@pytest.mark.parametrize('text, message', [
    ('0:0.1,8', "entry 2 '8' is not 'T:V'"),
    ('0:0.1,x:0.2', "entry 2 'x:0.2': time 'x' is not a number"),
    ('0:0.1,8:nan', 'speed nan must be a finite number >= 0'),
    ('0:0.1,8:inf', 'speed inf must be a finite number >= 0'),
    ('0:-0.1', 'speed -0.1 must be a finite number >= 0'),
    ('1:0.1', 'the first time must be 0'),
    ('0:0.1,8:0.2,8:0.1', 'time 8 s is not after the previous 8 s'),
    ('0:0.1,5:0.2,3:0.1', 'time 3 s is not after the previous 5 s'),
])
def test_a_malformed_schedule_is_refused_naming_the_entry(text, message):
    with pytest.raises(ValueError, match='--speed-schedule entry') as caught:
        parse_schedule(text, '--speed-schedule')
    assert message in str(caught.value)


def test_a_schedule_parses_and_its_speeds_are_checked_against_the_table():
    assert parse_schedule(' 0:0.1, 8:0.2 ,16:0') == [(0.0, 0.1), (8.0, 0.2), (16.0, 0.0)]
    assert parse_schedule('') == []
    with pytest.raises(ValueError, match=r'speed_schedule entry 2: speed 0.3 m/s out of '
                                         r'range \[0, 0.2\]'):
        SpeedCommand(TABLE, 0.1, '0:0.1,4:0.3')
    with pytest.raises(ValueError, match=r'speed 0.25 m/s out of range \[0, 0.2\]'):
        SpeedCommand(TABLE, 0.25)


class _Cpg:
    """Records the rows a SpeedCommand sets."""

    def __init__(self):
        self.rows = []

    def set_gait_values(self, values):
        self.rows.append(dict(values))


def _run(command, seconds, dt=0.001, live=()):
    """Ramped speeds per tick of `command` over `seconds`; `live`: (t, speed) commands."""
    cpg, ramped, pending = _Cpg(), [], sorted(live)
    for n in range(int(round(seconds / dt)) + 1):
        t_ns = n * 1_000_000
        while pending and pending[0][0] * 1e9 <= t_ns:
            command.command(command.clamp(pending.pop(0)[1]), t_ns)
        command.update(t_ns, 0.0 if n == 0 else dt, cpg)
        ramped.append(command.ramped)
    return np.array(ramped), cpg


def test_the_schedule_is_followed_through_a_ramp_that_never_jumps():
    command = SpeedCommand(TABLE, 0.0, '0:0.2,1:0,3:0.1', max_acceleration=0.2)
    ramped, cpg = _run(command, 4.0)
    assert ramped[0] == 0.2                          # the first command is in force at once
    assert np.max(np.abs(np.diff(ramped))) <= 0.2 * 0.001 + 1e-12
    assert ramped[999] == 0.2 and ramped[1999] == pytest.approx(0.0, abs=1e-9)
    assert ramped[1999 + 1] == 0.0 and ramped[-1] == pytest.approx(0.1)
    assert ramped[3000 + 249] == pytest.approx(0.05)  # half way up: 250 ticks at 0.2 m/s^2
    assert cpg.rows[0] == TABLE.row(0.2)
    # a row is set only while the ramp moves: 1 at start, ~1000 down, ~500 up
    assert 1400 < len(cpg.rows) < 1600
    command.reset()
    assert command.ramped == 0.2 and command.commanded == 0.2


def test_a_live_command_holds_until_the_timeout_then_the_robot_stands():
    command = SpeedCommand(TABLE, 0.1, max_acceleration=1.0, command_timeout=0.5)
    ramped, _ = _run(command, 2.0, live=[(0.2, 0.2), (0.4, 0.15)])
    assert ramped[150] == 0.1                       # the speed parameter until a command
    assert ramped[399] == pytest.approx(0.2)
    assert ramped[899] == pytest.approx(0.15)       # 0.5 s after the last command: not yet
    assert command.timed_out and ramped[-1] == 0.0 and command.commanded == 0.0
    command = SpeedCommand(TABLE, 0.1, command_timeout=0.0)
    ramped, _ = _run(command, 2.0, live=[(0.2, 0.2)])
    assert ramped[-1] == 0.2                        # 0 is off


def test_a_live_command_outside_the_range_is_clamped():
    command = SpeedCommand(TABLE, 0.1)
    assert command.clamp(0.5) == 0.2 and command.clamp(-0.3) == 0.0 and command.clamp(0.1) == 0.1


def test_set_gait_values_changes_the_rhythm_and_keeps_the_state():
    cpg = create_cpg({'tonic_input': 1.0, 'tau_membrane': 0.06, 'tau_adaptation': 0.07,
                      'adaptation_gain': 5.0, 'w_extensor_flexor': 2.6})
    for _ in range(500):
        cpg.step(0.001, [0.0] * 4, [0.0] * 4, False, False)
    state = list(cpg.u_extensor)
    cpg.set_gait_values({'tau_membrane': 0.03, 'tau_adaptation': 0.035,
                         'output_gain_hip': 0.0, 'output_gain_knee': 0.0})
    assert list(cpg.u_extensor) == state
    assert cpg.params.tau_membrane == 0.03
    assert list(cpg.targets) == [0.0] * 4           # gains 0: the targets are the offsets
    assert not math.isnan(cpg.conditions['4.21']['value'])


def test_a_preset_without_a_table_takes_no_schedule():
    assert speed_command_from_values({'speed': 0.1}, 'matsuoka') is None
    with pytest.raises(ValueError, match='no gait table'):
        speed_command_from_values({'speed_schedule': '0:0.1'}, 'matsuoka')


def test_nominal_values_are_the_row_at_the_speed_without_the_table():
    flat = {'speed': 0.15, 'speed_schedule': '0:0.1', 'tonic_input': 1.0,
            'gait_table.speed': [0.0, 0.1, 0.2],
            **{f'gait_table.{k}': v for k, v in ROWS.items()}}
    plain = nominal_values(flat)
    assert plain['tonic_input'] == 1.0 and plain['speed'] == 0.15
    assert plain['output_gain_hip'] == pytest.approx(0.75)
    assert not any(k.startswith('gait_table') or k == 'speed_schedule' for k in plain)
