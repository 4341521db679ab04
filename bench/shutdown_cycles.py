#!/usr/bin/env python3
"""Start-and-SIGINT cycles of the four nodes: does every node exit, and how fast?

    source scripts/env.sh
    python bench/shutdown_cycles.py [--cycles 2000] [--modes sync,realtime]
                                    [--executors events,single] [--limit-s 10]
                                    [--stacks-after-s S] [--domain-id N] [--out DIR]

Each cycle starts recorder_node, cpg_node, posture_controller_node and biped_sim_node (through
scripts/run, as scripts/walk does; the next mode and executor of the lists in turn, the
executor by NODE_SUPPORT_EXECUTOR, which the recorder ignores: it always spins on the
EventsExecutor), waits until the simulator logs that it steps (the loop is running and the
recorder records), lets it run a random 0-0.5 s, sends SIGINT to all four at once and times
each exit. A node still running --limit-s after the signal is killed and counted as hung.
Prints a progress line every 50 cycles, then per node the exit statuses, the worst and the
99th-percentile exit time, the count of deadline exits (the node's teardown hit
node_support.executor's deadline: a `teardown stuck in ...` line) and of hangs. Ctrl-C stops
after the cycle in progress and prints the table for the cycles done. With --stacks-after-s S
a node still running S s after the signal is stopped (SIGSTOP), gdb writes every thread's native
stack into gdb_<node>.txt in the cycle's log folder, and the node is let go on (SIGCONT): what
a stuck teardown is doing, before its deadline ends it (docs/reliability.md).

Exit status: 0 when every node of every cycle exited 0 within the limit (a deadline exit is
such an exit: counted and its logs kept, not a failure); 1 otherwise; 2 for bad arguments.
Not a test: a cycle takes about 2.4 s of wall time on 2 cores (2000 cycles: about 80 min).
Discovery stays on this machine (ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST) in a domain of this
run's own.
"""
from __future__ import annotations

import collections
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from gait_tools.walk_options import check_out
from node_support.cli import ArgumentParser, integer, names, number

ROOT = Path(__file__).resolve().parents[1]
RUN = str(ROOT / 'scripts' / 'run')
NODES = {
    'recorder_node': ('gait_tools', 'recorder_node'),
    'cpg_node': ('cpg_generator', 'cpg_node'),
    'posture_controller_node': ('posture_controller', 'posture_controller_node'),
    'biped_sim_node': ('biped_sim', 'biped_sim_node'),
}
STEPPING = 'graph ready; stepping'
DEADLINE_LINE = 'teardown stuck in'
START_LIMIT_S = 60.0
MODES = ('sync', 'realtime')
EXECUTORS = ('events', 'single')


def node_args(name: str, mode: str, bag: Path) -> list[str]:
    if name == 'recorder_node':
        return ['-p', f'output:={bag}']
    args = ['-p', f'mode:={mode}']
    if name == 'biped_sim_node':
        args += ['-p', "wait_for_topics:=['/joint_states', '/effort_controller/commands', "
                 "'/recorder_node/ready:0']"]
    return args


def native_stacks(pid: int, out: Path) -> None:
    """Every thread's native stack of process `pid` into `out` (gdb, the process stopped
    meanwhile)."""
    os.kill(pid, signal.SIGSTOP)
    try:
        with open(out, 'w') as stream:
            subprocess.run(['gdb', '-p', str(pid), '-batch', '-ex', 'info threads',
                            '-ex', 'thread apply all bt'], stdout=stream,
                           stderr=subprocess.STDOUT, timeout=120)
    finally:
        os.kill(pid, signal.SIGCONT)


def cycle(k: int, mode: str, executor: str, env: dict, work: Path, limit_s: float,
          rng: random.Random, stacks_after_s: float | None = None) -> dict:
    """One start-and-SIGINT cycle; returns {node: (status or None if hung, exit time [s],
    deadline exit)} and whether the loop started."""
    env = dict(env, NODE_SUPPORT_EXECUTOR=executor)
    folder = work / f'cycle{k}'
    folder.mkdir()
    procs, logs = {}, {}
    for name, (package, executable) in NODES.items():
        logs[name] = folder / f'{name}.log'
        with open(logs[name], 'w') as log:
            procs[name] = subprocess.Popen(
                [RUN, package, executable, '--ros-args',
                 *node_args(name, mode, folder / 'bag')],
                env=env, stdout=log, stderr=subprocess.STDOUT, cwd=ROOT)
    started = False
    give_up = time.monotonic() + START_LIMIT_S
    while time.monotonic() < give_up and all(p.poll() is None for p in procs.values()):
        if STEPPING in logs['biped_sim_node'].read_text(errors='replace'):
            started = True
            break
        time.sleep(0.05)
    time.sleep(rng.uniform(0.0, 0.5))
    sent = time.monotonic()
    for proc in procs.values():
        if proc.poll() is None:
            proc.send_signal(signal.SIGINT)
    results = {}
    pending = dict(procs)
    dumped = set()
    while pending and time.monotonic() - sent < limit_s:
        for name, proc in list(pending.items()):
            if proc.poll() is not None:
                results[name] = [proc.returncode, time.monotonic() - sent]
                del pending[name]
            elif (stacks_after_s is not None and name not in dumped
                  and time.monotonic() - sent > stacks_after_s):
                dumped.add(name)   # its exit time then includes the dump
                native_stacks(proc.pid, folder / f'gdb_{name}.txt')
        time.sleep(0.005)
    for name, proc in pending.items():
        proc.kill()
        proc.wait()
        results[name] = [None, limit_s]
    for name, result in results.items():
        result.append(DEADLINE_LINE in logs[name].read_text(errors='replace'))
    clean = started and not dumped and all(status == 0 and not deadline
                            for status, _, deadline in results.values())   # logs kept else
    if clean:
        shutil.rmtree(folder)
    return {'results': results, 'started': started, 'folder': folder, 'dumped': sorted(dumped)}


def table(records: list[dict]) -> list[str]:
    lines = [f'{len(records)} cycles; loop started in '
             f'{sum(r["started"] for r in records)} of them',
             '| node | exit statuses | worst exit | p99 exit | deadline exits | hung |',
             '|---|---|---|---|---|---|']
    for name in NODES:
        statuses = collections.Counter(r['results'][name][0] for r in records)
        times = np.array([r['results'][name][1] for r in records])
        deadline = sum(r['results'][name][2] for r in records)
        hung = statuses.get(None, 0)
        text = ', '.join(f'{s}: {n}' for s, n in sorted(statuses.items(), key=str)
                         if s is not None)
        lines.append(f'| {name} | {text} | {times.max():.2f} s | '
                     f'{np.percentile(times, 99):.2f} s | {deadline} | {hung} |')
    return lines


def main(argv=None) -> int:
    parser = ArgumentParser(prog='shutdown_cycles', description=__doc__.split('\n')[0])
    parser.add_argument('--cycles', type=integer(1, 100000), default=2000)
    parser.add_argument('--modes', type=names(MODES), default='sync,realtime')
    parser.add_argument('--executors', type=names(EXECUTORS), default='events,single')
    parser.add_argument('--limit-s', type=number(0.0, unit='s', low_open=True), default=10.0,
                        help='a node still running this long after SIGINT is hung (10)')
    parser.add_argument('--stacks-after-s', type=number(0.0, unit='s', low_open=True),
                        default=None,
                        help='dump the native stacks (gdb) of a node still running this long '
                             'after SIGINT (none)')
    parser.add_argument('--domain-id', type=integer(1, 101), default=60 + os.getpid() % 40)
    parser.add_argument('--seed', type=int, default=0)
    parser.add_argument('--out', default=None, help='keep the logs of failed cycles here')
    args = parser.parse_args(argv)
    modes, executors = args.modes, args.executors
    if args.stacks_after_s is not None and not args.stacks_after_s < args.limit_s:
        parser.error(f'argument --stacks-after-s: {args.stacks_after_s:g} s is not below '
                     f'--limit-s {args.limit_s:g} s')
    if args.stacks_after_s is not None and shutil.which('gdb') is None:
        parser.error('--stacks-after-s needs gdb on the PATH')
    if args.out:   # a folder this can make and write in (scripts/walk's check of its --out)
        try:
            check_out(Path(args.out), False, 0.0)
        except ValueError as exc:
            parser.error(str(exc))
    env = dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST',
               ROS_DOMAIN_ID=str(args.domain_id), PYTHONUNBUFFERED='1')
    work = Path(args.out) if args.out else Path(tempfile.mkdtemp(prefix='shutdown_cycles_'))
    work.mkdir(parents=True, exist_ok=True)
    print(f'ROS_DOMAIN_ID={args.domain_id} ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST; '
          f'{args.cycles} cycles over modes {modes} x executors {executors}; logs of failed '
          f'cycles in {work}', flush=True)
    rng = random.Random(args.seed)
    configs = [(m, e) for m in modes for e in executors]
    records = []
    start = time.monotonic()
    stop = []
    signal.signal(signal.SIGINT, lambda *_: stop.append(True))
    for k in range(args.cycles):
        if stop:
            print('shutdown_cycles: interrupted; the cycles done so far:', flush=True)
            break
        mode, executor = configs[k % len(configs)]
        record = cycle(k, mode, executor, env, work, args.limit_s, rng, args.stacks_after_s)
        record['config'] = (mode, executor)
        records.append(record)
        if not record['started'] or record['dumped'] \
                or any(s != 0 or d for s, _, d in record['results'].values()):
            # a failure, a teardown that hit its deadline or a stack dump (reported, kept)
            print(f'cycle {k} ({mode}, {executor}): started={record["started"]} '
                  + ' '.join(f'{n}={s}/{t:.2f}s{"/deadline" if d else ""}'
                             for n, (s, t, d) in record['results'].items())
                  + (f'; native stacks of {", ".join(record["dumped"])}' if record['dumped']
                     else '') + f'; logs in {record["folder"]}', flush=True)
        if (k + 1) % 50 == 0:
            worst = max(t for r in records for _, t, _ in r['results'].values())
            print(f'[{k + 1}/{args.cycles}] {time.monotonic() - start:.0f} s, worst exit so far '
                  f'{worst:.2f} s', flush=True)
    if not records:
        return 1
    print('\n'.join(table(records)))
    for config in configs:
        subset = [r for r in records if r['config'] == config]
        if subset:
            worst = max(t for r in subset for _, t, _ in r['results'].values())
            print(f'{config[0]}, {config[1]}: {len(subset)} cycles, worst exit {worst:.2f} s')
    ok = all(r['started'] and all(s == 0 for s, _, _ in r['results'].values())
             for r in records)
    if not args.out and not any(True for _ in work.iterdir()):
        shutil.rmtree(work, ignore_errors=True)
    return 0 if ok and not stop else 1


if __name__ == '__main__':
    sys.exit(main())
