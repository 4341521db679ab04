"""Running a node: spin until shutdown (Ctrl-C, SIGTERM) or a condition, exit codes.

rclpy's EventsExecutor (``rclpy.experimental``), one instance reused for the whole run, unless
the environment variable NODE_SUPPORT_EXECUTOR=single selects rclpy's SingleThreadedExecutor
(``events``, the default, or unset: EventsExecutor; anything else is refused like a bad
start-up parameter, exit 2). A node's ``main`` can fix its executor (``executor_kind``): the
recorder always spins on the EventsExecutor. The EventsExecutor dispatches from C++ and costs
less than half the CPU per message: the SingleThreadedExecutor rebuilds its wait set in Python
for every callback (`bench/perf.py`; docs/performance.md). In realtime mode that is latency: the
command answering a state arrives about twice as late with the SingleThreadedExecutor
(docs/robot_timing.md).

Teardown: rcl/rmw can hang while a node is destroyed, with either executor (13 of 8000
shutdowns in bench/shutdown_cycles.py: a node that had logged its shutdown still running, its
main thread in ``Node.destroy_node`` with the GIL held). The cause
is not known, so the teardown is bounded (:class:`Teardown`): a node that is told to stop,
stops, with the status it would have had.

Start-up: both executors share DDS discovery, which is where the graph's start-up races
were; readiness is judged where it can be seen (node_support.readiness: the simulator counts
the readers its own writers have matched and handshakes with each publisher of its
subscriptions; cpg_node and the recorder raise ~/ready), and scripts/env.sh's Fast DDS
profile (scripts/fastdds_profile.xml) announces participants every 0.25 s so that the late
pairs meet soon; the checks make it correct, the profile only makes it quick.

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

import faulthandler
import os
import signal
import sys
import threading
import time
import traceback
from collections.abc import Callable, Sequence
from typing import NoReturn

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.signals import SignalHandlerOptions

from node_support.native_deadline import NativeDeadline
from node_support.parameters import ParameterError

#: environment variable naming the executor: 'events' (default) or 'single'
EXECUTOR_ENV = 'NODE_SUPPORT_EXECUTOR'
EXECUTORS = ('events', 'single')
DEFAULT_EXECUTOR = 'events'
EXIT_OK = 0
EXIT_BAD_PARAMETER = 2
EXIT_ERROR = 1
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
    """The executor named by `kind` (default: $NODE_SUPPORT_EXECUTOR, else 'events')."""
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


def spin(nodes: Sequence, until: Callable[[], bool] | None = None,
         stop: StopRequest | None = None, drain: Callable[[], int] | None = None,
         executor_kind: str | None = None) -> None:
    """Process the callbacks of `nodes` (one executor for all) until rclpy shuts down, `stop`
    is set or `until()` is true.

    With `drain` (a count of work done, e.g. messages written), callbacks go on being processed
    after that until the count has stood still for DRAIN_QUIET_S (at most DRAIN_LIMIT_S): what
    was already queued for the node when it was told to stop is not lost. `executor_kind`:
    see :func:`make_executor`."""
    context = nodes[0].context
    executor = make_executor(context, executor_kind)
    for node in nodes:
        executor.add_node(node)
    try:
        while rclpy.ok(context=context) and not stop \
                and not (until is not None and until()):
            executor.spin_once(timeout_sec=0.1)
        if drain is not None:
            _drain(executor, context, drain)
    finally:
        for node in nodes:
            executor.remove_node(node)
        executor.shutdown()


def _drain(executor, context, progress: Callable[[], int]) -> None:
    now = time.monotonic()
    deadline, quiet_since, last = now + DRAIN_LIMIT_S, now, progress()
    while rclpy.ok(context=context) and now < deadline \
            and now - quiet_since < DRAIN_QUIET_S:
        executor.spin_once(timeout_sec=0.02)
        now = time.monotonic()
        count = progress()
        if count != last:
            last, quiet_since = count, now


#: after the spin (and a node's `close()`), destroying the node and shutting rclpy down get this
#: long [s] before the process is ended anyway (see :class:`Teardown`; a clean teardown takes
#: 10-100 ms here)
TEARDOWN_LIMIT_S = 3.0
#: a teardown stuck with the GIL held: the stacks are printed this long after the limit, and
#: the process is ended from C this long after it [s] (see :class:`Teardown`)
STACKS_AFTER_LIMIT_S = 0.3
NATIVE_AFTER_LIMIT_S = 0.5


class Teardown:
    """The end of a node's process, under one deadline: destroy the node, shut rclpy down, exit.

    rcl/rmw can hang while a node is destroyed (about one shutdown in 600 on this machine,
    with either executor, in rclpy's ``destroy_when_not_in_use`` with the GIL held: Fast DDS's
    ``DomainParticipant::set_listener``, as rmw destroys the participant, waits for a discovery
    callback of a departing peer's endpoint that is itself blocked on a lock;
    docs/reliability.md has the stacks). By then nothing
    is left to save: the spin has stopped and the node's data is closed. So the steps run
    under one deadline of `limit_s`: past it, a watchdog thread prints one line,
    ``<node>: teardown stuck in <step> for <limit_s> s; exiting with status <status>``, and
    ends the process with the status it would have had. A hang that holds the GIL (inside
    C++ code, as those did) stops that thread too; then
    faulthandler prints every thread's stack on stderr (STACKS_AFTER_LIMIT_S after the limit)
    and a native deadline (node_support.native_deadline: POSIX timers calling C, no Python)
    prints the same line, ``... holding the GIL; exiting with status <status>``, on stdout and
    ends the process with that status (NATIVE_AFTER_LIMIT_S after the limit). Where those
    timers are missing, faulthandler ends it with status 1 instead. The interpreter's own
    finalisation (collecting what is left of DDS) is not run: after the last step the process
    ends with ``os._exit(status)``, its output flushed.
    """

    def __init__(self, name: str, status: int, limit_s: float):
        self.name, self.status, self.limit_s = name, status, limit_s
        self._finished = threading.Event()
        self._native = NativeDeadline()
        self.step = 'starting'
        native = self._native.arm(limit_s + NATIVE_AFTER_LIMIT_S, status)
        faulthandler.dump_traceback_later(limit_s + STACKS_AFTER_LIMIT_S, exit=not native)
        threading.Thread(target=self._watch, name='teardown-watchdog', daemon=True).start()

    @property
    def step(self) -> str:
        return self._step

    @step.setter
    def step(self, step: str) -> None:
        self._step = step
        self._native.say(f'{self.name}: teardown stuck in {step} for {self.limit_s:g} s, '
                         f'holding the GIL; exiting with status {self.status}')

    def _watch(self) -> None:
        if not self._finished.wait(self.limit_s):
            print(f'{self.name}: teardown stuck in {self.step} for {self.limit_s:g} s; '
                  f'exiting with status {self.status}', file=sys.stderr, flush=True)
            _exit(self.status)

    def run(self, step: str, action: Callable[[], object]) -> None:
        """Run one step; an exception in it is printed in one line and teardown goes on."""
        self.step = step
        try:
            action()
        except Exception as exc:   # the run is over: a failed clean-up must not stop the exit
            print(f'{self.name}: {step} failed: {exc!r}', file=sys.stderr, flush=True)

    def exit(self) -> NoReturn:
        self._finished.set()
        faulthandler.cancel_dump_traceback_later()
        self._native.cancel()
        _exit(self.status)


def _exit(status: int) -> NoReturn:
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            pass
    os._exit(status)


def run_node(make_node: Callable[[], object], name: str, args=None,
             done: Callable[[object], bool] | None = None,
             executor_kind: str | None = None) -> NoReturn:
    """The `main()` of a node: init, build, spin, teardown; ends the process with its status.

    EXIT_OK after SIGINT, SIGTERM or `done(node)`; EXIT_BAD_PARAMETER (after printing the
    reason in one line) when the node rejects a start-up parameter or its files; 1 (after
    the traceback) for an unexpected error. A node with a `drain_progress()` method (the
    recorder: messages written) is drained before it is destroyed (see :func:`spin`); one with
    a `close()` method (the recorder: finalise the bag) has it called before the teardown's
    deadline starts. The rest of the teardown is bounded (see :class:`Teardown`).
    `executor_kind` fixes the executor (default: $NODE_SUPPORT_EXECUTOR, see
    :func:`make_executor`).
    """
    run_nodes([make_node], name, args, done=None if done is None else
              (lambda nodes: done(nodes[0])), executor_kind=executor_kind)


def run_nodes(makers: Sequence[Callable[[], object]], name: str, args=None,
              done: Callable[[list], bool] | None = None,
              executor_kind: str | None = None) -> NoReturn:
    """:func:`run_node` for several nodes in one process on one executor (rclpy's way to
    compose Python nodes): built in the order of `makers`, spun together until a signal or
    `done(nodes)`, each drained, closed and destroyed. A start-up parameter rejected by any of
    them is reported as `<name>: error: ...` (exit 2), after the nodes built so far are
    destroyed."""
    stop = install_stop_handlers()
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    nodes, status = [], EXIT_OK
    try:
        for make_node in makers:
            nodes.append(make_node())
        drains = [node.drain_progress for node in nodes if hasattr(node, 'drain_progress')]
        spin(nodes, until=None if done is None else (lambda: done(nodes)), stop=stop,
             drain=(lambda: sum(d() for d in drains)) if drains else None,
             executor_kind=executor_kind)
        if stop:
            nodes[0].get_logger().info(
                f'{signal.Signals(stop.signal).name} received: shutting down')
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except (ParameterError, FileExistsError) as exc:
        print(f'{name}: error: {exc}', file=sys.stderr)
        status = EXIT_BAD_PARAMETER
    except Exception:
        traceback.print_exc()
        status = EXIT_ERROR
    for sig in STOP_SIGNALS:   # a late second signal must not interrupt the clean-up
        signal.signal(sig, signal.SIG_IGN)
    for node in nodes:
        if hasattr(node, 'close'):
            try:
                node.close()
            except Exception:
                traceback.print_exc()
                status = EXIT_ERROR
    teardown = Teardown(name, status, TEARDOWN_LIMIT_S)
    for node in nodes:
        teardown.run('destroy_node' if len(nodes) == 1 else f'destroy_node of {node.get_name()}',
                     node.destroy_node)
    teardown.run('rclpy shutdown', rclpy.try_shutdown)
    teardown.exit()
