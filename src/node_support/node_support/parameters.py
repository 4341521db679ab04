"""ROS 2 parameters declared from a pure core's spec table and validated by the core.

A spec is any object with the attributes `name`, `type` (float, int, bool, str or list),
`default`, `unit`, `description`, and optionally `min`, `max` (inclusive range; also read
as `min_value`, `max_value`), `choices` (allowed strings) and `runtime_changeable` (also
read as `runtime`; default True). The node passes the
core's own `validate(name, value)` function, which returns the value to use or raises
ValueError with a message naming the parameter, the value and the allowed range; the same
function guards the values given at start-up (params file, `-p`) and every later
`ros2 param set`, so the node, the harness and the search share one set of rules.

A node's own parameters (those no core knows: mode, joint order, timeouts, files) use
:class:`Spec` and :func:`check`, a validator for numbers, strings with choices, booleans and
lists (length, item type, item range), whose messages name the parameter, the value and what
is allowed. Every parameter is declared with dynamic typing, so a value of the wrong type
reaches the validator (and gets its one-line message) instead of an rclpy exception.
"""
from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Iterable
from typing import Any

from rcl_interfaces.msg import (FloatingPointRange, IntegerRange, ParameterDescriptor,
                                SetParametersResult)
from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException

Validator = Callable[[str, Any], Any]


class ParameterError(ValueError):
    """A parameter given at start-up is invalid; the message says which and why."""


@dataclasses.dataclass(frozen=True)
class Spec:
    """A node parameter validated by :func:`check` (fields: see the module docstring).

    For a list: `item` is the type of its items (float, int or str), `length` the required
    number of items (None: any), `allow_empty` whether [] is accepted besides `length`
    items; `min`/`max` bound each item.
    """

    name: str
    type: type
    default: Any
    unit: str
    description: str
    min: float | None = None
    max: float | None = None
    choices: tuple | None = None
    runtime_changeable: bool = False
    item: type | None = None
    length: int | None = None
    allow_empty: bool = False


def allowed(spec) -> str:
    """What `spec` accepts, for error messages: '[0.0, 0.3] (m)', "one of ['a', 'b']"."""
    unit = getattr(spec, 'unit', '') or ''
    unit = f' ({unit})' if unit else ''
    choices = getattr(spec, 'choices', None)
    if choices:
        return f'one of {list(choices)}'
    low, high = _attr(spec, 'min', 'min_value'), _attr(spec, 'max', 'max_value')
    if spec.type is list:
        count = getattr(spec, 'length', None)
        item = getattr(spec, 'item', None)
        text = 'a list of ' + (f'{count} ' if count is not None else '') + \
            {float: 'numbers', int: 'integers', str: 'strings'}.get(item, 'values')
        if getattr(spec, 'allow_empty', False) and count:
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


def _attr(spec, *names, default=None):
    for name in names:
        if hasattr(spec, name):
            return getattr(spec, name)
    return default


def describe(spec) -> ParameterDescriptor:
    """The ROS 2 descriptor of one spec: description with unit, range, read-only flag."""
    unit = getattr(spec, 'unit', '') or ''
    text = spec.description + (f' [{unit}]' if unit else '')
    choices = getattr(spec, 'choices', None)
    if choices:
        text += f" (one of: {', '.join(map(str, choices))})"
    descriptor = ParameterDescriptor(
        description=text,
        read_only=not _attr(spec, 'runtime_changeable', 'runtime', default=True),
        # Accept 300 where 300.0 is meant: the validator converts and checks the range.
        dynamic_typing=True)
    low, high = _attr(spec, 'min', 'min_value'), _attr(spec, 'max', 'max_value')
    if spec.type is float and low is not None and high is not None:
        descriptor.floating_point_range = [
            FloatingPointRange(from_value=float(low), to_value=float(high), step=0.0)]
    elif spec.type is int and low is not None and high is not None:
        descriptor.integer_range = [IntegerRange(from_value=int(low), to_value=int(high),
                                                 step=1)]
    return descriptor


def declare(node, specs: Iterable, validate: Validator) -> dict[str, Any]:
    """Declare every spec on `node` and return the validated start-up values by name.

    Raises ParameterError naming the parameter, the value and the allowed range when a
    start-up value (from a params file or `-p`) is invalid; the node should then exit
    non-zero.
    """
    values = {}
    for spec in specs:
        try:
            param = node.declare_parameter(spec.name, spec.default, describe(spec))
            values[spec.name] = validate(spec.name, param.value)
        except (ValueError, TypeError, InvalidParameterValueException,
                InvalidParameterTypeException) as exc:
            raise ParameterError(_with_allowed(spec, f'invalid parameter: {exc}')) from exc
    return values


def _with_allowed(spec, text: str) -> str:
    """`text`, with what `spec` allows appended unless the text already says it."""
    low, high = _attr(spec, 'min', 'min_value'), _attr(spec, 'max', 'max_value')
    choices = getattr(spec, 'choices', None)
    if choices:
        said = all(str(c) in text for c in choices)
    elif low is not None and high is not None:
        said = str(low) in text and str(high) in text
    else:
        return text
    return text if said else f'{text}; allowed: {allowed(spec)}'


def declare_checked(node, specs: Iterable) -> dict[str, Any]:
    """:func:`declare` with :func:`check` as the validator (a node's own `Spec` table)."""
    by_name = {spec.name: spec for spec in specs}
    return declare(node, by_name.values(), lambda name, value: check(by_name[name], value))


def on_set_callback(specs: Iterable, validate: Validator,
                    apply: Callable[[str, Any], None]):
    """A callback for `node.add_on_set_parameters_callback`.

    Every changed parameter of the table is validated first; if any is invalid the whole
    change is rejected with the reason and nothing is applied (the old values stay).
    Otherwise `apply(name, validated_value)` is called for each. Parameters not in the
    table (e.g. use_sim_time) pass through untouched.
    """
    known = {spec.name: spec for spec in specs}

    def callback(params) -> SetParametersResult:
        accepted = []
        for param in params:
            if param.name not in known:
                continue
            try:
                accepted.append((param.name, validate(param.name, param.value)))
            except (ValueError, TypeError) as exc:
                return SetParametersResult(successful=False, reason=str(exc))
        for name, value in accepted:
            apply(name, value)
        return SetParametersResult(successful=True)

    return callback
