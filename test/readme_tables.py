"""Reading the parameter tables of the package READMEs, for the tests that keep them true to
the parameter specs (the tables are written by hand)."""
import math
import re
from pathlib import Path


def table_rows(readme: Path, header: str) -> dict[str, list[str]]:
    """The rows of the markdown table under `header` (its exact first line), by the name in
    their first cell (backticks stripped); cells stripped, escaped pipes kept in a cell."""
    lines = Path(readme).read_text().splitlines()
    start = lines.index(header) + 2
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
