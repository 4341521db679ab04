"""The README's recorder_node parameter table says what its PARAMETER_SPECS say: the same
names, types, units and run-time flags, and the numbers of the numeric one (the table is
written by hand; this keeps it true)."""
from pathlib import Path

import pytest
from readme_tables import bounds, number, table_rows

from gait_tools.recorder_node import PARAMETER_SPECS

SPECS = {spec.name: spec for spec in PARAMETER_SPECS}
README = Path(__file__).resolve().parents[1] / 'README.md'
HEADER = '| name | type | default | unit | range | run-time | description |'
TYPES = {int: 'integer', str: 'string', list: 'string[]'}


def test_the_table_lists_every_parameter_once():
    assert sorted(table_rows(README, HEADER)) == sorted(SPECS)


@pytest.mark.parametrize('name', sorted(SPECS))
def test_each_row_matches_its_spec(name):
    spec = SPECS[name]
    _, kind, default, unit, span, runtime, _ = table_rows(README, HEADER)[name]
    assert kind == TYPES[spec.type]
    assert unit == (spec.unit or '-')
    assert runtime.startswith('yes' if spec.runtime else 'no')
    if spec.choices:
        assert default == f'`{spec.default}`'
        assert span == ' \\| '.join(f'`{c}`' for c in spec.choices)
    elif spec.type is int:
        assert number(default) == spec.default
        assert bounds(span) == (spec.min, spec.max)
