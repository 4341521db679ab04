"""The README's biped_sim_node parameter table says what the node's PARAMETER_SPECS say: the
same names, types, defaults, units, ranges and run-time flags (the table is written by hand;
this keeps it true)."""
from pathlib import Path

import pytest
from readme_tables import bounds, number, table_rows

from biped_sim.biped_sim_node import PARAMETER_SPECS

SPECS = {spec.name: spec for spec in PARAMETER_SPECS}
README = Path(__file__).resolve().parents[1] / 'README.md'
HEADER = '| name | type | default | unit | range | run-time | description |'
TYPES = {float: 'double', int: 'integer', str: 'string', bool: 'bool'}


def test_the_table_lists_every_parameter_once():
    assert sorted(table_rows(README, HEADER)) == sorted(SPECS)


@pytest.mark.parametrize('name', sorted(SPECS))
def test_each_row_matches_its_spec(name):
    spec = SPECS[name]
    _, kind, default, unit, span, runtime, _ = table_rows(README, HEADER)[name]
    assert runtime == ('yes' if spec.runtime else 'no')
    assert unit == (spec.unit or '-')
    if spec.type is list:
        assert kind == TYPES[spec.item] + '[]'
        return
    assert kind == TYPES[spec.type]
    if spec.choices:
        assert default == f'`{spec.default}`'
        assert span == ' \\| '.join(f'`{c}`' for c in spec.choices)
    elif spec.type is bool:
        assert default == str(spec.default).lower()
    else:
        assert number(default) == pytest.approx(spec.default)
        assert bounds(span.split(';')[0]) == pytest.approx((spec.min, spec.max))
