"""rosbag2 files of the walking graph: the topics, their types, and writing/reading with rosbags.

Pure: rosbags and the standard library only, no rclpy. The recorder node feeds serialized
CDR bytes straight from its subscriptions into `BagWriter`, so a message is written exactly
as it was published.
"""
from __future__ import annotations

import os
from collections.abc import Iterable, Mapping
from pathlib import Path

from rosbags.rosbag2 import Reader, StoragePlugin, Writer
from rosbags.typesys import Stores, get_types_from_msg, get_typestore
from rosbags.typesys.store import Typestore

# The topics of the walking graph and their types (the contract in DESIGN.md).
GRAPH_TOPICS: dict[str, str] = {
    '/joint_states': 'sensor_msgs/msg/JointState',
    '/imu': 'sensor_msgs/msg/Imu',
    '/left_foot/wrench': 'geometry_msgs/msg/WrenchStamped',
    '/right_foot/wrench': 'geometry_msgs/msg/WrenchStamped',
    '/cpg/state': 'cpg_msgs/msg/CpgState',
    '/cpg/joint_targets': 'sensor_msgs/msg/JointState',
    '/effort_controller/commands': 'std_msgs/msg/Float64MultiArray',
    '/ground_truth/odom': 'nav_msgs/msg/Odometry',
    '/gait/status': 'cpg_msgs/msg/GaitStatus',
    '/clock': 'rosgraph_msgs/msg/Clock',
}

CPG_MSGS = ('CpgState', 'GaitStatus')


def _cpg_msgs_dir() -> Path:
    """Directory holding cpg_msgs' .msg files: the install space, else the source tree."""
    try:
        from ament_index_python.packages import get_package_share_directory
        share = Path(get_package_share_directory('cpg_msgs')) / 'msg'
        if share.is_dir():
            return share
    except Exception:  # noqa: BLE001 - not installed or ament_index missing: use the source
        pass
    source = Path(__file__).resolve().parents[2] / 'cpg_msgs' / 'msg'
    if source.is_dir():
        return source
    raise FileNotFoundError('cannot find the cpg_msgs message definitions (neither installed '
                            f'nor at {source}); build the workspace with scripts/setup')


def make_typestore() -> Typestore:
    """The ROS 2 Jazzy typestore of rosbags with the cpg_msgs types registered."""
    store = get_typestore(Stores.ROS2_JAZZY)
    msg_dir = _cpg_msgs_dir()
    types = {}
    for name in CPG_MSGS:
        text = (msg_dir / f'{name}.msg').read_text()
        types.update(get_types_from_msg(text, f'cpg_msgs/msg/{name}'))
    store.register(types)
    return store


class BagWriter:
    """A rosbag2 (MCAP storage, metadata.yaml) being written.

    `close()` finalises it (writes metadata.yaml); until then the folder is not a valid bag.
    """

    def __init__(self, path: str | os.PathLike, topics: Mapping[str, str],
                 typestore: Typestore | None = None, storage: str = 'mcap') -> None:
        plugins = {'mcap': StoragePlugin.MCAP, 'sqlite3': StoragePlugin.SQLITE3}
        if storage not in plugins:
            raise ValueError(f'storage={storage!r} is not one of {sorted(plugins)}')
        self.path = Path(path)
        if self.path.exists():
            raise FileExistsError(f'{self.path} exists; rosbag2 needs a new folder')
        self.typestore = typestore or make_typestore()
        unknown = [t for t in topics.values() if t not in self.typestore.fielddefs]
        if unknown:
            raise ValueError(f'unknown message types {unknown}')
        self._writer = Writer(self.path, version=9, storage_plugin=plugins[storage])
        self._writer.open()
        self._connections = {topic: self._writer.add_connection(topic, msgtype,
                                                                typestore=self.typestore)
                             for topic, msgtype in topics.items()}
        self.counts = dict.fromkeys(topics, 0)
        self._closed = False

    def write(self, topic: str, timestamp_ns: int, data: bytes | memoryview) -> None:
        """Append one serialized (CDR) message received at `timestamp_ns`."""
        self._writer.write(self._connections[topic], timestamp_ns, data)
        self.counts[topic] += 1

    def close(self) -> None:
        """Finalise the bag; safe to call twice."""
        if not self._closed:
            self._closed = True
            self._writer.close()


def bag_summary(path: str | os.PathLike) -> dict:
    """Topics, types, message counts and duration of a rosbag2 folder."""
    with Reader(Path(path)) as reader:
        topics = {}
        for conn in reader.connections:
            entry = topics.setdefault(conn.topic, {'type': conn.msgtype, 'count': 0})
            entry['count'] += conn.msgcount
        duration_ns = reader.duration if reader.message_count else 0
        return {
            'path': str(path),
            'messages': reader.message_count,
            'start_ns': reader.start_time if reader.message_count else None,
            'end_ns': reader.end_time if reader.message_count else None,
            'duration_s': duration_ns * 1e-9,
            'topics': dict(sorted(topics.items())),
        }


def read_messages(path: str | os.PathLike, topics: Iterable[str] | None = None,
                  typestore: Typestore | None = None):
    """Yield (topic, receive_time_ns, deserialized message) from a bag, in time order."""
    store = typestore or make_typestore()
    with Reader(Path(path)) as reader:
        wanted = set(topics) if topics is not None else None
        conns = [c for c in reader.connections if wanted is None or c.topic in wanted]
        for conn, timestamp, raw in reader.messages(connections=conns):
            yield conn.topic, timestamp, store.deserialize_cdr(raw, conn.msgtype)
