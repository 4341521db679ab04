"""Checks of the messages the loop nodes share, written once: which field of a message is not
finite, named as a user would look it up (`/left_foot/wrench wrench.force.z=nan is not finite`).

Pure Python on the message objects' attributes (no rclpy), used by cpg_node and
posture_controller_node, which reject such a message with that line.
"""
from __future__ import annotations

import math
from collections.abc import Iterable

METRICS_PERIOD = 10
"""Default `metrics_period` of biped_sim_node and cpg_node: the topics nothing in the loop
reads (/clock, /ground_truth/odom, /gait/status, /tf; /cpg/state) go with every 10th state,
100 Hz at the 1 ms period, and with the states that matter to a reader (the first, the last,
a fall, a reset; a change of the commanded speed). What reads them needs no more: the report
interpolates the trunk between poses (at 0.15 m/s it moves 1.5 mm in 10 ms), the video shows
30 frames/s, a viewer draws /tf at tens of Hz. The recorder then takes 6.5 messages a tick
on average instead of 11 (docs/performance.md)."""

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
