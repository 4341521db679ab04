#!/usr/bin/env python3
"""How fast the product does its job on this machine, measured side by side in one run.

    source scripts/env.sh && python bench/perf.py [--graph-seconds S] [--realtime-seconds S]
                                                  [--search-seconds S] [--preset NAME]
                                                  [--executor single|events]
    python bench/perf.py --graph-only --executors single,events,composed --repeat 3 [--no-bag]

Prints one table:
 1. raw MuJoCo step rate of the model (mj_step alone) and BipedSim ticks/s with the ground;
 2. gait_eval's in-process real-time factor;
 3. the three-node graph in sync mode at 1 ms control (scripts/walk --no-bag): real-time
    factor from the first step on, closed-loop ticks/s and the CPU % of each process; then the
    main job, the same with the recorder (scripts/walk): the same figures, start-up excluded,
    and the per-hop latency p50/p99 from the recorder's receive times;
 4. realtime mode over 60 s at 1 ms, three nodes: achieved loop rate and the fraction of control
    periods stepped without a fresh command (the simulator counts them: no command came
    between its previous state and the step); then the main job, with the fraction from the
    bag (a command received by the recorder after the next state);
 5. search throughput: ten-second in-process rollouts per minute on all cores;
 6. the ratio graph / in-process, and graph RTF (no recorder) for control periods of 0.5, 1,
    2 and 5 ms.

Every graph real-time factor is also given as a share of the in-process one measured in the same
run (with --graph-only: in the same round), next to the raw mj_step rate: the host's speed
varies by a factor of two here from hour to hour, and the shares compare across it.

Latencies come from the recorder's receive times (one clock, one process): sim -> cpg is
/joint_states(t) to /cpg/joint_targets(t), cpg -> controller is that to the command answering
t, controller -> sim is the command to /joint_states(t + period). They include each node's
compute time. Not a test: the figures vary with what else runs on the machine.
"""
from __future__ import annotations

import multiprocessing
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import mujoco
import numpy as np
import yaml

from biped_sim.terrain import TerrainSpec
from gait_tools.walk_options import MAX_DURATION_S, check_preset
from node_support.cli import ArgumentParser, integer, names, number

ROOT = Path(__file__).resolve().parents[1]
GRAPH_EXECUTORS = ('single', 'events', 'composed')


def raw_mujoco(steps=20000):
    from biped_sim.simulator import BipedSim
    sim = BipedSim()
    model, data = sim.model, sim.data
    t0 = time.perf_counter()
    for _ in range(steps):
        mujoco.mj_step(model, data)
    raw = steps / (time.perf_counter() - t0)
    sim.reset()
    zero = np.zeros(10)
    ticks = steps // 4
    t0 = time.perf_counter()
    for _ in range(ticks):
        sim.step(zero)
        if sim.fall_status()[0]:
            sim.reset()
    return raw, ticks / (time.perf_counter() - t0)


def harness_rtf(preset, seconds=10.0):
    from biped_sim.terrain import TerrainSpec
    from gait_tools.harness import ClosedLoop, load_preset
    result = ClosedLoop(load_preset(preset), TerrainSpec()).run(seconds)
    return result['real_time_factor'], result


def _rollout(preset):
    from biped_sim.terrain import TerrainSpec
    from gait_tools.harness import ClosedLoop, load_preset
    ClosedLoop(load_preset(preset), TerrainSpec()).run(10.0)
    return 1


def search_throughput(preset, seconds):
    """Ten-second rollouts per minute, one worker per core, for `seconds` of wall time."""
    workers = os.cpu_count() or 1
    done = 0
    deadline = time.monotonic() + seconds
    with multiprocessing.Pool(workers) as pool:
        start = time.monotonic()
        pending = [pool.apply_async(_rollout, (preset,)) for _ in range(workers)]
        while pending:
            pending[0].wait()
            done += pending.pop(0).get()
            if time.monotonic() < deadline:
                pending.append(pool.apply_async(_rollout, (preset,)))
        elapsed = time.monotonic() - start
    return 60.0 * done / elapsed, workers


def _cpu_seconds(pid):
    with open(f'/proc/{pid}/stat') as stream:
        fields = stream.read().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def run_walk(out, seconds, preset, mode='sync', executor=None, bag=True, control_period=None,
             composed=False):
    """scripts/walk into `out` (without the recorder unless `bag`; with `composed` the three
    loop nodes in one process, composed_graph); the CPU % of each node process.

    CPU % over the stepping only: from the simulator's `graph ready; stepping` line to the last
    poll (every 0.5 s) at which the simulator was still running, so start-up and shutdown are
    left out, like the real-time factor."""
    env = dict(os.environ)
    if executor is not None:
        env['NODE_SUPPORT_EXECUTOR'] = executor
    proc = subprocess.Popen([str(ROOT / 'scripts' / 'walk'), '--out', str(out), '--duration',
                             str(seconds), '--preset', preset, '--mode', mode,
                             '--no-report' if bag else '--no-bag',
                             *([] if control_period is None else
                               ['--control-period', str(control_period)]),
                             *(['--composed'] if composed else [])],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                            env=env)
    sim = SIM_PROCESS[composed]
    sim_log = Path(out) / 'logs' / f'{sim}.log'
    first = last = None   # (time, {node: cpu seconds}) at the start of stepping and lately
    while proc.poll() is None:
        # the nodes are the walk script's children (scripts/run execs the node itself)
        found = subprocess.run(['pgrep', '-P', str(proc.pid)], capture_output=True, text=True)
        now, cpu = time.monotonic(), {}
        for pid in found.stdout.split():
            try:
                cmd = Path(f'/proc/{pid}/cmdline').read_bytes().split(b'\0')
                name = next((Path(c.decode()).name for c in cmd
                             if c.decode().endswith(('_node', 'composed_graph'))), None)
                if name is not None:
                    cpu[name] = _cpu_seconds(pid)
            except OSError:
                pass
        if sim in cpu:
            if first is None and sim_log.exists() and 'stepping' in sim_log.read_text():
                first = (now, cpu)
            elif first is not None:
                last = (now, cpu)
        time.sleep(0.5)
    if proc.returncode != 0:
        raise RuntimeError(f'scripts/walk failed: {proc.stderr.read()[-2000:]}')
    if first is None or last is None:
        raise RuntimeError(f'{out}: the run was too short to measure the CPU while stepping')
    wall = last[0] - first[0]
    return {name: 100.0 * (last[1][name] - first[1][name]) / wall
            for name in last[1] if name in first[1]}


#: the process whose log holds the simulator's lines: separate nodes, or composed
SIM_PROCESS = {False: 'biped_sim_node', True: 'composed_graph'}


def log_timing(out, period=0.001, composed=False):
    """RTF and ticks/s of a run from the simulator's last line (wall time from its first step).

    For runs without a bag; start-up is excluded (the clock starts at the first step), the
    first ticks' discovery stragglers are not."""
    log = Path(out) / 'logs' / f'{SIM_PROCESS[composed]}.log'
    text = log.read_text()
    match = re.search(r'([0-9.]+) s of sim time in ([0-9.]+) s of wall time', text)
    if match is None:
        raise RuntimeError(f'no timing line in {log}')
    sim_s, wall_s = float(match.group(1)), float(match.group(2))
    timing = {'rtf': sim_s / wall_s, 'ticks_per_s': sim_s / period / wall_s}
    found = re.findall(r'; ([0-9]+) of ([0-9]+) control periods .* \(([0-9]+) stepped late',
                       text)
    if found:   # realtime mode: the run's totals are on the last line
        stale, periods, behind = (int(g) for g in found[-1])
        timing.update(late_fraction=stale / max(1, periods), behind_fraction=behind / periods)
    latency = re.findall(r'command latency \(state published to command received\) p50 '
                         r'([0-9.]+) ms, p99 ([0-9.]+) ms', text)
    if latency:
        timing['command_latency_ms'] = tuple(float(v) for v in latency[-1])
    return timing


def bag_timing(bag, skip_s=1.0):
    """RTF, ticks/s and hop latencies [us] from a bag's receive times."""
    from gait_tools.bag import read_messages
    states, targets, commands = [], {}, []
    for topic, recv, msg in read_messages(bag, ['/joint_states', '/cpg/joint_targets',
                                                '/effort_controller/commands']):
        if topic == '/joint_states':
            states.append((msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec, recv))
        elif topic == '/cpg/joint_targets':
            stamp = msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec
            targets.setdefault(stamp, recv)
        else:
            commands.append(recv)
    # One row per tick: the first receive of each stamp (a state re-sent after a sync timeout
    # is not a new tick). Commands carry no stamp: the one answering tick k is the first
    # received after tick k's targets (after its state, for ticks without targets).
    first = {}
    for stamp, recv in states:
        first.setdefault(stamp, recv)
    stamps = np.array(sorted(first), dtype=np.int64)
    recvs = np.array([first[s] for s in stamps], dtype=float)
    keep = stamps >= skip_s * 1e9
    rtf = (stamps[keep][-1] - stamps[keep][0]) / (recvs[keep][-1] - recvs[keep][0])
    ticks_per_s = (keep.sum() - 1) / ((recvs[keep][-1] - recvs[keep][0]) * 1e-9)
    commands = np.sort(np.array(commands, dtype=float))
    hop1, hop2, hop3 = [], [], []
    for k in range(len(stamps) - 1):
        if not keep[k]:
            continue  # start-up: excluded like the RTF
        target = targets.get(int(stamps[k]))
        after = recvs[k] if target is None else target
        j = np.searchsorted(commands, after)
        if j == len(commands):
            break
        if target is not None:
            hop1.append(target - recvs[k])
            hop2.append(commands[j] - target)
        hop3.append(recvs[k + 1] - commands[j])

    def pct(values):
        values = np.asarray(values, dtype=float) * 1e-3
        return (float(np.percentile(values, 50)), float(np.percentile(values, 99))) \
            if values.size else (float('nan'), float('nan'))
    return {'rtf': float(rtf), 'ticks_per_s': float(ticks_per_s), 'sim_to_cpg': pct(hop1),
            'cpg_to_controller': pct(hop2), 'controller_to_sim': pct(hop3)}


def preset_with_period(preset, period, directory):
    from cpg_generator.params import load_params_file, preset_path
    data = load_params_file(preset_path(preset))
    data.setdefault('biped_sim_node', {})['control_period'] = period
    path = Path(directory) / f'period_{period}.yaml'
    path.write_text(yaml.safe_dump({node: {'ros__parameters': values}
                                    for node, values in data.items()}))
    return str(path)


def load() -> str:
    return f'load {os.getloadavg()[0]:.2f}'


def graph_ab(args) -> int:
    """Only the sync graph at 1 ms, for each executor in turn, `--repeat` rounds; `composed`:
    the three loop nodes in one process on the EventsExecutor (scripts/walk --composed)."""
    kinds = args.executors
    print(f"sync graph at 1 ms, {'with' if args.bag else 'without'} the recorder",
          file=sys.stderr)
    print('| round | executor | load (1 min) before | raw mj_step [steps/s] | in-process RTF | RTF '
          '| share of in-process | ticks/s | CPU per tick of each process [ms] | all [ms] |\n'
          '|---|---|---|---|---|---|---|---|---|---|')
    for round_ in range(1, args.repeat + 1):
        # the host's speed this round: graph figures compare only as shares of these
        raw, _ = raw_mujoco()
        rtf_inproc, _ = harness_rtf(args.preset)
        for kind in kinds:
            composed = kind == 'composed'
            nodes = ((SIM_PROCESS[True],) if composed else NODES[:3]) + \
                (NODES[3:] if args.bag else ())
            with tempfile.TemporaryDirectory() as tmp:
                before = os.getloadavg()[0]
                out = Path(tmp) / 'sync'
                cpu = run_walk(out, args.graph_seconds, args.preset,
                               executor='events' if composed else kind, bag=args.bag,
                               composed=composed)
                timing = (bag_timing(out / 'bag') if args.bag
                          else log_timing(out, composed=composed))
                per_tick = {n: 1e3 * cpu.get(n, float('nan')) / 100.0 / timing['ticks_per_s']
                            for n in nodes}
                print(f"| {round_} | {kind} | {before:.2f} | {raw:,.0f} | {rtf_inproc:.2f} | "
                      f"{timing['rtf']:.2f} | {timing['rtf'] / rtf_inproc:.1%} | "
                      f"{timing['ticks_per_s']:,.0f} | "
                      + ', '.join(f'{n} {per_tick[n]:.2f}' for n in nodes)
                      + f' | {sum(per_tick.values()):.2f} |', flush=True)
    return 0


NODES = ('biped_sim_node', 'cpg_node', 'posture_controller_node', 'recorder_node')


def cpu_rows(row, cpu, timing) -> None:
    """The CPU % and ms per tick of each process, and their sum per tick."""
    for name, percent in sorted(cpu.items()):
        per_tick = 1e3 * percent / 100.0 / timing['ticks_per_s']
        row(f'   CPU {name} [%] / [ms per tick]', f'{percent:.0f} / {per_tick:.2f}')
    total = sum(cpu.values()) / 100.0 / timing['ticks_per_s'] * 1e3
    row('   CPU of all processes per tick [ms] (2 cores: RTF <= 2 / this)', f'{total:.2f}')


def realtime_rows(row, rt, what: str) -> None:
    """The simulator's realtime counts of one run (log_timing) as rows."""
    row(f"   {what}periods stepped without a fresh command [%] (simulator's count)",
        f"{100 * rt['late_fraction']:.2f}", '< 1')
    row('   of which the step itself was late [%]', f"{100 * rt['behind_fraction']:.2f}")
    if 'command_latency_ms' in rt:
        row('   command latency p50 / p99 [ms] (state published to command received)',
            '{:.2f} / {:.2f}'.format(*rt['command_latency_ms']))


def main(argv=None) -> int:
    parser = ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--preset', default='default')
    # the walks' durations: scripts/walk's range (gait_tools.walk_options)
    walk_seconds = number(0.0, MAX_DURATION_S, 's', low_open=True)
    parser.add_argument('--graph-seconds', type=walk_seconds, default=20.0)
    parser.add_argument('--realtime-seconds', type=walk_seconds, default=60.0)
    parser.add_argument('--search-seconds', type=number(0.0, unit='s', low_open=True),
                        default=60.0)
    parser.add_argument('--period-seconds', type=walk_seconds, default=5.0)
    parser.add_argument('--executor', default=None, choices=('single', 'events'),
                        help="node_support's executor for every graph run (default: "
                             "$NODE_SUPPORT_EXECUTOR, else events)")
    parser.add_argument('--graph-only', action='store_true',
                        help='only the sync graph at 1 ms (RTF, ticks/s, CPU per tick), '
                             'once per executor in --executors, --repeat rounds')
    parser.add_argument('--executors', type=names(GRAPH_EXECUTORS),
                        default='single,events,composed',
                        help='with --graph-only: comma-separated executors (single, events, '
                        'or composed: one process on the EventsExecutor), alternated')
    parser.add_argument('--repeat', type=integer(1, 1000), default=1)
    parser.add_argument('--no-bag', dest='bag', action='store_false',
                        help='with --graph-only: the three nodes without the recorder')
    args = parser.parse_args(argv)
    try:
        check_preset(args.preset, TerrainSpec())
    except ValueError as exc:
        parser.error(str(exc))
    if args.graph_only:
        return graph_ab(args)
    executor = args.executor
    rows = []
    from node_support.executor import DEFAULT_EXECUTOR
    print(f"executor: {executor or os.environ.get('NODE_SUPPORT_EXECUTOR') or DEFAULT_EXECUTOR}; "
          f'{load()} at the start', file=sys.stderr, flush=True)

    def row(what, value, target=''):
        rows.append((what, value, target))
        print(f'  {what:<58} {value:>18}  {target}', file=sys.stderr, flush=True)

    raw, ticks = raw_mujoco()
    row('1. raw mj_step rate [steps/s]', f'{raw:,.0f}')
    row('   BipedSim.step with ground, 1 ms tick [ticks/s]', f'{ticks:,.0f}')
    rtf_inproc, _ = harness_rtf(args.preset)
    row('2. gait_eval in-process real-time factor', f'{rtf_inproc:.1f}', '>= 10')

    def share(rtf):
        """A graph RTF with its share of the in-process RTF of this run: the figure that
        compares across host states (the raw mj_step rate, row 1, says which state)."""
        return f'{rtf:.2f} ({rtf / rtf_inproc:.1%} of 2.)'
    with tempfile.TemporaryDirectory() as tmp:
        graph_load = load()
        cpu = run_walk(Path(tmp) / 'graph', args.graph_seconds, args.preset, executor=executor,
                       bag=False)
        graph = log_timing(Path(tmp) / 'graph')
        row(f'3. three-node graph, sync, 1 ms: RTF ({graph_load} before)',
            share(graph['rtf']), '>= 1.5')
        row('   closed-loop ticks/s', f"{graph['ticks_per_s']:,.0f}", '>= 1500')
        cpu_rows(row, cpu, graph)
        graph_load = load()
        cpu = run_walk(Path(tmp) / 'sync', args.graph_seconds, args.preset, executor=executor)
        timing = bag_timing(Path(tmp) / 'sync' / 'bag')
        row(f'   the main job (scripts/walk, recorder too): RTF ({graph_load} before)',
            share(timing['rtf']))
        row('   closed-loop ticks/s', f"{timing['ticks_per_s']:,.0f}")
        for hop in ('sim_to_cpg', 'cpg_to_controller', 'controller_to_sim'):
            p50, p99 = timing[hop]
            row(f'   latency {hop.replace("_", " ")} p50 / p99 [us]', f'{p50:.0f} / {p99:.0f}')
        cpu_rows(row, cpu, timing)
        # at 1 ms, not scripts/walk's realtime default of 5 ms: how far the graph is from a
        # 1 kHz loop (bench/realtime_walk.py walks at the default)
        run_walk(Path(tmp) / 'rt_graph', args.realtime_seconds, args.preset, mode='realtime',
                 executor=executor, bag=False, control_period=0.001)
        rt = log_timing(Path(tmp) / 'rt_graph')
        row(f'4. realtime {args.realtime_seconds:g} s, three nodes: loop rate [ticks/s]',
            f"{rt['ticks_per_s']:,.0f}", '1000')
        realtime_rows(row, rt, '')
        run_walk(Path(tmp) / 'rt', args.realtime_seconds, args.preset, mode='realtime',
                 executor=executor, control_period=0.001)
        # The simulator's own counts, as for the three nodes: the recorder's receive times
        # are no clock for a latency here (on a loaded machine its /joint_states reader fell
        # half a second behind its /cpg/joint_targets reader, so state-to-command came out
        # negative)
        realtime_rows(row, log_timing(Path(tmp) / 'rt'), 'the main job (recorder too): ')
        row('   states recorded per second of wall time',
            f"{bag_timing(Path(tmp) / 'rt' / 'bag')['ticks_per_s']:,.0f}")
        per_min, workers = search_throughput(args.preset, args.search_seconds)
        row(f'5. search: 10 s rollouts per minute ({workers} workers)', f'{per_min:.0f}',
            '>= 100')
        row('6. graph RTF / in-process RTF', f"{graph['rtf'] / rtf_inproc:.3f}")
        for period in (0.0005, 0.001, 0.002, 0.005):
            path = preset_with_period(args.preset, period, tmp)
            run_walk(Path(tmp) / f'p{period}', args.period_seconds, path, executor=executor,
                     bag=False)
            t = log_timing(Path(tmp) / f'p{period}', period)
            row(f'   graph RTF at {period * 1e3:g} ms control', share(t['rtf']))
    print('\n| measurement | value | target |\n|---|---|---|')
    for what, value, target in rows:
        print(f'| {what.strip()} | {value} | {target} |')
    return 0


if __name__ == '__main__':
    sys.exit(main())
