"""Pairing the input messages of one control tick by stamp (sync mode).

In sync mode the simulator publishes every sensor topic of tick t with the same stamp t
and waits for the command that answers them. A consumer must then compute from the
messages of tick t only, whatever order they arrive in; otherwise two runs could pair
different messages and diverge. `StampPairing` keeps the newest message of each input and
says when all of them carry the stamp of the newest primary message.
"""
from __future__ import annotations

from collections.abc import Sequence


def stamp_ns(stamp) -> int:
    """A builtin_interfaces/Time as integer nanoseconds (exact, no float rounding)."""
    return stamp.sec * 1_000_000_000 + stamp.nanosec


class StampPairing:
    """Newest message per input; complete when every input has the primary's stamp."""

    def __init__(self, inputs: Sequence[str], primary: str) -> None:
        if primary not in inputs:
            raise ValueError(f'primary input {primary!r} is not one of {list(inputs)}')
        self.inputs = tuple(inputs)
        self.primary = primary
        self._stamps = dict.fromkeys(self.inputs, -1)
        self._messages = dict.fromkeys(self.inputs)
        self._consumed_ns = -1

    def put(self, name: str, stamp: int, message) -> bool:
        """Store `message` of input `name` stamped `stamp` [ns]; True if a tick is ready."""
        self._stamps[name] = stamp
        self._messages[name] = message
        return self.ready()

    def ready(self) -> bool:
        """True when all inputs carry the primary's stamp and that tick was not taken yet."""
        tick = self._stamps[self.primary]
        if tick < 0 or tick == self._consumed_ns:
            return False
        return all(s == tick for s in self._stamps.values())

    def take(self) -> dict:
        """The messages of the ready tick, by input name; marks the tick as consumed."""
        if not self.ready():
            raise RuntimeError('take() called before every input has the primary stamp')
        self._consumed_ns = self._stamps[self.primary]
        return dict(self._messages)

    def skip(self) -> None:
        """Mark the primary's current tick as answered without taking it (e.g. timed out)."""
        self._consumed_ns = self._stamps[self.primary]

    def latest(self, name: str):
        """The newest message of input `name` (None before the first)."""
        return self._messages[name]

    def stamp(self, name: str) -> int:
        """Stamp [ns] of the newest message of input `name` (-1 before the first)."""
        return self._stamps[name]

    def missing(self) -> list[str]:
        """Inputs whose newest stamp differs from the primary's (for a warning)."""
        tick = self._stamps[self.primary]
        return [n for n in self.inputs if self._stamps[n] != tick]
