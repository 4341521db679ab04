"""Pairing the input messages of one control tick by stamp (sync mode).

In sync mode the simulator publishes every sensor topic of tick t with the same stamp t
and waits for the command that answers them. A consumer must then compute from the
messages of tick t only, whatever order they arrive in; otherwise two runs could pair
different messages and diverge. `StampPairing` keeps the newest message of each input and
says when all of them carry the stamp of the newest primary message.

A lagged input pairs with the primary message `lag` states before instead (the first state's
for the first `lag` states): the controller answering state t with the CPG targets of state
t - 1 while the CPG computes those of t, side by side (a pipelined loop). It keeps a few
messages by stamp, since the one it needs can come before or after newer ones.
"""
from __future__ import annotations

import collections
from collections.abc import Sequence


def stamp_ns(stamp) -> int:
    """A builtin_interfaces/Time as integer nanoseconds (exact, no float rounding)."""
    return stamp.sec * 1_000_000_000 + stamp.nanosec


class StampPairing:
    """Newest message per input; complete when every input has the primary's stamp (a
    lagged input: the stamp of the primary `lag` states before, see the module)."""

    def __init__(self, inputs: Sequence[str], primary: str, lagged: Sequence[str] = (),
                 lag: int = 0) -> None:
        if primary not in inputs:
            raise ValueError(f'primary input {primary!r} is not one of {list(inputs)}')
        if primary in lagged or not set(lagged) <= set(inputs):
            raise ValueError(f'lagged inputs {list(lagged)}: each one of {list(inputs)}, not '
                             'the primary')
        if lag < 0:
            raise ValueError(f'lag={lag}: must be >= 0')
        self.inputs = tuple(inputs)
        self.primary = primary
        self._stamps = dict.fromkeys(self.inputs, -1)
        self._messages = dict.fromkeys(self.inputs)
        self._consumed_ns = -1
        # the last lag + 1 distinct primary stamps, oldest first: [0] is the one lagged
        # inputs pair with; a lagged input's newest messages by stamp
        self._primaries = collections.deque(maxlen=lag + 1)
        self._recent = {name: collections.OrderedDict() for name in (lagged if lag else ())}
        self._keep = 2 * lag + 4

    def put(self, name: str, stamp: int, message) -> bool:
        """Store `message` of input `name` stamped `stamp` [ns]; True if a tick is ready."""
        self._stamps[name] = stamp
        self._messages[name] = message
        if name == self.primary:
            if not self._primaries or self._primaries[-1] != stamp:
                self._primaries.append(stamp)
        elif name in self._recent:
            recent = self._recent[name]
            recent[stamp] = message
            while len(recent) > self._keep:
                recent.popitem(last=False)
        return self.ready()

    def wanted(self, name: str) -> int:
        """The stamp [ns] input `name` must carry for the primary's current tick."""
        if name in self._recent:
            return self._primaries[0] if self._primaries else -1
        return self._stamps[self.primary]

    def _has(self, name: str) -> bool:
        if name in self._recent:
            return self.wanted(name) in self._recent[name]
        return self._stamps[name] == self._stamps[self.primary]

    def ready(self) -> bool:
        """True when all inputs carry the stamp wanted for the primary's tick and that tick
        was not taken yet."""
        tick = self._stamps[self.primary]
        if tick < 0 or tick == self._consumed_ns:
            return False
        if not self._recent:   # every input with the primary's stamp (called per message)
            return all(s == tick for s in self._stamps.values())
        return all(self._has(name) for name in self.inputs)

    def take(self) -> dict:
        """The messages of the ready tick, by input name; marks the tick as consumed."""
        if not self.ready():
            raise RuntimeError('take() called before every input has the primary stamp')
        self._consumed_ns = self._stamps[self.primary]
        messages = dict(self._messages)
        for name, recent in self._recent.items():
            messages[name] = recent[self.wanted(name)]
        return messages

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
        """Inputs without the stamp wanted for the primary's tick (for a warning)."""
        return [n for n in self.inputs if not self._has(n)]
