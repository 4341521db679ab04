"""gait_search's preset files: a ROS 2 params file of a search point, one value per line rounded
to SIGNIFICANT_DIGITS with its unit and where it comes from, under a short header; the long
account of how it was found goes into a history file next to it."""
from __future__ import annotations

import math
import textwrap
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import yaml

from cpg_generator.params import PARAMETER_SPECS as CPG_SPECS
from posture_controller.parameters import SPECS_BY_NAME as CONTROLLER_SPECS

from gait_tools.gait_search.space import CONTROLLER, CPG, MATSUOKA, Space, apply_overrides

SIGNIFICANT_DIGITS = 4
"""Floats are written rounded to this many significant digits: a gain known to 0.05 % is known
better than the gait depends on it (the search's exact values stay in its study)."""
HISTORY_SUFFIX = '.history.txt'
"""write_preset's history file: `found.yaml` -> `found.history.txt`."""


def rounded(value: Any) -> Any:
    """`value` with every float rounded to SIGNIFICANT_DIGITS (lists too); others unchanged."""
    if isinstance(value, float) and math.isfinite(value):
        return float(f'{value:.{SIGNIFICANT_DIGITS}g}')
    if isinstance(value, list):
        return [rounded(v) for v in value]
    return value


def parameter_unit(node: str, name: str) -> str:
    """The unit of a node's parameter from its package's specs ('' for dimensionless, strings
    and parameters without a spec)."""
    specs = {CPG: CPG_SPECS, CONTROLLER: CONTROLLER_SPECS}.get(node, {})
    unit = getattr(specs.get(name), 'unit', '')
    return '' if unit in ('1', '') else unit


def _yaml_scalar(value: Any) -> str:
    """A YAML scalar that PyYAML and the ROS params parser read back as the same value."""
    if isinstance(value, bool):
        return 'true' if value else 'false'
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ValueError(f'cannot write non-finite value {value}')
        text = repr(value)
        if 'e' in text and '.' not in text.split('e')[0]:
            mantissa, exponent = text.split('e')
            text = f'{mantissa}.0e{exponent}'  # YAML 1.1 floats need a dot
        return text
    if isinstance(value, int):
        return str(value)
    if isinstance(value, str):
        return yaml.safe_dump(value, default_style=None).strip().removesuffix('...').strip()
    if isinstance(value, (list, tuple)):
        return '[' + ', '.join(_yaml_scalar(v) for v in value) + ']'
    raise ValueError(f'cannot write {value!r} ({type(value).__name__}) to a preset')


def _origin_comment(node: str, name: str, base_values: Mapping[str, Any],
                    overrides: Mapping[str, Mapping[str, Any]], space: Space) -> str:
    """Where the value of `name` comes from: the base, the search (and its range), fixed by the
    search, or derived from searched numbers; with the base's value."""
    searched = name in overrides.get(node, {})
    base_text = (f"base {_yaml_scalar(rounded(base_values[name]))}" if name in base_values
                 else 'not in base')
    if not searched:
        return base_text
    if name in space.by_name:
        spec = space.by_name[name]
        return f'searched [{spec.low:g}, {spec.high:g}]; {base_text}'
    if name in space.fixed_cpg and node == CPG:
        return f'fixed by gait_search; {base_text}'
    return f'derived: {space.derived.get(name, "searched")}; {base_text}'


def format_preset(preset: Mapping[str, Mapping[str, Any]],
                  notes: Mapping[str, Mapping[str, str]], header: Sequence[str]) -> str:
    """A preset as YAML text: `header` as comment lines (wrapped at 96 columns), then per node
    one `name: value` line per parameter, the value rounded (see `rounded`), commented with its
    unit in brackets and `notes[node][name]` (where it comes from). Raises AssertionError if the
    text does not read back as the rounded preset."""
    lines = []
    for line in header:
        indent = ' ' * (len(line) - len(line.lstrip(' ')))
        wrapped = textwrap.wrap(line, 96, subsequent_indent=indent + '    ',
                                break_long_words=False, break_on_hyphens=False) or ['']
        lines += [f'# {part}'.rstrip() for part in wrapped]
    lines.append('')
    for node, section in preset.items():
        lines += [f'{node}:', '  ros__parameters:']
        for name, value in section.items():
            entry = f'    {name}: {_yaml_scalar(rounded(value))}'
            unit = parameter_unit(node, name)
            note = ' '.join(part for part in (f'[{unit}]' if unit else '',
                                              notes.get(node, {}).get(name, '')) if part)
            lines.append(f'{entry:<40} # {note}' if note else entry)
        lines.append('')
    text = '\n'.join(lines)
    reread = {node: section['ros__parameters'] for node, section in yaml.safe_load(text).items()}
    if reread != {node: {name: rounded(value) for name, value in section.items()}
                  for node, section in preset.items()}:
        raise AssertionError('preset YAML does not read back as written')  # a writer bug
    return text


def preset_text(base: Mapping[str, Mapping[str, Any]], values: Mapping[str, float],
                header: Sequence[str], space: Space = MATSUOKA) -> str:
    """The preset file of search point `values` of `space`: `base` with the point's
    overrides, each line saying where its value comes from (format_preset)."""
    overrides = space.overrides(values, base)
    preset = apply_overrides(base, overrides)
    notes = {node: {name: _origin_comment(node, name, base.get(node, {}), overrides, space)
                    for name in section} for node, section in preset.items()}
    return format_preset(preset, notes, header)


def history_path(path: str | Path) -> Path:
    """The history file that goes with preset `path` (HISTORY_SUFFIX)."""
    path = Path(path)
    return path.with_name(path.stem + HISTORY_SUFFIX)


def write_preset(path: str | Path, base: Mapping[str, Mapping[str, Any]],
                 values: Mapping[str, float], header: Sequence[str],
                 history: Sequence[str] = (), space: Space = MATSUOKA) -> Path:
    """Write the preset file (see preset_text), and `history` (text lines) into
    history_path(path) when given; creates the directory."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(preset_text(base, values, header, space), encoding='utf-8')
    if history:
        history_path(path).write_text('\n'.join(history) + '\n', encoding='utf-8')
    return path


def describe_rollouts(rollouts: Mapping[str, Mapping[str, Any]]) -> list[str]:
    lines = []
    for name, r in rollouts.items():
        if r.get('skipped'):
            lines.append(f'  {name:<14} not run (no walk on level ground): scored as a fall')
            continue
        cv = 'n/a' if r['stride_cv'] is None else f"{r['stride_cv']:.3f}"
        fell = f"FELL at {r['fall_time_s']:.2f} s" if r['fell'] else 'no fall'
        lines.append(f"  {name:<14} {fell:<15} {r['distance_m']:+.2f} m {r['mean_speed_mps']:+.3f}"
                     f" m/s cv {cv:<5} CPG {r['cpg_frequency_hz']:.2f} Hz score "
                     f"{r['score']:+.2f}")
    return lines
