"""The README's CPG parameter table says what PARAMETER_SPECS says: the same names, defaults,
units, ranges, models and run-time flags (the table is written by hand; this keeps it true)."""
from pathlib import Path

import pytest
from readme_tables import bounds, number, table_rows

from cpg_generator.params import PARAMETER_SPECS

README = Path(__file__).resolve().parents[1] / 'README.md'
HEADER = '| name | type | default | unit | range | models | run-time | description |'


def test_the_table_lists_every_parameter_once():
    assert sorted(table_rows(README, HEADER)) == sorted(PARAMETER_SPECS)


@pytest.mark.parametrize('name', sorted(PARAMETER_SPECS))
def test_each_row_matches_its_spec(name):
    spec = PARAMETER_SPECS[name]
    _, kind, default, unit, span, models, runtime, _ = table_rows(README, HEADER)[name]
    assert runtime == ('yes' if spec.runtime else 'no')
    assert models == ('both' if len(spec.models) == 2 else spec.models[0])
    if spec.choices:
        assert kind == 'string' and default == f'`{spec.default}`'
        assert span == ' \\| '.join(f'`{c}`' for c in spec.choices)
        return
    assert kind == 'double'
    assert number(default) == pytest.approx(spec.default)
    assert unit.split()[0] == spec.unit
    assert bounds(span) == pytest.approx((spec.min, spec.max))


def test_the_preset_table_lists_every_preset():
    from cpg_generator.params import list_presets
    rows = table_rows(README, '| preset | sections | what |')
    assert sorted(rows) == list_presets()
