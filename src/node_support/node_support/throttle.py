"""Log lines throttled per kind, so a flood of bad messages gives one line every few seconds."""
from __future__ import annotations

import math
import time

THROTTLE_S = 2.0
"""Shortest wall-clock interval between two lines of one kind (s)."""


class ThrottledLog:
    """`error(key, text)` / `warning(key, text)` on `logger`, at most once per `period_s` per
    key. rclpy's own `throttle_duration_sec` is per call site and refuses a call site that
    logs at two severities; here the key names the kind of problem (e.g. 'nan', 'timeout')."""

    def __init__(self, logger, period_s: float = THROTTLE_S) -> None:
        self._logger = logger
        self._period_s = period_s
        self._last: dict[str, float] = {}

    def _due(self, key: str) -> bool:
        now = time.monotonic()
        if now - self._last.get(key, -math.inf) < self._period_s:
            return False
        self._last[key] = now
        return True

    def error(self, key: str, text: str) -> None:
        if self._due(key):
            self._logger.error(text)

    def warning(self, key: str, text: str) -> None:
        if self._due(key):
            self._logger.warning(text)
