"""Running a node: spin until shutdown (Ctrl-C, SIGTERM) or a condition, exit codes.

rclpy's default single-threaded executor, one instance reused for the whole run. The
experimental EventsExecutor has a much lower per-message overhead (measured here: the sync
graph at 0.56 x real time against about 0.25 x, a JointState round trip between two processes
226 us against 1200 us), but with it the loop sometimes never starts: in 1 of 5 runs of
test_killed_controller_restarts_and_the_run_completes, and in 2 of 3 full-suite runs (one graph
test each), the simulator never saw the graph ready within 120 s; 6 of 6 passed with this
executor (rclpy 7.1.6, 2026-12-13). So it is not used until that is understood.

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

import signal
import sys
from collections.abc import Callable

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.signals import SignalHandlerOptions

from node_support.parameters import ParameterError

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


def spin(node, until: Callable[[], bool] | None = None, stop: StopRequest | None = None
         ) -> None:
    """Process `node`'s callbacks until rclpy shuts down, `stop` is set or `until()` is true."""
    executor = SingleThreadedExecutor(context=node.context)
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
