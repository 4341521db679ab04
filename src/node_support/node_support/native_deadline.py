"""A deadline that ends the process with a chosen status even while a thread holds the GIL.

A Python watchdog thread cannot run while C++ code holds the GIL (rclpy's
``Node.destroy_node`` has been seen to spin in ``destroy_when_not_in_use`` that way: Fast DDS's
participant waiting for a discovery callback as rmw destroys it, docs/reliability.md). POSIX
timers with ``SIGEV_THREAD`` notification call a C function in a thread of their own, with one
argument, and need no Python: at the deadline ``puts(message)``, then ``fflush(NULL)``, then
``_exit(status)`` run from such timers (glibc's ``timer_create``, through ctypes). The message
is read when the first timer fires, so it can be changed until then (:meth:`NativeDeadline.
say`). Where ``timer_create`` is missing (not Linux/glibc) :meth:`NativeDeadline.arm` returns
False and the caller keeps its own fallback.
"""
from __future__ import annotations

import ctypes

_SIGEV_THREAD = 2
_CLOCK_MONOTONIC = 1
MESSAGE_BYTES = 512
"""Room for the message (longer ones are cut)."""
STEP_S = 0.02
"""Time between printing the message, flushing the C streams and exiting."""


class _SigVal(ctypes.Union):
    _fields_ = [('sival_int', ctypes.c_int), ('sival_ptr', ctypes.c_void_p)]


class _SigEvent(ctypes.Structure):   # glibc's struct sigevent (64 bytes on 64-bit Linux)
    _fields_ = [('sigev_value', _SigVal), ('sigev_signo', ctypes.c_int),
                ('sigev_notify', ctypes.c_int), ('sigev_notify_function', ctypes.c_void_p),
                ('sigev_notify_attributes', ctypes.c_void_p), ('_pad', ctypes.c_byte * 32)]


class _TimeSpec(ctypes.Structure):
    _fields_ = [('tv_sec', ctypes.c_long), ('tv_nsec', ctypes.c_long)]


class _ITimerSpec(ctypes.Structure):
    _fields_ = [('it_interval', _TimeSpec), ('it_value', _TimeSpec)]


class NativeDeadline:
    """At `after_s` from :meth:`arm`: print the message on stdout, flush, `_exit(status)`."""

    def __init__(self) -> None:
        self._message = ctypes.create_string_buffer(MESSAGE_BYTES)
        self._timers: list[ctypes.c_void_p] = []
        try:
            self._libc = ctypes.CDLL(None, use_errno=True)
            self._libc.timer_create  # noqa: B018 - present on Linux/glibc
        except (OSError, AttributeError):
            self._libc = None

    def say(self, text: str) -> None:
        """The line to print at the deadline (without the newline)."""
        self._message.value = text.encode(errors='replace')[:MESSAGE_BYTES - 1]

    def arm(self, after_s: float, status: int) -> bool:
        """Start the three timers; False (and nothing armed) where they are not available."""
        if self._libc is None:
            return False
        libc = self._libc
        steps = ((libc.puts, None, ctypes.addressof(self._message)),
                 (libc.fflush, None, None),   # fflush(NULL): every C stream
                 (libc._exit, int(status), None))
        for k, (function, number, pointer) in enumerate(steps):
            event = _SigEvent()
            event.sigev_notify = _SIGEV_THREAD
            event.sigev_notify_function = ctypes.cast(function, ctypes.c_void_p).value
            if number is not None:
                event.sigev_value.sival_int = number
            else:
                event.sigev_value.sival_ptr = pointer
            timer = ctypes.c_void_p()
            if libc.timer_create(_CLOCK_MONOTONIC, ctypes.byref(event), ctypes.byref(timer)):
                self.cancel()
                return False
            when = after_s + k * STEP_S
            spec = _ITimerSpec()
            spec.it_value.tv_sec = int(when)
            spec.it_value.tv_nsec = int(round((when - int(when)) * 1e9))
            self._timers.append(timer)
            if libc.timer_settime(timer, 0, ctypes.byref(spec), None):
                self.cancel()
                return False
        return True

    def cancel(self) -> None:
        """Delete the timers armed so far."""
        for timer in self._timers:
            self._libc.timer_delete(timer)
        self._timers.clear()
