"""rosbag2 files of the walking graph: the topics, their types, and writing/reading with rosbags.

Pure: rosbags, mcap and the standard library only, no rclpy. The recorder node feeds
serialized CDR bytes straight from its subscriptions into `BagWriter`, so a message is written
exactly as it was published.

Reading: a bag that cannot be read (missing, not a rosbag2, truncated or corrupt) raises
`BagReadError`, a ValueError whose message is one line, `cannot read BAG: REASON`. A recording
that did not finish (a crashed recorder) leaves an MCAP file without metadata.yaml, index or
footer, which rosbags refuses; `salvage=True` reads such files front to back with mcap's
non-seeking StreamReader instead, up to the first truncated or corrupt record. The recorder
writes its messages in chunks of about 1 MiB, so a crash loses the chunk being filled (and
everything, when the first chunk was never written).
"""
from __future__ import annotations

import contextlib
import os
from collections.abc import Iterable, Iterator, Mapping
from pathlib import Path

from mcap.exceptions import EndOfFile
from mcap.records import Channel, Message, Schema
from mcap.stream_reader import StreamReader
from rosbags.interfaces import (Qos, QosDurability, QosHistory, QosLiveliness, QosReliability,
                                QosTime)
from rosbags.rosbag2 import Reader, ReaderError, StoragePlugin, Writer
from rosbags.typesys import Stores, get_types_from_msg, get_typestore
from rosbags.typesys.store import Typestore

# The topics of the walking graph and their types (the graph's topic contract, README.md).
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
    '/cmd_vel': 'geometry_msgs/msg/Twist',
    '/tf': 'tf2_msgs/msg/TFMessage',
    '/tf_static': 'tf2_msgs/msg/TFMessage',
    '/robot_description': 'std_msgs/msg/String',
}

#: Graph topics nothing in the loop reads, published with every `metrics_period`-th state
#: (biped_sim_node, cpg_node; node_support.messages.METRICS_PERIOD) and the states that matter
#: to a reader (the first, the last, a fall, a reset, a change of the commanded speed); the
#: other topics go with every state.
METRICS_TOPICS = ('/clock', '/ground_truth/odom', '/gait/status', '/tf', '/cpg/state')

#: Graph topics that carry messages only when a user sends some (live speed commands): recorded,
#: but the recorder's readiness does not wait for a publisher of them.
OPTIONAL_TOPICS = ('/cmd_vel',)

#: Graph topics published once at start and kept for late readers (transient_local): the
#: recorder subscribes to them so, and the bag offers them so to `ros2 bag play`.
LATCHED_TOPICS = ('/robot_description', '/tf_static')
_FOREVER = QosTime(9223372036, 854775807)
LATCHED_QOS = Qos(QosHistory.KEEP_LAST, 1, QosReliability.RELIABLE, QosDurability.TRANSIENT_LOCAL,
                  _FOREVER, _FOREVER, QosLiveliness.AUTOMATIC, _FOREVER, False)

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
        self._connections = {
            topic: self._writer.add_connection(
                topic, msgtype, typestore=self.typestore,
                offered_qos_profiles=[LATCHED_QOS] if topic in LATCHED_TOPICS else ())
            for topic, msgtype in topics.items()}
        self.counts = dict.fromkeys(topics, 0)
        self._closed = False

    def write(self, topic: str, timestamp_ns: int, data: bytes | memoryview) -> None:
        """Append one serialized (CDR) message received at `timestamp_ns`."""
        self._writer.write(self._connections[topic], timestamp_ns, data)
        self.counts[topic] += 1

    @property
    def closed(self) -> bool:
        """True once the bag is finalised."""
        return self._closed

    def close(self) -> None:
        """Finalise the bag; safe to call twice."""
        if not self._closed:
            self._closed = True
            self._writer.close()


class BagReadError(ValueError):
    """A bag that cannot be read; str() is one line, `cannot read PATH: REASON`."""

    def __init__(self, path: str | os.PathLike, reason: str):
        super().__init__(f'cannot read {path}: {reason}')
        self.path, self.reason = str(path), reason


SALVAGE_HINT = '--salvage reads what can be read of its MCAP file'


def mcap_files(path: str | os.PathLike) -> list[Path]:
    """The MCAP files of a bag: `path` itself if it is one, else the folder's *.mcap."""
    path = Path(path)
    if path.is_dir():
        return sorted(path.glob('*.mcap'))
    return [path] if path.suffix == '.mcap' and path.is_file() else []


def _one_line(exc: BaseException) -> str:
    return ' '.join(str(exc).split()) or type(exc).__name__


def _read_error(path: str | os.PathLike, exc: Exception) -> BagReadError:
    """`exc`, raised by rosbags while reading the bag at `path`, as a BagReadError."""
    folder = Path(path)
    if not folder.exists():
        return BagReadError(path, 'no such file or folder')
    salvageable = bool(mcap_files(folder))
    if folder.is_dir() and not (folder / 'metadata.yaml').exists():
        if salvageable:
            return BagReadError(path, 'no metadata.yaml: the recording did not finish (the '
                                f'recorder was killed?); {SALVAGE_HINT}')
        return BagReadError(path, 'not a rosbag2 folder (no metadata.yaml, no .mcap file)')
    reason = _one_line(exc).rstrip('.')
    if not isinstance(exc, (ReaderError, OSError)):
        reason = f'corrupt data ({type(exc).__name__}: {reason})'
    if salvageable:
        reason += f' (truncated or corrupt? {SALVAGE_HINT})'
    return BagReadError(path, reason)


@contextlib.contextmanager
def _reading(path: str | os.PathLike):
    """Turn whatever rosbags raises while reading `path` into a one-line BagReadError."""
    try:
        yield
    except BagReadError:
        raise
    except Exception as exc:  # noqa: BLE001 - a corrupt file can fail anywhere in the reader
        raise _read_error(path, exc) from exc


class McapSalvage:
    """What can be read of a bag's MCAP files front to back, without metadata.yaml, index or
    footer (mcap's non-seeking StreamReader); stops in each file at the first truncated or
    corrupt record.

    After `messages()` has run: `topics` {topic: type} of the channels seen, `notes` one line
    per file that ended early (empty when every file was read to its end).
    """

    def __init__(self, path: str | os.PathLike):
        self.files = mcap_files(path)
        if not Path(path).exists():
            raise BagReadError(path, 'no such file or folder')
        if not self.files:
            raise BagReadError(path, 'no .mcap file to salvage (salvaging reads MCAP bags only)')
        self.topics: dict[str, str] = {}
        self.notes: list[str] = []

    def messages(self, topics: Iterable[str] | None = None
                 ) -> Iterator[tuple[str, str, int, bytes]]:
        """Yield (topic, type, receive_time_ns, raw CDR) in file order (the recorder's
        receive order)."""
        wanted = set(topics) if topics is not None else None
        for file in self.files:
            try:
                stream, size = file.open('rb'), file.stat().st_size
            except OSError as exc:
                raise BagReadError(file, exc.strerror or _one_line(exc)) from None
            schemas: dict[int, str] = {}
            channels: dict[int, tuple[str, str]] = {}
            good = 0
            with stream:
                try:
                    for record in StreamReader(stream, validate_crcs=True).records:
                        if isinstance(record, Schema):
                            schemas[record.id] = record.name
                        elif isinstance(record, Channel):
                            channels[record.id] = (record.topic,
                                                   schemas.get(record.schema_id, ''))
                            self.topics.setdefault(*channels[record.id])
                        elif isinstance(record, Message):
                            topic, msgtype = channels[record.channel_id]
                            if wanted is None or topic in wanted:
                                yield topic, msgtype, record.log_time, record.data
                        good = stream.tell()
                except Exception as exc:  # noqa: BLE001 - the damage can be anything
                    why = 'the file ends inside a record' if isinstance(exc, EndOfFile) \
                        else _one_line(exc)
                    self.notes.append(f'{file}: read up to byte {good} of {size}; the rest is '
                                      f'truncated or corrupt ({why})')


def bag_summary(path: str | os.PathLike, salvage: bool = False) -> dict:
    """Topics, types, message counts and duration of a rosbag2 folder (or one .mcap file).

    With `salvage`, read from what McapSalvage recovers, plus 'salvage': its notes.
    """
    if salvage:
        return _salvaged_summary(path)
    with _reading(path), Reader(Path(path)) as reader:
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


def _salvaged_summary(path: str | os.PathLike) -> dict:
    salvage = McapSalvage(path)
    counts: dict[str, int] = {}
    first = last = None
    for topic, _, timestamp, _ in salvage.messages():
        counts[topic] = counts.get(topic, 0) + 1
        first = timestamp if first is None else min(first, timestamp)
        last = timestamp if last is None else max(last, timestamp)
    messages = sum(counts.values())
    # the same conventions as rosbags' reader: end = last + 1 ns, duration = end - start
    return {
        'path': str(path),
        'messages': messages,
        'start_ns': first,
        'end_ns': None if last is None else last + 1,
        'duration_s': 0.0 if last is None else (last + 1 - first) * 1e-9,
        'topics': {topic: {'type': msgtype, 'count': counts.get(topic, 0)}
                   for topic, msgtype in sorted(salvage.topics.items())},
        'salvage': salvage.notes,
    }


def read_raw(path: str | os.PathLike, topics: Iterable[str] | None = None,
             salvage: bool | McapSalvage = False) -> Iterator[tuple[str, str, int, bytes]]:
    """Yield (topic, type, receive_time_ns, raw CDR): from rosbags in time order, or, with
    `salvage` (True or a McapSalvage to collect its notes), in file order."""
    if salvage:
        reader = salvage if isinstance(salvage, McapSalvage) else McapSalvage(path)
        yield from reader.messages(topics)
        return
    with _reading(path), Reader(Path(path)) as reader:
        wanted = set(topics) if topics is not None else None
        conns = [c for c in reader.connections if wanted is None or c.topic in wanted]
        for conn, timestamp, raw in reader.messages(connections=conns):
            yield conn.topic, conn.msgtype, timestamp, raw


def read_messages(path: str | os.PathLike, topics: Iterable[str] | None = None,
                  typestore: Typestore | None = None, salvage: bool = False):
    """Yield (topic, receive_time_ns, deserialized message) from a bag, in time order (file
    order with `salvage`)."""
    store = typestore or make_typestore()
    for topic, msgtype, timestamp, raw in read_raw(path, topics, salvage):
        yield topic, timestamp, deserialize(store, raw, msgtype, path, topic, timestamp)


def deserialize(store: Typestore, raw: bytes, msgtype: str, path: str | os.PathLike,
                topic: str, timestamp: int):
    """One message of the bag at `path`; BagReadError naming it when its bytes are corrupt."""
    try:
        return store.deserialize_cdr(raw, msgtype)
    except Exception as exc:  # noqa: BLE001 - corrupt bytes fail anywhere in the decoder
        raise BagReadError(path, f'corrupt {msgtype or "untyped"} message on {topic} at '
                           f'{timestamp} ns ({_one_line(exc)})') from exc
