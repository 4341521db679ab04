"""Read-only copies of a CPG's internal state for the state message, without allocation."""
from __future__ import annotations

import numpy as np


class ReadOnlyExports:
    """`exports(key, values)` copies `values` into the buffer kept for `key` and returns it
    read-only; the next call with that key overwrites it (copy to keep a value)."""

    def __init__(self, size: int) -> None:
        self._size = size
        self._buffers: dict[str, np.ndarray] = {}

    def __call__(self, key: str, values) -> np.ndarray:
        buffer = self._buffers.get(key)
        if buffer is None:
            buffer = self._buffers[key] = np.zeros(self._size)
        buffer.flags.writeable = True
        buffer[:] = values
        buffer.flags.writeable = False
        return buffer
