"""ROS 2 parameters declared from a pure core's spec table and validated by the core.

A spec is any object with the attributes `name`, `type` (float, int, bool, str or list),
`default`, `unit`, `description`, and optionally `min`, `max` (inclusive range; also read
as `min_value`, `max_value`), `choices` (allowed strings) and `runtime_changeable` (also
read as `runtime`; default True). The node passes the
core's own `validate(name, value)` function, which returns the value to use or raises
ValueError with a message naming the parameter, the value and the allowed range; the same
function guards the values given at start-up (params file, `-p`) and every later
`ros2 param set`, so the node, the harness and the search share one set of rules.
"""
from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import Any

from rcl_interfaces.msg import (FloatingPointRange, IntegerRange, ParameterDescriptor,
                                SetParametersResult)
from rclpy.exceptions import InvalidParameterValueException

Validator = Callable[[str, Any], Any]


class ParameterError(ValueError):
    """A parameter given at start-up is invalid; the message says which and why."""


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
        except (ValueError, TypeError, InvalidParameterValueException) as exc:
            raise ParameterError(f'invalid parameter: {exc}') from exc
    return values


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
