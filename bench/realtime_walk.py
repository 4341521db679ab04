#!/usr/bin/env python3
"""The realtime graph walking: repeated `scripts/walk --mode realtime` runs, with each executor.

    source scripts/env.sh
    python bench/realtime_walk.py [--runs 5] [--duration 60] [--control-period S]
                                  [--executors single,events] [--preset NAME] [--no-bag]

Each run is one `scripts/walk --mode realtime --no-report` (the recorder on unless --no-bag),
the four nodes as separate processes pacing themselves by the wall clock; its command is
printed. Per run the table gives whether the robot fell (and when), the distance and mean
speed, the share of control periods the simulator stepped without a fresh command, and the
command latency it measured (the newest state's publication to the command received,
p50/p99). In realtime mode a command acts from its arrival (biped_sim_node), so that latency
acts on the robot. Not a test: the figures depend on what else runs on the machine and on the
host's own speed, which moves by a factor of two here (docs/robot_timing.md), so the raw MuJoCo
step rate (`python -m biped_sim.benchmark`'s first figure) is measured before the first run and
after the last and printed with the table.
"""
from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import tempfile
from pathlib import Path

from biped_sim.simulator import PHYSICS_TIMESTEP_S, control_period_problem
from biped_sim.terrain import TerrainSpec
from gait_tools.robot_timing import CONTROL_PERIOD_RANGE_S
from gait_tools.walk_options import MAX_DURATION_S, check_preset
from node_support.cli import ArgumentParser, integer, names, number

ROOT = Path(__file__).resolve().parents[1]
EXECUTORS = ('single', 'events')


def raw_step_rate() -> float:
    """MuJoCo steps/s of the model alone, 2 s of simulated standing (biped_sim.benchmark)."""
    from biped_sim.benchmark import measure
    return measure(seconds=2.0)['raw_mj_step_per_s']


def one_run(out: Path, args, executor: str) -> dict:
    command = [str(ROOT / 'scripts' / 'walk'), '--mode', 'realtime', '--duration',
               f'{args.duration:g}', '--preset', args.preset, '--out', str(out), '--no-report']
    if args.control_period is not None:
        command += ['--control-period', f'{args.control_period:g}']
    if args.no_bag:
        command.append('--no-bag')
    env = dict(os.environ, NODE_SUPPORT_EXECUTOR=executor)
    # its own session, so a Ctrl-C reaches this script only, which passes exactly one SIGINT
    # on: the walk then stops its nodes and finalises its bag (a second one, or a SIGKILL
    # from subprocess.run, would cut that short)
    proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True, env=env, start_new_session=True)
    try:
        text, _ = proc.communicate()
    except KeyboardInterrupt:
        proc.send_signal(signal.SIGINT)
        proc.communicate()
        raise
    log = out / 'logs' / 'biped_sim_node.log'
    log_text = log.read_text() if log.exists() else ''
    row = {'command': f'NODE_SUPPORT_EXECUTOR={executor} scripts/walk ' + ' '.join(command[1:]),
           'status': proc.returncode}
    fell = re.search(r'the robot fell at t = ([0-9.]+) s', text)
    row['fall_s'] = float(fell.group(1)) if fell else None
    end = re.findall(r'duration reached: t = ([0-9.]+) s, distance (-?[0-9.]+) m', log_text)
    if end:
        t, distance = (float(v) for v in end[-1])
        row.update(distance_m=distance, speed_mps=distance / t)
    stale = re.findall(r'([0-9]+) of ([0-9]+) control periods', log_text)
    if stale:
        late, periods = (int(v) for v in stale[-1])
        row['stale'] = late / max(1, periods)
    latency = re.findall(r'p50 ([0-9.]+) ms, p99 ([0-9.]+) ms', log_text)
    if latency:
        row['latency_ms'] = tuple(float(v) for v in latency[-1])
    return row


def _cell(row: dict) -> str:
    if row['status'] != 0 or 'distance_m' not in row:
        return f"| {row['executor']} | {row['run']} | exit {row['status']} | | | | |"
    fell = 'no fall' if row['fall_s'] is None else f"fell at {row['fall_s']:.2f} s"
    p50, p99 = row.get('latency_ms', (float('nan'), float('nan')))
    # a fallen robot goes on moving on the ground: its distance says nothing about walking
    distance, speed = (('', '') if row['fall_s'] is not None else
                       (f"{row['distance_m']:+.2f}", f"{row['speed_mps']:+.3f}"))
    return (f"| {row['executor']} | {row['run']} | {fell} | {distance} | {speed} | "
            f"{100 * row.get('stale', float('nan')):.1f} % | {p50:.2f} / {p99:.2f} |")


def main(argv=None) -> int:
    parser = ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--runs', type=integer(1, 1000), default=5)
    # the ranges of scripts/walk, which each run is (gait_tools.walk_options)
    parser.add_argument('--duration', type=number(0.0, MAX_DURATION_S, 's', low_open=True),
                        default=60.0)
    parser.add_argument('--control-period', type=number(*CONTROL_PERIOD_RANGE_S, 's'),
                        default=None)
    parser.add_argument('--executors', type=names(EXECUTORS), default='single,events')
    parser.add_argument('--preset', default='default')
    parser.add_argument('--no-bag', action='store_true')
    args = parser.parse_args(argv)
    if args.control_period is not None:
        problem = control_period_problem(args.control_period, PHYSICS_TIMESTEP_S)
        if problem:
            parser.error(f'argument --control-period: {problem}')
    try:
        check_preset(args.preset, TerrainSpec())
    except ValueError as exc:
        parser.error(str(exc))
    rows = []
    host_before = raw_step_rate()
    print('| executor | run | result | distance [m] | speed [m/s] | periods without a fresh '
          'command | command latency p50 / p99 [ms] |')
    print('|---|---|---|---|---|---|---|')
    interrupted = False
    with tempfile.TemporaryDirectory() as tmp:
        try:
            for executor in args.executors:
                for k in range(args.runs):
                    row = one_run(Path(tmp) / f'{executor}_{k}', args, executor)
                    row.update(executor=executor, run=k + 1)
                    rows.append(row)
                    print(_cell(row), flush=True)
        except KeyboardInterrupt:
            interrupted = True
            print('\ninterrupted (Ctrl-C): the walk under way was stopped; the runs done so far:')
    for executor in args.executors:
        mine = [r for r in rows if r['executor'] == executor and 'distance_m' in r]
        falls = sum(r['fall_s'] is not None for r in mine)
        speeds = [r['speed_mps'] for r in mine if r['fall_s'] is None]
        mean = sum(speeds) / len(speeds) if speeds else float('nan')
        print(f'\n{executor}: {len(mine) - falls} of {len(mine)} runs without a fall; mean '
              f'speed {mean:.3f} m/s (of the runs without a fall)')
    print(f'\nhost speed: raw mj_step {host_before:,.0f} steps/s before the runs, '
          f'{raw_step_rate():,.0f} after')
    print('\ncommands:')
    for row in rows[:1] + [r for r in rows if r['run'] == 1][1:]:
        print(f"    {row['command']}")
    return 130 if interrupted else 0


if __name__ == '__main__':
    sys.exit(main())
