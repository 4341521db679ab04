"""Checks of the messages the loop nodes share, written once: which field of a message is not
finite, named as a user would look it up (`/left_foot/wrench wrench.force.z=nan is not finite`).

Pure Python on the message objects' attributes (no rclpy), used by cpg_node and
posture_controller_node, which reject such a message with that line.
"""
from __future__ import annotations

import math
from collections.abc import Iterable

#: The two foot wrench inputs of the CPG and the controller: input name -> topic.
WRENCH_TOPICS = {'left_wrench': '/left_foot/wrench', 'right_wrench': '/right_foot/wrench'}


def non_finite(topic: str, field: str, names: Iterable[str], values: Iterable[float]) -> str | None:
    """'<topic> <field>[<name>]=<value> is not finite' for the first NaN or inf of `values`
    (named by `names`, e.g. joint names), or None when all are finite."""
    for name, value in zip(names, values):
        if not math.isfinite(value):
            return f'{topic} {field}[{name}]={value} is not finite'
    return None


def wrench_problem(topic: str, wrench) -> str | None:
    """'<topic> wrench.<force|torque>.<axis>=<value> is not finite' for the first NaN or inf
    field of a geometry_msgs/Wrench, or None."""
    for part in ('force', 'torque'):
        vector = getattr(wrench, part)
        for axis in 'xyz':
            value = getattr(vector, axis)
            if not math.isfinite(value):
                return f'{topic} wrench.{part}.{axis}={value} is not finite'
    return None
