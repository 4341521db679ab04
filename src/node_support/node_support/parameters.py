"""ROS 2 parameters declared from a spec table (node_support.spec.ParameterSpec) and validated.

Every core and node describes its parameters with the one `ParameterSpec` of
node_support.spec. For a core's table the node passes the
core's own `validate(name, value)` function, which returns the value to use or raises
ValueError with a message naming the parameter, the value and the allowed range; the same
function guards the values given at start-up (params file, `-p`) and every later
`ros2 param set`, so the node, the harness and the search share one set of rules.

A node's own parameters (those no core knows: mode, joint order, timeouts, files) use
:func:`check` (node_support.spec), a validator for numbers, strings with choices, booleans and
lists (length, item type, item range), whose messages name the parameter, the value and what
is allowed. Every parameter is declared with dynamic typing, so a value of the wrong type
reaches the validator (and gets its one-line message) instead of an rclpy exception.
"""
from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import Any

from rcl_interfaces.msg import (FloatingPointRange, IntegerRange, ParameterDescriptor,
                                SetParametersResult)
from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException

from node_support.spec import allowed, check

Validator = Callable[[str, Any], Any]


class ParameterError(ValueError):
    """A parameter given at start-up is invalid; the message says which and why."""


def describe(spec) -> ParameterDescriptor:
    """The ROS 2 descriptor of one spec: description with unit, range, read-only flag."""
    text = spec.description + (f' [{spec.unit}]' if spec.unit else '')
    if spec.choices:
        text += f" (one of: {', '.join(map(str, spec.choices))})"
    descriptor = ParameterDescriptor(
        description=text,
        read_only=not spec.runtime,
        # Accept 300 where 300.0 is meant: the validator converts and checks the range.
        dynamic_typing=True)
    low, high = spec.min, spec.max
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
    low, high = spec.min, spec.max
    if spec.choices:
        said = all(str(c) in text for c in spec.choices)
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
