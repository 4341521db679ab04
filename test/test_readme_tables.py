"""The parameter tables of the package READMEs say what the parameter specs say: names,
types, defaults, units, ranges, models and run-time flags; and cpg_generator's preset table
lists every preset. The tables are written by hand for readers; these tests keep them true."""
import math
import re
from pathlib import Path

import pytest

from biped_sim.biped_sim_node import PARAMETER_SPECS as SIM_SPECS
from cpg_generator.params import NODE_SPECS as CPG_NODE_SPECS
from cpg_generator.params import PARAMETER_SPECS as CPG_SPECS
from cpg_generator.params import list_presets
from cpg_generator.speed import COMMAND_SPECS, TABLE_SPECS
from gait_tools.recorder_node import PARAMETER_SPECS as RECORDER_SPECS
from posture_controller.parameters import NODE_SPECS as CONTROLLER_NODE_SPECS
from posture_controller.parameters import PARAMETER_SPECS as CONTROLLER_SPECS

SRC = Path(__file__).resolve().parents[1] / 'src'
HEADER = '| name | type | default | unit | range | run-time | description |'
CPG_HEADER = '| name | type | default | unit | range | models | run-time | description |'
TABLES = {   # name: (README, header, which table with that header, specs)
    'biped_sim_node': ('biped_sim', HEADER, 0, SIM_SPECS),
    'cpg (both models)': ('cpg_generator', CPG_HEADER, 0, CPG_SPECS.values()),
    'cpg_node': ('cpg_generator', HEADER, 0, CPG_NODE_SPECS),
    'cpg_node speed': ('cpg_generator', HEADER, 1, COMMAND_SPECS + TABLE_SPECS[:1]),
    'posture_controller': ('posture_controller', HEADER, 0, CONTROLLER_SPECS),
    'posture_controller_node': ('posture_controller', HEADER, 1, CONTROLLER_NODE_SPECS),
    'recorder_node': ('gait_tools', HEADER, 0, RECORDER_SPECS),
}


def table_rows(readme: Path, header: str, nth: int = 0) -> dict[str, list[str]]:
    """The rows of the `nth` markdown table under `header` (its exact first line), by the name
    in their first cell (backticks stripped); cells stripped, escaped pipes kept in a cell."""
    lines = Path(readme).read_text().splitlines()
    starts = [i for i, line in enumerate(lines) if line == header]
    start = starts[nth] + 2
    rows = {}
    for line in lines[start:]:
        if not line.startswith('| `'):
            break
        cells = [c.strip() for c in re.split(r'(?<!\\)\|', line.strip().strip('|'))]
        rows[cells[0].strip('`')] = cells
    return rows


def number(text: str) -> float:
    """A number of a table cell: 0.5, -20.0, 1e-05, π, π/2, -π; the first word only (so
    '0.52 (30 deg)' is 0.52)."""
    text = text.split()[0]
    sign = -1.0 if text.startswith('-') else 1.0
    text = text.lstrip('-').replace('π/2', repr(math.pi / 2)).replace('π', repr(math.pi))
    return sign * float(text)


def bounds(text: str) -> tuple[float, float]:
    """The two ends of a range cell '[low, high]'."""
    low, high = re.fullmatch(r'\[(.+), (.+)\]', text).groups()
    return number(low), number(high)


TYPE_NAMES = {float: 'double', int: 'integer', str: 'string', bool: 'bool'}


def spec_table(readme: Path, header: str, nth: int = 0) -> dict[str, dict[str, str]]:
    """The `nth` table under `header` as {name: {column: cell}} (the columns named by the
    header)."""
    columns = [c.strip() for c in header.strip('|').split('|')]
    return {name: dict(zip(columns, cells))
            for name, cells in table_rows(readme, header, nth).items()}


def check_row(row: dict[str, str], spec) -> None:
    """Assert that a parameter table's row says what its node_support.spec.ParameterSpec
    says: type, unit, run-time flag, and default and range where the row gives them as
    numbers or choices (a list's or free string's default is described in words)."""
    assert row['run-time'].startswith('yes' if spec.runtime else 'no'), row
    assert row['unit'].split()[0] == (spec.unit.split()[0] if spec.unit else '-'), row
    if spec.type is list:
        assert row['type'] == TYPE_NAMES[spec.item] + '[]', row
        return
    assert row['type'] == TYPE_NAMES[spec.type], row
    if spec.choices:
        assert row['default'] == f'`{spec.default}`', row
        assert row['range'] == ' \\| '.join(f'`{c}`' for c in spec.choices), row
    elif spec.type is bool:
        assert row['default'] == str(spec.default).lower(), row
    elif spec.type in (int, float):
        assert number(row['default']) == pytest.approx(spec.default), row
        assert bounds(row['range'].split(';')[0]) == pytest.approx((spec.min, spec.max)), row



@pytest.mark.parametrize('table', sorted(TABLES))
def test_each_table_lists_every_parameter_once_as_its_spec_says(table):
    package, header, nth, specs = TABLES[table]
    rows = spec_table(SRC / package / 'README.md', header, nth)
    specs = {spec.name: spec for spec in specs}
    assert sorted(rows) == sorted(specs)
    for name, spec in specs.items():
        check_row(rows[name], spec)
        if 'models' in rows[name]:
            assert rows[name]['models'] == ('both' if len(spec.models) == 2
                                            else spec.models[0]), name


def test_the_preset_table_lists_every_preset():
    rows = table_rows(SRC / 'cpg_generator' / 'README.md', '| preset | sections | what |')
    assert sorted(rows) == list_presets()
