#!/usr/bin/env python3
"""Soak: a long sync-mode walk through the ROS 2 graph; memory and step-frequency drift.

    source scripts/env.sh
    python bench/soak.py [--sim-seconds 600] [--preset NAME|FILE.yaml] [--sample-period 5]
                         [--warmup-s 60] [--window-s 60] [--max-growth-mb 5]
                         [--max-drift 0.05] [--out DIR] [--keep] [--domain-id N]

Runs `scripts/walk --duration SIM_SECONDS --no-report` (the four processes: recorder_node,
cpg_node, posture_controller_node, biped_sim_node; sync mode, level ground) and meanwhile
samples the resident set size (VmRSS from /proc) of every node every --sample-period wall
seconds, with the sim time from the simulator's progress lines. Then it prints:

- per node: RSS at the end of the warm-up (the first --warmup-s seconds of sim time) and at the
  end (medians of three samples each), the growth and its slope per sim minute; the run passes
  when no node grew by more than --max-growth-mb;
- step frequency drift: from the bag (gait_tools.series.read_walk of the first and the last
  --window-s seconds of sim time, touchdowns counted by biped_sim's GaitMonitor from the foot
  forces, gait_tools.metrics for the rest): touchdown rate, step_frequency_hz (gait_eval's
  definition), the CPG frequency of the left hip target and the CPG node's online estimate,
  mean speed; the run passes when both frequencies of the last window are within --max-drift
  (relative) of the first one's. A preset that does not walk (no touchdowns, a settled CPG,
  e.g. `thesis`) gives no rhythm to compare: reported as such, not as a failure.

The preset: `default` when cpg_generator's config/default.yaml exists, else `thesis` (said so
on stderr), unless --preset is given. Discovery stays on this machine
(ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST) in a domain of this run's own (--domain-id, default:
the one scripts/walk claims). The run folder (the bag is about 1.7 MB per second of sim time) is a
temporary folder, removed at the end of a passing run unless --out or --keep is given.

Exit status: 0 when the run completed and every criterion held; 1 when a criterion failed or
the walk did not complete; 2 for bad arguments. Not a unit test: the figures vary with what
else runs on the machine (10 minutes of sim time took about 40 minutes of wall time here).
"""
from __future__ import annotations

import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from node_support.cli import ArgumentParser, integer, number

ROOT = Path(__file__).resolve().parents[1]
NODES = ('recorder_node', 'cpg_node', 'posture_controller_node', 'biped_sim_node')
PROGRESS = re.compile(r'progress: t = ([0-9.]+) s')


def log(text: str) -> None:
    print(f'soak: {text}', file=sys.stderr, flush=True)


def default_preset() -> str:
    if (ROOT / 'src' / 'cpg_generator' / 'config' / 'default.yaml').is_file():
        return 'default'
    log("no preset 'default' in src/cpg_generator/config: using --preset thesis (the Table "
        '5.2 CPG settles: the robot stands, so there is no step frequency to compare)')
    return 'thesis'


# --------------------------------------------------------------------------- processes

def descendants(pid: int) -> list[int]:
    """Process ids of every descendant of `pid`, from /proc."""
    children: dict[int, list[int]] = {}
    for stat in Path('/proc').glob('[0-9]*/stat'):
        try:
            parent = int(stat.read_text().rsplit(')', 1)[1].split()[1])
        except (OSError, IndexError, ValueError):
            continue
        children.setdefault(parent, []).append(int(stat.parent.name))
    found, todo = [], [pid]
    while todo:
        for child in children.get(todo.pop(), []):
            found.append(child)
            todo.append(child)
    return found


def node_pids(walk_pid: int) -> dict[str, int]:
    """{node executable: pid} of the walk's node processes (scripts/run execs into them)."""
    found = {}
    for pid in descendants(walk_pid):
        try:
            argv = Path(f'/proc/{pid}/cmdline').read_bytes().split(b'\0')
        except OSError:
            continue
        for node in NODES:
            if any(arg.decode(errors='replace').endswith(f'/{node}') for arg in argv[:2]):
                found[node] = pid
    return found


def rss_mb(pid: int) -> float | None:
    try:
        for line in Path(f'/proc/{pid}/status').read_text().splitlines():
            if line.startswith('VmRSS:'):
                return int(line.split()[1]) / 1024.0
    except OSError:
        return None
    return None


def sim_time(sim_log: Path) -> float:
    """Newest sim time [s] from the simulator's progress lines (0 before the first)."""
    try:
        found = PROGRESS.findall(sim_log.read_text(errors='replace'))
    except OSError:
        return 0.0
    return float(found[-1]) if found else 0.0


# --------------------------------------------------------------------------- memory

def memory_figures(samples, warmup_s, sim_seconds, max_growth_mb):
    """Rows (node, rss at warm-up, rss at end, growth, slope per sim minute, ok), from the
    samples taken after the warm-up and before the run's last second (not while stopping)."""
    rows = []
    for node in NODES:
        points = [(s['sim_t'], s['rss'][node]) for s in samples
                  if s['rss'].get(node) is not None and warmup_s <= s['sim_t'] < sim_seconds]
        if len(points) < 2:
            rows.append((node, None, None, None, None, None))
            continue
        t = np.array([p[0] for p in points])
        rss = np.array([p[1] for p in points])
        start, end = float(np.median(rss[:3])), float(np.median(rss[-3:]))
        slope = float(np.polyfit(t, rss, 1)[0] * 60.0) if np.ptp(t) > 0 else 0.0
        growth = end - start
        rows.append((node, start, end, growth, slope, growth <= max_growth_mb))
    return rows


# --------------------------------------------------------------------------- bag windows

def window_bag(bag: Path, out: Path, start_ns: int | None, stop_ns: int | None) -> Path:
    """Copy the walking topics received in [start_ns, stop_ns) into a small bag at `out`."""
    from rosbags.rosbag2 import Reader

    from gait_tools.bag import GRAPH_TOPICS, BagWriter
    from gait_tools.series import TOPICS
    writer = BagWriter(out, {topic: GRAPH_TOPICS[topic] for topic in TOPICS})
    try:
        with Reader(bag) as reader:
            connections = [c for c in reader.connections if c.topic in TOPICS]
            for connection, timestamp, raw in reader.messages(connections=connections,
                                                              start=start_ns, stop=stop_ns):
                writer.write(connection.topic, timestamp, raw)
    finally:
        writer.close()
    return out


def window_figures(series, t0: float, t1: float) -> dict:
    """Gait figures of the ticks stamped in [t0, t1] s of one walk series."""
    from biped_sim.gait_monitor import GaitMonitor
    from gait_tools import metrics

    def unique_rows(t):
        keep = (t >= t0 - 1e-9) & (t <= t1 + 1e-9)
        _, first = np.unique(t[keep], return_index=True)
        return np.flatnonzero(keep)[np.sort(first)]

    w = unique_rows(series.wrench_t)
    o = unique_rows(series.odom_t)
    g = unique_rows(series.targets_t)
    c = unique_rows(series.cpg_t)
    if w.size < 2:
        return {}
    monitor = GaitMonitor()
    times_ns = np.round(series.wrench_t[w] * 1e9).astype(np.int64)
    monitor.reset(0.0, int(times_ns[0]))
    for k in range(1, w.size):
        monitor.update(int(times_ns[k]), series.left_force_z[w[k]],
                       series.right_force_z[w[k]], 0.0)
    touchdowns = [(tn * 1e-9, foot) for tn, foot in monitor.touchdowns]
    td_times = [t for t, _ in touchdowns]
    touchdown_rate = ((len(td_times) - 1) / (td_times[-1] - td_times[0])
                      if len(td_times) >= 2 and td_times[-1] > td_times[0] else 0.0)
    x, tx = series.trunk_position[o, 0], series.odom_t[o]
    return {
        'ticks': int(w.size),
        'span_s': float(series.wrench_t[w[-1]] - series.wrench_t[w[0]]),
        'touchdowns': len(touchdowns),
        'touchdown_rate_hz': touchdown_rate,
        'step_frequency_hz': metrics.step_frequency(touchdowns),
        'stride_cv': metrics.stride_cv(touchdowns),
        'cpg_frequency_hz': metrics.oscillation_frequency(series.targets_t[g],
                                                          series.targets[g, 0]),
        'cpg_online_frequency_hz': float(np.mean(series.cpg_frequency[c])) if c.size else 0.0,
        'mean_speed_mps': metrics.mean_speed(tx, x),
        'fallen': bool(series.fallen.any()),
    }


def drift_figures(bag: Path, timeline, sim_seconds, window_s, workdir: Path):
    """(first window, last window) figures; the windows are cut by receive time from the
    sampled (wall, sim) timeline with a margin, then by stamp."""
    from gait_tools.series import read_walk

    margin_s = 2.0

    def wall_at(sim_t, after):
        """Receive-time bound [ns] for sim time `sim_t` from the sampled timeline."""
        if after:   # the first sample at or beyond sim_t + margin
            for wall_ns, t in timeline:
                if t >= sim_t + margin_s:
                    return wall_ns
            return None
        best = None  # the last sample at or before sim_t - margin
        for wall_ns, t in timeline:
            if t <= sim_t - margin_s:
                best = wall_ns
        return best

    first_range = (0.0, window_s)
    last_range = (sim_seconds - window_s, sim_seconds)
    first = read_walk(window_bag(bag, workdir / 'first', None, wall_at(first_range[1], True)))
    last = read_walk(window_bag(bag, workdir / 'last', wall_at(last_range[0], False), None))
    return (window_figures(first, *first_range), window_figures(last, *last_range),
            first_range, last_range)


def relative_change(a: float, b: float) -> float | None:
    return None if not a or not b else (b - a) / a


# --------------------------------------------------------------------------- main

def parse_args(argv):
    parser = ArgumentParser(
        prog='soak', description='long sync-mode walk: memory and step-frequency drift')
    parser.add_argument('--sim-seconds', type=number(0.0, 86400.0, 's', low_open=True),
                        default=600.0,
                        help='sim time of the walk [s] (default 600)')
    parser.add_argument('--preset', default=None,
                        help="walking preset (default: 'default' if it exists, else 'thesis')")
    parser.add_argument('--sample-period', type=number(0.2, 600.0, 's'), default=5.0,
                        help='wall seconds between RSS samples (default 5)')
    parser.add_argument('--warmup-s', type=number(0.0, unit='s'), default=None,
                        help='sim seconds of warm-up before the memory baseline '
                        '(default min(60, sim_seconds / 5))')
    parser.add_argument('--window-s', type=number(0.0, unit='s', low_open=True), default=None,
                        help='sim seconds of the first and last windows compared '
                        '(default min(60, sim_seconds / 3))')
    parser.add_argument('--max-growth-mb', type=number(0.0, unit='MB'), default=5.0,
                        help='largest RSS growth of a node after warm-up [MB] (default 5)')
    parser.add_argument('--max-drift', type=number(0.0), default=0.05,
                        help='largest relative frequency change last vs first window '
                        '(default 0.05)')
    parser.add_argument('--out', type=Path, default=None,
                        help='run folder (must not exist; kept); default a temporary one')
    parser.add_argument('--keep', action='store_true', help='keep the temporary run folder')
    parser.add_argument('--domain-id', type=integer(0, 101), default=None,
                        help='ROS_DOMAIN_ID of the run (default: a free one, claimed by '
                        'scripts/walk)')
    args = parser.parse_args(argv)
    if args.out is not None and args.out.exists():
        parser.error(f'--out {args.out} exists; choose a new folder')
    if args.out is not None:   # scripts/walk's own check of its --out, before anything runs
        from gait_tools.walk_options import check_out
        try:
            check_out(args.out, True, args.sim_seconds)
        except ValueError as exc:
            parser.error(str(exc))
    args.warmup_s = min(60.0, args.sim_seconds / 5) if args.warmup_s is None else args.warmup_s
    args.window_s = min(60.0, args.sim_seconds / 3) if args.window_s is None else args.window_s
    if not 0 < args.window_s <= args.sim_seconds / 2:
        parser.error(f'--window-s {args.window_s} must be in (0, sim_seconds / 2]')
    if not 0 <= args.warmup_s < args.sim_seconds:
        parser.error(f'--warmup-s {args.warmup_s} must be in [0, sim_seconds)')
    if args.preset is not None:   # checked as scripts/walk checks it
        from biped_sim.terrain import TerrainSpec
        from gait_tools.walk_options import check_preset
        try:
            check_preset(args.preset, TerrainSpec())
        except ValueError as exc:
            parser.error(str(exc))
    return args


def main(argv=None) -> int:
    args = parse_args(argv)
    preset = args.preset or default_preset()
    env = dict(os.environ)
    env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    if args.domain_id is not None:
        env['ROS_DOMAIN_ID'] = str(args.domain_id)
    else:
        env.pop('ROS_DOMAIN_ID', None)  # scripts/walk claims a free one (scripts/domain.sh)
    temporary = args.out is None
    base = Path(tempfile.mkdtemp(prefix='soak-')) if temporary else None
    out = base / 'run' if temporary else args.out
    command = [str(ROOT / 'scripts' / 'walk'), '--duration', f'{args.sim_seconds:g}',
               '--preset', preset, '--no-report', '--out', str(out)]
    domain = env.get('ROS_DOMAIN_ID', '(claimed by scripts/walk)')
    log(f"ROS_DOMAIN_ID={domain} ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST; {' '.join(command)}")
    started = time.monotonic()
    # walk's progress goes to a file (a pipe left unread would fill and block it); its own
    # session keeps signals meant for this script's process group away from the run
    out.mkdir(parents=True)
    walk_stderr = out / 'walk.stderr'
    with open(walk_stderr, 'w') as stderr_file:
        walk = subprocess.Popen(command, env=env, cwd=ROOT, stdout=subprocess.DEVNULL,
                                stderr=stderr_file, start_new_session=True)
    sim_log = out / 'logs' / 'biped_sim_node.log'
    samples, timeline, pids = [], [], {}
    next_report = 0.0
    try:
        while walk.poll() is None:
            if len(pids) < len(NODES):
                pids.update(node_pids(walk.pid))
            t = sim_time(sim_log)
            samples.append({'wall': time.monotonic() - started, 'sim_t': t,
                            'rss': {node: rss_mb(pid) for node, pid in pids.items()}})
            timeline.append((time.time_ns(), t))
            if t >= next_report:
                next_report = t + max(10.0, args.sim_seconds / 20)
                rss = ', '.join(f'{n} {v:.1f}' for n, v in samples[-1]['rss'].items()
                                if v is not None)
                log(f'sim t = {t:.0f} s, wall {samples[-1]["wall"]:.0f} s; RSS MB: {rss}')
            deadline = time.monotonic() + args.sample_period
            while walk.poll() is None and time.monotonic() < deadline:
                time.sleep(0.1)
    except KeyboardInterrupt:
        walk.send_signal(signal.SIGINT)
        walk.wait(120)
        log(f'interrupted; run folder kept: {out}')
        return 1
    walk.wait()
    walk_err = walk_stderr.read_text(errors='replace')
    wall_s = time.monotonic() - started
    timeline.append((time.time_ns(), sim_time(sim_log)))
    status = 1
    try:
        status = report(args, preset, command, env, walk.returncode, walk_err, wall_s, samples,
                        timeline, out)
    finally:
        if temporary and not args.keep and status == 0:
            shutil.rmtree(base, ignore_errors=True)
        else:
            log(f'run folder kept: {out}')
    return status


def report(args, preset, command, env, returncode, walk_err, wall_s, samples, timeline,
           out) -> int:
    sim_done = sim_time(out / 'logs' / 'biped_sim_node.log')
    completed = returncode == 0 and 'duration reached' in (
        out / 'logs' / 'biped_sim_node.log').read_text(errors='replace')
    domain = env.get('ROS_DOMAIN_ID', '(claimed by scripts/walk)')
    print(f'command: ROS_DOMAIN_ID={domain} '
          f'ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST {" ".join(command)}')
    print(f'preset: {preset}; walk exit status {returncode}; sim time {sim_done:.1f} s of '
          f'{args.sim_seconds:g} s in {wall_s:.0f} s wall (real-time factor '
          f'{sim_done / wall_s:.3f}); {len(samples)} RSS samples every '
          f'{args.sample_period:g} s')
    ok = True
    sim_seconds = args.sim_seconds
    if not completed:
        print('walk did not complete; the last of its output:\n'
              + walk_err[-1000:].replace('\r', '\n'))
        ok = False
        # what was recorded up to the interruption is still worth the figures
        sim_seconds = sim_done
        if sim_seconds < max(2 * args.window_s, args.warmup_s + 3 * args.sample_period):
            return 1
        print(f'figures of the {sim_seconds:g} s recorded (INCOMPLETE run):')
    print(f'\nmemory (RSS, MB; baseline after {args.warmup_s:g} s of sim time):')
    print(f'  {"node":<26}{"after warm-up":>14}{"end":>10}{"growth":>10}{"per sim min":>13}')
    for node, start, end, growth, slope, fine in memory_figures(samples, args.warmup_s,
                                                                 sim_seconds,
                                                                 args.max_growth_mb):
        if start is None:
            print(f'  {node:<26}{"(too few samples)":>47}')
            ok = False
            continue
        ok &= fine
        print(f'  {node:<26}{start:>14.1f}{end:>10.1f}{growth:>+10.2f}{slope:>+13.3f}'
              f'  {"ok" if fine else f"FAIL (> {args.max_growth_mb:g} MB)"}')

    if not (out / 'bag' / 'metadata.yaml').is_file():
        print(f'\nthe bag {out / "bag"} was not finalised (the recorder was killed): no '
              'drift figures')
        print('\nverdict: FAIL')
        return 1
    first, last, first_range, last_range = drift_figures(out / 'bag', timeline,
                                                         sim_seconds, args.window_s,
                                                         out / 'windows')
    print(f'\nstep frequency drift (sim time windows {first_range[0]:g}-{first_range[1]:g} s '
          f'and {last_range[0]:g}-{last_range[1]:g} s, from the bag):')
    keys = ('ticks', 'span_s', 'touchdowns', 'touchdown_rate_hz', 'step_frequency_hz',
            'stride_cv', 'cpg_frequency_hz', 'cpg_online_frequency_hz', 'mean_speed_mps',
            'fallen')
    print(f'  {"figure":<26}{"first":>12}{"last":>12}{"change":>10}')
    for key in keys:
        a, b = first.get(key), last.get(key)
        change = relative_change(a, b) if isinstance(a, float) and isinstance(b, float) \
            else None

        def show(v):
            return f'{v:>12.4f}' if isinstance(v, float) else f'{v!s:>12}'
        print(f'  {key:<26}{show(a)}{show(b)}'
              f'{"" if change is None else f"{change:>+10.2%}"}')
    for key in ('touchdown_rate_hz', 'cpg_frequency_hz'):
        a, b = first.get(key) or 0.0, last.get(key) or 0.0
        if a == 0.0 and b == 0.0:
            print(f'  {key}: no rhythm in either window (the preset does not walk): '
                  'nothing to compare')
        elif a == 0.0 or b == 0.0:
            print(f'  {key}: a rhythm in one window only: FAIL')
            ok = False
        elif abs(b - a) / a > args.max_drift:
            print(f'  {key}: drift {(b - a) / a:+.2%} beyond {args.max_drift:.0%}: FAIL')
            ok = False
        else:
            print(f'  {key}: drift {(b - a) / a:+.2%}: ok')
    print(f'\nverdict: {"PASS" if ok else "FAIL"}')
    return 0 if ok else 1


if __name__ == '__main__':
    sys.exit(main())
