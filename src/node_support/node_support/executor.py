"""Running a node: spin until shutdown (Ctrl-C, SIGTERM) or a condition, exit codes.

rclpy's default single-threaded executor, one instance reused for the whole run. The
experimental EventsExecutor has a lower per-message overhead, but with it the nodes here
neither received their subscriptions in sync mode nor stopped on SIGINT/SIGTERM (seen with
rclpy 7.1.6), so it is not used.
"""
from __future__ import annotations

import sys
from collections.abc import Callable

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor

from node_support.parameters import ParameterError

EXIT_OK = 0
EXIT_BAD_PARAMETER = 2


def spin(node, until: Callable[[], bool] | None = None) -> None:
    """Process `node`'s callbacks until rclpy shuts down or `until()` becomes true."""
    executor = SingleThreadedExecutor(context=node.context)
    executor.add_node(node)
    try:
        while rclpy.ok(context=node.context) and not (until is not None and until()):
            executor.spin_once(timeout_sec=0.1)
    finally:
        executor.remove_node(node)
        executor.shutdown()


def run_node(make_node: Callable[[], object], name: str, args=None,
             done: Callable[[object], bool] | None = None) -> int:
    """The `main()` of a node: init, build, spin, clean shutdown.

    Returns EXIT_OK after Ctrl-C, SIGTERM or `done(node)`; EXIT_BAD_PARAMETER (after
    printing the reason) when the node rejects a start-up parameter or its files.
    """
    rclpy.init(args=args)
    node = None
    try:
        node = make_node()
        spin(node, until=None if done is None else (lambda: done(node)))
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except (ParameterError, FileExistsError) as exc:
        print(f'{name}: error: {exc}', file=sys.stderr)
        return EXIT_BAD_PARAMETER
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return EXIT_OK
