"""Spinning a node until rclpy shuts down (Ctrl-C, SIGTERM) or a condition holds.

rclpy's default single-threaded executor. The experimental EventsExecutor has a lower
per-message overhead, but with it the nodes here neither received their subscriptions in
sync mode nor stopped on SIGINT/SIGTERM (seen with rclpy 7.1.6), so it is not used.
"""
from __future__ import annotations

from collections.abc import Callable

import rclpy
from rclpy.executors import SingleThreadedExecutor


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
