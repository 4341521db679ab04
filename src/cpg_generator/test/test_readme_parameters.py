"""The README's CPG parameter table says what PARAMETER_SPECS says: the same names, defaults,
units, ranges, models and run-time flags (the table is written by hand; this keeps it true)."""
from pathlib import Path

import pytest
from readme_tables import check_row, spec_table, table_rows

from cpg_generator.params import NODE_SPECS, PARAMETER_SPECS

README = Path(__file__).resolve().parents[1] / 'README.md'
HEADER = '| name | type | default | unit | range | models | run-time | description |'
NODE_HEADER = '| name | type | default | unit | range | run-time | description |'
NODE = {spec.name: spec for spec in NODE_SPECS}


def test_the_table_lists_every_parameter_once():
    assert sorted(spec_table(README, HEADER)) == sorted(PARAMETER_SPECS)


@pytest.mark.parametrize('name', sorted(PARAMETER_SPECS))
def test_each_row_matches_its_spec(name):
    spec = PARAMETER_SPECS[name]
    row = spec_table(README, HEADER)[name]
    assert row['models'] == ('both' if len(spec.models) == 2 else spec.models[0])
    check_row(row, spec)


def test_the_node_only_table_matches_the_node_specs():
    rows = spec_table(README, NODE_HEADER)
    assert sorted(rows) == sorted(NODE)
    for name, spec in NODE.items():
        check_row(rows[name], spec)


def test_the_preset_table_lists_every_preset():
    from cpg_generator.params import list_presets
    rows = table_rows(README, '| preset | sections | what |')
    assert sorted(rows) == list_presets()
