"""Reading the parameter tables of the package READMEs, for the tests that keep them true to
the parameter specs (the tables are written by hand)."""
import math
import re
from pathlib import Path

import pytest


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
