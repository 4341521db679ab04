"""Start-up readiness: whether the publishers of a node's subscriptions really send to it.

A DDS writer delivers a message only to the readers it has matched *when it publishes*; with
the VOLATILE durability of every topic here, a reader matched later never gets what was
published before. Which side matches first is not fixed. Measured here (Fast DDS 2.14.5, a
reader process started 1 s before three writer processes, 36 runs, 108 reader-writer pairs): in
30 pairs the writer's ``get_subscription_count()`` reached 1 between 62 and 203 ms *after* the
reader's ``get_publisher_count()``. With Fast DDS's default 3 s announcement period 15 of the
54 reader matches came only at about 3.5 s, with scripts/fastdds_profile.xml's 0.25 s none;
the writer's lag was the same with both. So a subscription's publisher count does not say that
the publisher sends to it yet; only the writer's own process can see that, and the nodes that
publish cannot all be changed (a user's controller, a robot's driver).

:class:`PublisherHandshake` closes that gap from the reader's side, with a service call. Fast
DDS announces a participant's readers (SEDP DATA(r)) over one reliable writer, in the order
they were created, and every remote participant processes them in that order, matching its
own writers as it goes. A client created after the subscriptions announces its reply reader
after them; a reply to it from node N can only come once N's participant has matched that reply
reader, so it has matched every subscription announced before it too: N's existing writers on
those topics send to them, and writers N creates later are matched when created. The call is
``get_parameters`` with no names, a service every rclpy and rclcpp node has (unless started
with parameter services off). A request that gets no answer (the reply is dropped while the
client's reply reader is not matched) is sent again every ``retry_s``.

In the 20 of those runs that ran the handshake too, it said ready 3 to 97 ms after the last
of the three writers had matched, never before.

Ready means, for each topic: at least `min_publishers` matched publishers (reader side), every
publisher on the graph belongs to a known node, and each of those nodes (other than this one)
answered a request.

The writer's side, where the writer's node can be changed, is simpler: its own
``get_subscription_count()`` is exact (:func:`writers_matched`). :func:`announce_ready` creates
the latched ``~/ready`` (std_msgs/Empty) that a node raises once its condition holds, for a
simulator's ``wait_for_topics`` (``/<node>/ready:0``): recorder_node (every recorded topic
reaches it) and cpg_node (its writers have matched the readers named in `ready_when_matched`).
"""
from __future__ import annotations

import time

from rcl_interfaces.srv import GetParameters

#: node name rmw reports for an endpoint whose node is not known (yet)
UNKNOWN_NODE = '_NODE_NAME_UNKNOWN_'


def parse_topic_counts(entries, parameter: str) -> list[tuple[str, int]]:
    """`/topic` or `/topic:N` (N >= 0, default 1) entries as (topic, N); ValueError naming
    `parameter` and the entry otherwise."""
    parsed = []
    for entry in entries:
        topic, _, count = str(entry).partition(':')
        if not topic.startswith('/') or (count and not count.isdigit()):
            raise ValueError(f'{parameter} entry {entry!r}: expected /topic or /topic:N '
                             '(N >= 0)')
        parsed.append((topic, int(count or 1)))
    return parsed


def writers_matched(publishers) -> bool:
    """Whether each (publisher, N) has matched at least N readers (the writer's own count)."""
    return all(publisher.get_subscription_count() >= count for publisher, count in publishers)


def announce_ready(node):
    """Create ``~/ready`` (std_msgs/Empty, reliable, transient local, depth 1) and publish once.

    Its existence on the graph is the signal (``wait_for_topics`` entry ``/<node>/ready:0``);
    the one latched message is for a listener that wants a message."""
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
    from std_msgs.msg import Empty
    latched = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                         reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
    publisher = node.create_publisher(Empty, '~/ready', latched)
    publisher.publish(Empty())
    return publisher


def node_path(namespace: str, name: str) -> str:
    """'/ns/name' (or '/name' in the root namespace)."""
    return f"{namespace.rstrip('/')}/{name}"


class PublisherHandshake:
    """Tracks whether the publishers of some subscriptions of `node` send to them.

    `subscriptions`: {topic: (subscription, min_publishers)}. Create it after those
    subscriptions (it creates its service clients lazily, in :meth:`check`, so any time after
    them is fine) and call :meth:`check` from a timer of the node until it returns True.
    """

    def __init__(self, node, subscriptions: dict, retry_s: float = 0.5) -> None:
        self.node = node
        self.subscriptions = dict(subscriptions)
        self.retry_s = retry_s
        self._self = node_path(node.get_namespace(), node.get_name())
        self._clients: dict[str, object] = {}
        self._sent: dict[str, tuple[float, list]] = {}   # node -> (last send, futures)
        self.answered: set[str] = set()
        self.waiting: list[str] = []                      # why not ready, for a log line

    def publisher_nodes(self, topic: str) -> list[str] | None:
        """Nodes publishing `topic` (None while one of them is not known by name yet)."""
        nodes = []
        for info in self.node.get_publishers_info_by_topic(topic):
            if not info.node_name or info.node_name == UNKNOWN_NODE:
                return None
            nodes.append(node_path(info.node_namespace, info.node_name))
        return nodes

    def check(self) -> bool:
        """True once every topic's publishers answered; sends the requests that are due."""
        waiting, pending = [], set()
        for topic, (subscription, min_publishers) in self.subscriptions.items():
            matched = subscription.get_publisher_count()
            nodes = self.publisher_nodes(topic)
            if matched < min_publishers or nodes is None or len(nodes) < min_publishers:
                waiting.append(f'{topic}: {matched} of {min_publishers} publishers matched')
                continue
            pending.update(n for n in nodes if n != self._self and n not in self.answered)
        for name in sorted(pending):
            if self._poll(name):
                pending.discard(name)
        if pending:
            waiting.append(f'no answer yet from {sorted(pending)}')
        self.waiting = waiting
        return not waiting

    def _poll(self, name: str) -> bool:
        """Whether `name` has answered; (re)sends the request when due."""
        sent_at, futures = self._sent.get(name, (-1e9, []))
        if any(f.done() and f.exception() is None for f in futures):
            self.answered.add(name)
            for client_future in futures:
                client_future.cancel()
            self.node.destroy_client(self._clients.pop(name))
            del self._sent[name]
            return True
        client = self._clients.get(name)
        if client is None:
            client = self._clients[name] = self.node.create_client(
                GetParameters, f'{name}/get_parameters')
        now = time.monotonic()
        if client.service_is_ready() and now - sent_at >= self.retry_s:
            futures.append(client.call_async(GetParameters.Request()))
            self._sent[name] = (now, futures)
        return False

    def close(self) -> None:
        """Destroy the clients still open."""
        for client in self._clients.values():
            self.node.destroy_client(client)
        self._clients.clear()
        self._sent.clear()
