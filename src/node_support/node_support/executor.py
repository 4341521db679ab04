"""Running a node: spin until shutdown (Ctrl-C, SIGTERM) or a condition, exit codes.

rclpy's SingleThreadedExecutor, one instance reused for the whole run, unless the environment
variable NODE_SUPPORT_EXECUTOR=events selects rclpy's experimental EventsExecutor (``single``,
the default, or unset: SingleThreadedExecutor; anything else is refused like a bad start-up
parameter, exit 2). The EventsExecutor costs much less per message: the three-node sync graph
ran at 0.84 x real time against 0.45 x, 1.59 ms of CPU per tick in all against 3.65
(`bench/perf.py` on this 2-core machine, 2026-12-13; see the top-level README, Performance).

It is opt-in because of a shutdown hang seen once with it: in a fresh-clone CI run
(2026-12-13 13:00 UTC, test_every_idle_node_exits_0_on_sigint_and_the_bag_is_finalised) an idle
cpg_node logged "SIGINT received: shutting down", i.e. its spin loop and the executor's
shutdown had returned, and was still running 30 s later, in destroy_node or rclpy's shutdown.
Seen once more in 140 standalone start-SIGINT cycles of the four idle nodes (biped_sim_node
that time; a py-spy dump: the main thread holds the GIL and spins in Node.destroy_node, in
`destroy_when_not_in_use()`, i.e. in rcl/rmw/Fast DDS tearing the node down, after every
publisher, subscription and timer had been destroyed), and not in 880 other cycles (120 on
2026-12-13 morning, 540 idle and 200 with two CPU burners that afternoon) nor in 36 runs of
that test. Its cause is not known; no such hang has been seen with the SingleThreadedExecutor.
A node that does not stop on Ctrl-C is a safety defect, so the default is the executor without
it until the hang is understood.

Until 2026-12-13 graph tests also failed now and then with it at start-up. The cause was
DDS discovery at start-up, which both executors share, not the executor: a participant running
before the others (a test's node, the recorder) often met them only at Fast DDS's periodic
participant announcement, about 3.5 s after it started, and the simulator's readiness check saw
only its own side of the graph, so a faster loop ran further before the late pairs matched (a
2 s test run ended before the test heard /clock; a bag lacked the first 987 CPG targets). Two
changes removed the race rather than its timing, and with them the EventsExecutor became the
default for a few hours (until the shutdown hang above):

- readiness is judged where it can be seen: biped_sim_node counts the readers its own writers
  have matched, and for the topics it subscribes to it waits until each publishing node has
  answered a service call (node_support.readiness.PublisherHandshake, which says why that
  proves the publisher sends to it); the recorder does the same for every topic it records and
  then creates ~/ready, cpg_node creates ~/ready once its writers have matched the readers
  named in `ready_when_matched`, and scripts/walk's simulator waits for both; tests put the
  topics they listen to in the simulator's wait;
- scripts/env.sh exports a Fast DDS profile (scripts/fastdds_profile.xml) with a 0.25 s
  participant announcement period, so the late pairs meet within about 0.25 s; it only makes
  the wait shorter, the checks above make it correct.

With both, test_killed_controller_restarts_and_the_run_completes passed 20 of 20 in each of
three batches, test_reliability.py twice, test_walk.py three times, the full suite and a
fresh-clone CI run, all with the EventsExecutor (2026-12-13).

Signals: rclpy's own SIGINT/SIGTERM handlers shut the context down from the signal handler
while the spin loop or a callback may still be using it (a publisher's context turns invalid
mid-callback, the next wait set cannot be built): an RCLError, a traceback and exit status 1,
in about half the runs here. So `run_node` installs no rclpy handler; its own Python handlers
only set a flag, the spin loop sees it within one `spin_once` timeout (0.1 s) and the node is
destroyed and rclpy shut down in order, from the main thread. A second signal while stopping
is ignored (the shutdown is already under way).

Exit codes of every node's `main()`:

- 0 (EXIT_OK): a requested shutdown (SIGINT, SIGTERM, Ctrl-C) or the node's own end (e.g.
  biped_sim_node's `duration`), the ROS convention;
- 2 (EXIT_BAD_PARAMETER): a start-up parameter (or a file it names) was rejected; one line
  `<node>: error: <reason>` on stderr names the parameter, the value and the allowed range;
- 1: an unexpected error (Python's own status for an uncaught exception, with its traceback).
"""
from __future__ import annotations

import os
import signal
import sys
import time
from collections.abc import Callable

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.signals import SignalHandlerOptions

from node_support.parameters import ParameterError

#: environment variable naming the executor: 'single' (default) or 'events'
EXECUTOR_ENV = 'NODE_SUPPORT_EXECUTOR'
EXECUTORS = ('events', 'single')
DEFAULT_EXECUTOR = 'single'
EXIT_OK = 0
EXIT_BAD_PARAMETER = 2
STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


class StopRequest:
    """Set by SIGINT/SIGTERM (see :func:`install_stop_handlers`); read by the spin loop."""

    def __init__(self) -> None:
        self.signal: int | None = None

    def __bool__(self) -> bool:
        return self.signal is not None

    def handler(self, signum, frame) -> None:
        if self.signal is None:
            self.signal = signum


def install_stop_handlers() -> StopRequest:
    """Python handlers for SIGINT and SIGTERM that only record the request."""
    stop = StopRequest()
    for sig in STOP_SIGNALS:
        signal.signal(sig, stop.handler)
    return stop


def make_executor(context, kind: str | None = None):
    """The executor named by `kind` (default: $NODE_SUPPORT_EXECUTOR, else 'single')."""
    if kind is None:
        kind = os.environ.get(EXECUTOR_ENV, '') or DEFAULT_EXECUTOR
    if kind == 'single':
        return SingleThreadedExecutor(context=context)
    if kind == 'events':
        from rclpy.experimental import EventsExecutor
        return EventsExecutor(context=context)
    raise ParameterError(f'{EXECUTOR_ENV}={kind!r}: expected one of {list(EXECUTORS)}')


#: draining after a stop: done once `progress()` has not changed for DRAIN_QUIET_S, or after
#: DRAIN_LIMIT_S in all
DRAIN_QUIET_S = 0.5
DRAIN_LIMIT_S = 20.0


def spin(node, until: Callable[[], bool] | None = None, stop: StopRequest | None = None,
         drain: Callable[[], int] | None = None) -> None:
    """Process `node`'s callbacks until rclpy shuts down, `stop` is set or `until()` is true.

    With `drain` (a count of work done, e.g. messages written), callbacks go on being processed
    after that until the count has stood still for DRAIN_QUIET_S (at most DRAIN_LIMIT_S): what
    was already queued for the node when it was told to stop is not lost."""
    executor = make_executor(node.context)
    executor.add_node(node)
    try:
        while rclpy.ok(context=node.context) and not stop \
                and not (until is not None and until()):
            executor.spin_once(timeout_sec=0.1)
        if drain is not None:
            _drain(executor, node, drain)
    finally:
        executor.remove_node(node)
        executor.shutdown()


def _drain(executor, node, progress: Callable[[], int]) -> None:
    now = time.monotonic()
    deadline, quiet_since, last = now + DRAIN_LIMIT_S, now, progress()
    while rclpy.ok(context=node.context) and now < deadline \
            and now - quiet_since < DRAIN_QUIET_S:
        executor.spin_once(timeout_sec=0.02)
        now = time.monotonic()
        count = progress()
        if count != last:
            last, quiet_since = count, now


def run_node(make_node: Callable[[], object], name: str, args=None,
             done: Callable[[object], bool] | None = None) -> int:
    """The `main()` of a node: init, build, spin, clean shutdown; returns the exit code.

    EXIT_OK after SIGINT, SIGTERM or `done(node)`; EXIT_BAD_PARAMETER (after printing the
    reason in one line) when the node rejects a start-up parameter or its files. A node with a
    `drain_progress()` method (the recorder: messages written) is drained before it is
    destroyed (see :func:`spin`).
    """
    stop = install_stop_handlers()
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    node = None
    try:
        node = make_node()
        spin(node, until=None if done is None else (lambda: done(node)), stop=stop,
             drain=getattr(node, 'drain_progress', None))
        if stop:
            node.get_logger().info(
                f'{signal.Signals(stop.signal).name} received: shutting down')
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except (ParameterError, FileExistsError) as exc:
        print(f'{name}: error: {exc}', file=sys.stderr)
        return EXIT_BAD_PARAMETER
    finally:
        for sig in STOP_SIGNALS:   # a late second signal must not interrupt the clean-up
            signal.signal(sig, signal.SIG_IGN)
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return EXIT_OK
