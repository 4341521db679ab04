"""The one parameter schema of every core and node: a spec per parameter, and its validator.

Pure Python (no rclpy), so the cores (cpg_generator.params, posture_controller.parameters) and
the nodes' own parameters (mode, joint order, timeouts, files) use the same `ParameterSpec`;
node_support.parameters declares any of them as ROS 2 parameters, with the unit, the range
and the read-only flag in the descriptor.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Any


@dataclasses.dataclass(frozen=True)
class ParameterSpec:
    """One parameter: its name, type (float, int, bool, str or list), default, unit and
    description; for numbers the inclusive range [`min`, `max`] (None: unbounded), for strings
    the allowed `choices`; `runtime` whether `ros2 param set` (or a core's set_parameter) may
    change it on a running node; `models` the CPG models that read it (cpg_generator; empty
    elsewhere). For a list: `item` is the type of its items (float, int or str), `length` the
    required number of items (None: any), `allow_empty` whether [] is accepted besides
    `length` items; `min`/`max` bound each item."""

    name: str
    type: type
    default: Any
    unit: str
    description: str
    min: float | None = None
    max: float | None = None
    choices: tuple = ()
    runtime: bool = False
    models: tuple[str, ...] = ()
    item: type | None = None
    length: int | None = None
    allow_empty: bool = False


def allowed(spec) -> str:
    """What `spec` accepts, for error messages: '[0.0, 0.3] (m)', "one of ['a', 'b']"."""
    unit = f' ({spec.unit})' if spec.unit else ''
    if spec.choices:
        return f'one of {list(spec.choices)}'
    low, high = spec.min, spec.max
    if spec.type is list:
        count = spec.length
        text = 'a list of ' + (f'{count} ' if count is not None else '') + \
            {float: 'numbers', int: 'integers', str: 'strings'}.get(spec.item, 'values')
        if spec.allow_empty and count:
            text = 'an empty list or ' + text
        if low is not None and high is not None:
            text += f' each in [{low}, {high}]'
        return text + unit
    if spec.type is bool:
        return 'true or false'
    if low is not None and high is not None:
        return f'[{low}, {high}]{unit}'
    return {float: 'a number', int: 'an integer', str: 'a string'}.get(spec.type, '?') + unit


def _number(spec, name, value, kind, low, high):
    """`value` as a `kind` (float or int) within [low, high], or ValueError naming it."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) \
            or (kind is int and not float(value).is_integer()):
        raise ValueError(f'{name}={value!r} is not {"an integer" if kind is int else "a number"}'
                         f'; allowed: {allowed(spec)}')
    if not math.isfinite(value) or (low is not None and value < low) \
            or (high is not None and value > high):
        raise ValueError(f'{name}={value!r} out of range; allowed: {allowed(spec)}')
    return kind(value)


def check(spec, value):
    """Validate `value` for `spec`; returns the value to use or raises ValueError."""
    name = spec.name
    if spec.type is bool:
        if not isinstance(value, bool):
            raise ValueError(f'{name}={value!r} must be true or false')
        return value
    if spec.type is str:
        if not isinstance(value, str) or (spec.choices and value not in spec.choices):
            raise ValueError(f'{name}={value!r}: allowed: {allowed(spec)}')
        return value
    if spec.type is list:
        if isinstance(value, (str, bytes)) or not isinstance(value, (list, tuple)):
            raise ValueError(f'{name}={value!r} is not a list; allowed: {allowed(spec)}')
        items = list(value)
        if spec.length is not None and len(items) != spec.length \
                and not (spec.allow_empty and not items):
            raise ValueError(f'{name}={items!r} has {len(items)} items; allowed: '
                             f'{allowed(spec)}')
        if spec.item is str:
            bad = [v for v in items if not isinstance(v, str)]
            if bad:
                raise ValueError(f'{name}={items!r}: {bad[0]!r} is not a string; allowed: '
                                 f'{allowed(spec)}')
            return items
        if spec.item in (float, int):
            return [_number(spec, f'{name}[{k}]', v, spec.item, spec.min, spec.max)
                    for k, v in enumerate(items)]
        return items
    return _number(spec, name, value, spec.type, spec.min, spec.max)
