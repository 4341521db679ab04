"""The README's biped_sim_node's parameter table say what the specs say: names, types,
defaults, units, ranges and run-time flags (the tables are written by hand; this keeps them
true)."""
from pathlib import Path

import pytest
from readme_tables import check_row, spec_table

from biped_sim.biped_sim_node import PARAMETER_SPECS

README = Path(__file__).resolve().parents[1] / 'README.md'
HEADER = '| name | type | default | unit | range | run-time | description |'
SPECS = {spec.name: spec for spec in PARAMETER_SPECS}


def test_the_table_lists_every_parameter_once():
    assert sorted(spec_table(README, HEADER)) == sorted(SPECS)


@pytest.mark.parametrize('name', sorted(SPECS))
def test_each_row_matches_its_spec(name):
    check_row(spec_table(README, HEADER)[name], SPECS[name])
