"""The README's controller parameter table says what PARAMETER_SPECS says: the same names,
defaults, units, ranges and run-time flags (the table is written by hand; this keeps it true)."""
from pathlib import Path

import pytest
from readme_tables import bounds, number, table_rows

from posture_controller.parameters import PARAMETER_SPECS

README = Path(__file__).resolve().parents[1] / 'README.md'
HEADER = '| name | type | default | unit | range | run-time | description |'
SPECS = {spec.name: spec for spec in PARAMETER_SPECS}


def test_the_table_lists_every_parameter_once():
    assert sorted(table_rows(README, HEADER)) == sorted(SPECS)


@pytest.mark.parametrize('name', sorted(SPECS))
def test_each_row_matches_its_spec(name):
    spec = SPECS[name]
    _, kind, default, unit, span, runtime, _ = table_rows(README, HEADER)[name]
    assert kind == 'double'
    assert runtime == ('yes' if spec.runtime else 'no')
    assert number(default) == pytest.approx(spec.default)
    assert unit == spec.unit
    assert bounds(span) == pytest.approx((spec.min, spec.max))
