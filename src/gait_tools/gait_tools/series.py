"""Time series of a recorded walk, read from a rosbag2 into numpy arrays.

Works on any bag of the walking graph's topics, including one recorded with
`ros2 bag record` on a robot running these nodes. Joints are looked up by name; every array
row is one message, keyed by its header stamp (sim time in sync mode).
"""
from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from biped_sim.model import JOINT_NAMES
from cpg_generator.params import CPG_JOINT_NAMES

from gait_tools.bag import (BagReadError, McapSalvage, bag_summary, deserialize, make_typestore,
                            read_raw)

TOPICS = ('/joint_states', '/cpg/state', '/cpg/joint_targets', '/ground_truth/odom',
          '/left_foot/wrench', '/right_foot/wrench', '/gait/status')


def _stamp(msg) -> int:
    return msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec


@dataclasses.dataclass
class WalkSeries:
    """Arrays of one walk; `*_t` are stamps [s], `*_wall` receive times [s]."""

    joints_t: np.ndarray
    joints_wall: np.ndarray
    position: np.ndarray        # (n, 10) rad, JOINT_NAMES order
    velocity: np.ndarray        # (n, 10) rad/s
    effort: np.ndarray          # (n, 10) N m
    targets_t: np.ndarray
    targets: np.ndarray         # (n, 4) rad, CPG_JOINT_NAMES order
    cpg_t: np.ndarray
    cpg_y_extensor: np.ndarray  # (n, 4)
    cpg_y_flexor: np.ndarray
    cpg_frequency: np.ndarray   # (n,) Hz, the node's online estimate
    commanded_speed: np.ndarray  # (n,) m/s, cpg_node's commanded speed (NaN: no gait table)
    odom_t: np.ndarray
    trunk_position: np.ndarray  # (n, 3) m, world
    trunk_orientation: np.ndarray  # (n, 4) x y z w
    wrench_t: np.ndarray
    left_force_z: np.ndarray    # N, foot frame normal force
    right_force_z: np.ndarray
    status_t: np.ndarray
    fallen: np.ndarray          # (n,) bool
    fall_reason: list
    salvage_notes: list = dataclasses.field(default_factory=list)
    """With read_walk(salvage=True): where each MCAP file ended early (empty: read whole)."""

    @classmethod
    def from_trace(cls, result: dict) -> WalkSeries:
        """The series of an in-process run: `result` of gait_tools.harness.ClosedLoop.run
        with record=True, every array one tick (the stamps are sim time, as in sync mode;
        no wall time: the receive times are the stamps). A fall is the status of its last
        tick, as the simulator publishes it."""
        trace = result['trace']
        t = trace['time_ns'] / 1e9
        fallen = np.zeros(t.size, dtype=bool)
        fallen[-1] = bool(result['fell'])
        return cls(joints_t=t, joints_wall=t, position=trace['positions'],
                   velocity=trace['velocities'], effort=trace['efforts'], targets_t=t,
                   targets=trace['targets'], cpg_t=t, cpg_y_extensor=trace['y_extensor'],
                   cpg_y_flexor=trace['y_flexor'], cpg_frequency=trace['cpg_frequency'],
                   commanded_speed=trace['commanded_speed'],
                   odom_t=t, trunk_position=trace['trunk'],
                   trunk_orientation=trace['trunk_orientation'], wrench_t=t,
                   left_force_z=trace['left_force'], right_force_z=trace['right_force'],
                   status_t=t, fallen=fallen,
                   fall_reason=[''] * t.size)


def _check_topics(path, topics) -> None:
    missing = sorted(set(TOPICS) - set(topics))
    if missing:
        raise ValueError(f'{path} lacks the topics {missing}')


def read_walk(path: str | Path, salvage: bool = False) -> WalkSeries:
    """Read the walking topics of the bag at `path` (a rosbag2 folder or an .mcap file).

    Raises gait_tools.bag.BagReadError when the bag cannot be read, ValueError when it lacks
    a walking topic. With `salvage`, reads what gait_tools.bag.McapSalvage recovers of a
    truncated MCAP (its notes in `salvage_notes`).
    """
    store = make_typestore()
    data = {topic: [] for topic in TOPICS}
    if not salvage:
        _check_topics(path, bag_summary(path)['topics'])
    salvaged = McapSalvage(path) if salvage else False
    for topic, msgtype, timestamp, raw in read_raw(path, TOPICS, salvaged):
        data[topic].append((timestamp, deserialize(store, raw, msgtype, path, topic,
                                                   timestamp)))
    if salvaged:
        if not any(data.values()):
            raise BagReadError(path, 'nothing to salvage: ' + (
                '; '.join(salvaged.notes) or 'its MCAP files hold no message'))
        _check_topics(path, salvaged.topics)
        for messages in data.values():  # file order to time order, as rosbags reads
            messages.sort(key=lambda item: item[0])

    def by_name(msgs, field, names):
        out = np.zeros((len(msgs), len(names)))
        cached, index = None, None
        for row, (_, m) in enumerate(msgs):
            if m.name != cached:
                index = [list(m.name).index(n) for n in names]
                cached = m.name
            values = getattr(m, field)
            if len(values):
                out[row] = np.asarray(values)[index]
        return out

    js = data['/joint_states']
    tg = data['/cpg/joint_targets']
    cpg = data['/cpg/state']
    od = data['/ground_truth/odom']
    # Both wrench topics carry the same stamps (one per tick): pair them by stamp.
    right = {_stamp(m): m.wrench.force.z for _, m in data['/right_foot/wrench']}
    left = [(_stamp(m), m.wrench.force.z) for _, m in data['/left_foot/wrench']
            if _stamp(m) in right]
    st = data['/gait/status']

    def cpg_field(name):
        return np.array([np.asarray(getattr(m, name)) for _, m in cpg]) if cpg else \
            np.zeros((0, 4))

    return WalkSeries(
        joints_t=np.array([_stamp(m) for _, m in js]) / 1e9,
        joints_wall=np.array([t for t, _ in js]) / 1e9,
        position=by_name(js, 'position', JOINT_NAMES),
        velocity=by_name(js, 'velocity', JOINT_NAMES),
        effort=by_name(js, 'effort', JOINT_NAMES),
        targets_t=np.array([_stamp(m) for _, m in tg]) / 1e9,
        targets=by_name(tg, 'position', CPG_JOINT_NAMES),
        cpg_t=np.array([_stamp(m) for _, m in cpg]) / 1e9,
        cpg_y_extensor=cpg_field('y_extensor'),
        cpg_y_flexor=cpg_field('y_flexor'),
        cpg_frequency=np.array([m.frequency for _, m in cpg]),
        commanded_speed=np.array([m.commanded_speed if m.speed_commanded else np.nan
                                  for _, m in cpg]),
        odom_t=np.array([_stamp(m) for _, m in od]) / 1e9,
        trunk_position=np.array([[m.pose.pose.position.x, m.pose.pose.position.y,
                                  m.pose.pose.position.z] for _, m in od]),
        trunk_orientation=np.array([[m.pose.pose.orientation.x, m.pose.pose.orientation.y,
                                     m.pose.pose.orientation.z, m.pose.pose.orientation.w]
                                    for _, m in od]),
        wrench_t=np.array([s for s, _ in left]) / 1e9,
        left_force_z=np.array([f for _, f in left]),
        right_force_z=np.array([right[s] for s, _ in left]),
        status_t=np.array([_stamp(m) for _, m in st]) / 1e9,
        fallen=np.array([m.fallen for _, m in st], dtype=bool),
        fall_reason=[m.fall_reason for _, m in st],
        salvage_notes=list(salvaged.notes) if salvaged else [],
    )
