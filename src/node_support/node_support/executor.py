"""Running a node: spin until shutdown (Ctrl-C, SIGTERM) or a condition, exit codes.

rclpy's default single-threaded executor, one instance reused for the whole run, unless the
environment variable NODE_SUPPORT_EXECUTOR=events selects rclpy's experimental
EventsExecutor (``single``, the default, or unset: SingleThreadedExecutor; anything else is
refused like a bad start-up parameter, exit 2). The EventsExecutor costs much less per
message (the sync graph at 0.56 x real time against 0.30 x, 2.38 ms of CPU per tick in all
against 5.56), but it is not the default, because the graph tests then fail now and then
(test_killed_controller_restarts_and_the_run_completes: 1 of 10 runs, and a batch run with
-x failed its first; one full suite: one test_walk failure). Measured 2026-12-13 (rclpy 7.1.6,
Fast DDS 2.14.5), the cause is not an EventsExecutor bug. It is DDS discovery at start-up,
which both executors share:

- rclpy's EventsExecutor timers fire (the simulator logged `graph ready` in each of 30
  three-node starts and in every failed test), so the loop does start.
- A participant that was already running (the test's driver node, or the recorder under
  scripts/walk) often sees the nodes started after it only about 3.5 s after it was
  created itself, however early they came up. Fast DDS's periodic participant announcement
  (every 3 s by default) completes the match; the first announcements do not. The delay is
  the same with both executors, and it also happens with no loop running and with the UDP
  transport only. With a 0.25 s announcement period on every participant it falls to
  about 0.25 s.
- The simulator's readiness check (`wait_for_topics`) sees only its own side of the graph:
  its subscriber counts say nothing about whether the cpg's and the controller's writers
  have matched the recorder's or the test's readers. A faster loop just runs further
  before the late pairs match: test_killed_controller runs 2 s of sim time, which the
  EventsExecutor got through before the test's /clock listener had matched the simulator
  (the simulator log shows `duration reached`); a scripts/walk bag lost the first 987
  /cpg/joint_targets, /cpg/state and commands while every simulator topic was complete.
  With /clock added to that test's wait_for_topics (a copy of the test), 10 of 10 passed with
  the EventsExecutor. The same race with the default executor may be what lost the 741 CPG
  targets once (commit 906bd33; not reproduced).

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
from collections.abc import Callable

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.signals import SignalHandlerOptions

from node_support.parameters import ParameterError

#: environment variable naming the executor: 'single' (default) or 'events'
EXECUTOR_ENV = 'NODE_SUPPORT_EXECUTOR'
EXECUTORS = ('single', 'events')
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
        kind = os.environ.get(EXECUTOR_ENV, '') or 'single'
    if kind == 'single':
        return SingleThreadedExecutor(context=context)
    if kind == 'events':
        from rclpy.experimental import EventsExecutor
        return EventsExecutor(context=context)
    raise ParameterError(f'{EXECUTOR_ENV}={kind!r}: expected one of {list(EXECUTORS)}')


def spin(node, until: Callable[[], bool] | None = None, stop: StopRequest | None = None
         ) -> None:
    """Process `node`'s callbacks until rclpy shuts down, `stop` is set or `until()` is true."""
    executor = make_executor(node.context)
    executor.add_node(node)
    try:
        while rclpy.ok(context=node.context) and not stop \
                and not (until is not None and until()):
            executor.spin_once(timeout_sec=0.1)
    finally:
        executor.remove_node(node)
        executor.shutdown()


def run_node(make_node: Callable[[], object], name: str, args=None,
             done: Callable[[object], bool] | None = None) -> int:
    """The `main()` of a node: init, build, spin, clean shutdown; returns the exit code.

    EXIT_OK after SIGINT, SIGTERM or `done(node)`; EXIT_BAD_PARAMETER (after printing the
    reason in one line) when the node rejects a start-up parameter or its files.
    """
    stop = install_stop_handlers()
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    node = None
    try:
        node = make_node()
        spin(node, until=None if done is None else (lambda: done(node)), stop=stop)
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
