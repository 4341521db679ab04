#!/usr/bin/env python3
"""Walking envelope: the long gait_eval runs behind the walking targets, as one table.

    source scripts/env.sh
    python bench/walking_envelope.py [--preset default | --params FILE.yaml] [--jobs N]
                                     [--quick] [--robot-only | --ablation-only]
                                     [--latency-ms MS] [--target-lag-periods N]
                                     [--actuators NAME,...|none] [--json OUT.json]

Runs, on the preset (default: the 'default' preset that gait_eval and the nodes use):

- level ground, 60 s: targets no fall, stride_cv < 0.05, mean speed >= 0.10 m/s;
- slope_down_up at 10 deg (downhill part 1 m and 2 m), 60 s: no fall, and the CPG
  frequency on the upslope below the downslope one (thesis Fig. 5.17/5.18); (not with
  --quick) the same with 0.002 rad of IMU noise at five seeds, since a walk is chaotic and one
  run of the V says little (a change in the 5th digit of a gain decides whether it crosses);
- plain slopes of +5, -5, +10, -10 deg, 30 s;
- uneven ground of 2, 3 and 5 mm roughness at seeds 0, 3, 4, 5, 6 (not the search's 1, 2), 30 s;
- pushes forward, backward, left and right of 0.2-1.0 N s at four times spread over a
  stride (10.00, 10.13, 10.27, 10.40 s; the search pushed at 5.0 and 6.3 s), 20 s runs;
- the thesis preset (Table 5.2/5.3 verbatim) on level ground, 30 s;
- a real robot's loop on level ground, 60 s each (gait_eval's timing and model flags): every
  control period of 1, 2, 5 ms with every latency of 0, 2, 5 ms, each without and with 1 ms
  of jitter; mass x0.85 and x1.15; ground stiffness x0.5, x1 and x8 of the thesis' 40000 N/m;
  friction 0.6 and 1.0; IMU noise 0.01 rad; and the same 26 again with each actuator set of
  --actuators on the joints (default: every named set, gait_eval --list-actuators; the
  simulator's biped_sim.actuators: rotor inertia, friction, torque-speed line, torque lag),
  one column per set. --robot-only runs just these.

- (not with --quick) the 10 deg V with each controller term beyond the thesis that acts on a
  slope off in turn (of uphill flexion, downhill knee flexion, heading hold, ground pitch
  adaptation and slope lean, those the preset has on), all of them off, and the hip position
  feedback K_hp at 1, 1.5, 2 and 4. --ablation-only runs just
  these.

--latency-ms runs every case (the thesis preset's aside) with that command latency and 1 ms
of jitter on top of its own; --target-lag-periods N every case (the thesis preset's aside)
with the controller answering each state with the CPG targets of N states before (1: the
pipelined sync loop, scripts/walk --target-lag-periods 1).

Each section counts the runs without a fall; on level and uneven ground also those walking
(no fall and a mean speed of at least WALKING_MPS, 0.10 m/s: standing or stepping in place is
not a fall but is not walking), and on the V those that cross (walk up at least 0.2 m of the
upslope, gait_search's `climbed`).

Each run is exactly one gait_eval invocation (the command is printed with it), here composed
in process (gait_tools.harness) and spread over --jobs processes. Not a unit test: about
20 minutes of CPU (--quick: a smaller set for a first look).
"""
from __future__ import annotations

import dataclasses
import json
import multiprocessing
import os
import sys
import time
import warnings
from pathlib import Path

from biped_sim.actuators import NAMED_SETS, load_actuators
from biped_sim.terrain import TerrainSpec
from cpg_generator.conditions import OscillationConditionWarning
from cpg_generator.speed import TABLE_PREFIX
from gait_tools.gait_search.scoring import climbed, v_segments
from gait_tools.harness import ClosedLoop, Push, load_preset
from gait_tools.robot_timing import (LATENCY_RANGE_S, TARGET_LAG_RANGE_PERIODS, LoopTiming,
                                     ModelError)
from gait_tools.walk_options import check_preset
from node_support.cli import ArgumentParser, integer, number, unwritable_folder
from posture_controller.parameters import slope_term_ablations

THESIS_STIFFNESS = ModelError().ground_stiffness
WALKING_MPS = 0.10
"""Mean speed from which a run without a fall counts as walking, not standing or stepping in
place (the level-ground target's floor)."""
CPG, CONTROLLER = 'cpg_node', 'posture_controller_node'

PUSH_TIMES_S = (10.0, 10.13, 10.27, 10.4)
PUSH_IMPULSES_NS = (0.2, 0.4, 0.6, 0.8, 1.0)
PUSH_DIRECTIONS = ('forward', 'backward', 'left', 'right')
ROUGHNESS_M = (0.002, 0.003, 0.005)
SEEDS = (0, 3, 4, 5, 6)
V_NOISE_RAD = 0.002
V_NOISE_SEEDS = (1, 2, 3, 4, 5)
"""Height-field seeds; 1 and 2 are left out because the search's rollouts use them."""
ROBOT_LATENCIES_MS = (0, 2, 5)
#: --latency-ms is added to each case's own latency: the sum is the run's gait_eval
#: --latency-ms, which robot_timing.LATENCY_RANGE_S bounds
MAX_EXTRA_LATENCY_MS = LATENCY_RANGE_S[1] * 1e3 - max(ROBOT_LATENCIES_MS)


@dataclasses.dataclass(frozen=True)
class Case:
    """One gait_eval run."""

    group: str
    label: str
    preset: str
    duration_s: float
    kind: str = 'level'
    slope_deg: float = 0.0
    transition_m: float = 1.0
    roughness_m: float = 0.0
    seed: int = 0
    push: tuple | None = None  # (time s, impulse N s, direction)
    overrides: tuple = ()  # ((node, name, value), ...) applied to the preset
    control_period_s: float | None = None
    latency_ms: float = 0.0
    jitter_ms: float = 0.0
    mass_scale: float = 1.0
    ground_stiffness: float = THESIS_STIFFNESS
    friction: float = ModelError().friction
    imu_noise_rad: float = 0.0
    target_lag_periods: int = 0
    actuators: str = ''   # a named actuator set or a file; '' for ideal torque sources

    def timing(self) -> LoopTiming:
        return LoopTiming(control_period_s=self.control_period_s,
                          latency_s=self.latency_ms / 1e3, jitter_s=self.jitter_ms / 1e3,
                          seed=self.seed, target_lag_periods=self.target_lag_periods)

    def model(self) -> ModelError:
        return ModelError(mass_scale=self.mass_scale, ground_stiffness=self.ground_stiffness,
                          friction=self.friction, imu_noise_rad=self.imu_noise_rad,
                          actuators=load_actuators(self.actuators) if self.actuators else None)

    def terrain(self) -> TerrainSpec:
        return TerrainSpec(self.kind, slope_deg=self.slope_deg, transition_m=self.transition_m,
                           roughness_m=self.roughness_m, seed=self.seed)

    def command(self) -> str:
        """The gait_eval command line of this run."""
        source = (f'--params {self.preset}' if self.preset.endswith(('.yaml', '.yml'))
                  else f'--preset {self.preset}')
        parts = ['scripts/run gait_tools gait_eval', source, f'--terrain {self.kind}']
        if self.kind in ('slope', 'slope_down_up'):
            parts.append(f'--slope-deg {self.slope_deg:g}')
        if self.kind == 'slope_down_up':
            parts.append(f'--transition-m {self.transition_m:g}')
        if self.kind == 'uneven':
            parts.append(f'--roughness {self.roughness_m:g} --seed {self.seed}')
        elif self.seed:
            parts.append(f'--seed {self.seed}')
        parts.append(f'--duration {self.duration_s:g}')
        if self.push:
            parts.append(f'--push-time {self.push[0]:g} --push-impulse {self.push[1]:g} '
                         f'--push-direction {self.push[2]}')
        default = Case('', '', '', 0.0)
        for name, flag in (('control_period_s', '--control-period'),
                           ('latency_ms', '--latency-ms'), ('jitter_ms', '--jitter-ms'),
                           ('mass_scale', '--mass-scale'),
                           ('ground_stiffness', '--ground-stiffness'),
                           ('friction', '--friction'), ('imu_noise_rad', '--imu-noise'),
                           ('target_lag_periods', '--target-lag-periods')):
            if getattr(self, name) != getattr(default, name):
                parts.append(f'{flag} {getattr(self, name):g}')
        if self.actuators:
            parts.append(f'--actuators {self.actuators}')
        command = ' '.join(parts) + ' --json'
        if self.overrides:
            changed = ', '.join(f'{node} {k}: {v}' for node, k, v in self.overrides)
            command += (f'   # with {changed} (in a copy of the preset file; a gait table '
                        'column: in every row)')
        return command


def robot_cases(preset: str, duration_s: float, actuators: tuple[str, ...] = ()) -> list[Case]:
    """Level ground under a real robot's timing and model error, with ideal torque sources
    (group 'robot') and then with each set of `actuators` (group 'actuated')."""
    ideal = _robot_cases(preset, duration_s)
    return ideal + [dataclasses.replace(c, group='actuated', actuators=name)
                    for name in actuators for c in ideal]


def _robot_cases(preset: str, duration_s: float) -> list[Case]:
    cases = []
    for period_ms in (1, 2, 5):
        for latency_ms in ROBOT_LATENCIES_MS:
            for jitter_ms in (0, 1):
                cases.append(Case('robot', f'{period_ms} ms period, {latency_ms} ms latency'
                                  + (f', {jitter_ms} ms jitter' if jitter_ms else ''), preset,
                                  duration_s, control_period_s=period_ms / 1e3,
                                  latency_ms=float(latency_ms), jitter_ms=float(jitter_ms)))
    for scale in (0.85, 1.15):
        cases.append(Case('robot', f'mass x{scale:g}', preset, duration_s, mass_scale=scale))
    for factor in (0.5, 1.0, 8.0):
        cases.append(Case('robot', f'ground stiffness x{factor:g}', preset, duration_s,
                          ground_stiffness=factor * THESIS_STIFFNESS))
    for mu in (0.6, 1.0):
        cases.append(Case('robot', f'friction {mu:g}', preset, duration_s, friction=mu))
    cases.append(Case('robot', 'IMU noise 0.01 rad', preset, duration_s, imu_noise_rad=0.01))
    return cases


def build_cases(preset: str, quick: bool, actuators: tuple[str, ...] = ()) -> list[Case]:
    """The runs of the envelope."""
    level_s, slope_s, push_s = (20.0, 15.0, 15.0) if quick else (60.0, 30.0, 20.0)
    cases = [Case('level', 'level', preset, level_s)]
    for transition in ((1.0,) if quick else (1.0, 2.0)):
        cases.append(Case('slope_down_up', f'10 deg, down {transition:g} m', preset, level_s,
                          'slope_down_up', 10.0, transition))
    if not quick:
        # the same V with a little IMU noise, five seeds: one run of a chaotic walk says little
        for transition in (1.0, 2.0):
            for seed in V_NOISE_SEEDS:
                cases.append(Case('v_noise', f'10 deg, down {transition:g} m, IMU noise '
                                  f'{V_NOISE_RAD:g} rad seed {seed}', preset, level_s,
                                  'slope_down_up', 10.0, transition, seed=seed,
                                  imu_noise_rad=V_NOISE_RAD))
    for slope in (5.0, -5.0, 10.0, -10.0):
        cases.append(Case('slope', f'{slope:+g} deg', preset, slope_s, 'slope', slope))
    for roughness in ROUGHNESS_M:
        for seed in (SEEDS[:2] if quick else SEEDS):
            cases.append(Case('uneven', f'{roughness * 1000:g} mm seed {seed}', preset, slope_s,
                              'uneven', roughness_m=roughness, seed=seed))
    times = PUSH_TIMES_S[:2] if quick else PUSH_TIMES_S
    for direction in PUSH_DIRECTIONS:
        for impulse in PUSH_IMPULSES_NS:
            for push_time in times:
                cases.append(Case('push', f'{direction} {impulse:g} N s at {push_time:g} s',
                                  preset, push_s, push=(push_time, impulse, direction)))
    cases.append(Case('thesis', 'thesis preset, level', 'thesis', 30.0))
    cases.append(Case('thesis', 'thesis preset, slope_down_up 10 deg', 'thesis', 30.0,
                      'slope_down_up', 10.0, 1.0))
    cases.append(Case('thesis', 'thesis, eq. 5.2 literal (v driven by u), level', 'thesis', 30.0,
                      overrides=((CPG, 'adaptation_source', 'membrane'),)))
    return (cases + robot_cases(preset, level_s, actuators)
            + ([] if quick else ablation_cases(preset)))


HIP_FEEDBACK_GAINS = (1.0, 1.5, 2.0, 4.0)
"""K_hp (eq. 5.8) values tried on the V besides the preset's own."""


def ablation_cases(preset: str, duration_s: float = 60.0) -> list[Case]:
    """The 10 deg V (1 m down, then up) with each slope term off in turn, all of them off
    (posture_controller.parameters.slope_term_ablations: those on in the preset), and other
    hip position feedback gains: what the slope result owes to what."""
    def v_case(label, overrides):
        return Case('ablation', label, preset, duration_s, 'slope_down_up', 10.0, 1.0,
                    overrides=tuple(overrides))
    cases = [v_case('the preset as it is', ())]
    for label, names in slope_term_ablations(load_preset(preset)[CONTROLLER]):
        cases.append(v_case(label, ((CONTROLLER, n, 0.0) for n in names)))
    for gain in HIP_FEEDBACK_GAINS:
        cases.append(v_case(f'hip position feedback K_hp {gain:g}',
                            ((CPG, 'feedback_hip_position_gain', gain),)))
    return cases


def run_case(case: Case) -> dict:
    """One run: the gait_eval summary plus the case."""
    warnings.simplefilter('ignore', OscillationConditionWarning)
    preset = load_preset(case.preset)
    for node, name, value in case.overrides:
        column = f'{TABLE_PREFIX}{name}'
        if column in preset[node]:   # a gait table's column: the value in every row
            preset[node][column] = [value] * len(preset[node][column])
        else:
            preset[node][name] = value
    loop = ClosedLoop(preset, case.terrain(), case.timing(), case.model())
    push = None if case.push is None else Push(*case.push)
    result = loop.run(case.duration_s, push=push)
    result['case'] = dataclasses.asdict(case)
    result['command'] = case.command()
    return result


def _f(value, digits=3):
    return 'n/a' if value is None else f'{value:.{digits}f}'


def _row(r: dict) -> str:
    fell = f"fell at {r['fall_time_s']:.2f} s" if r['fell'] else 'no fall'
    return (f"| {r['case']['label']} | {fell} | {r['distance_m']:+.2f} | "
            f"{r['mean_speed_mps']:+.3f} | {_f(r['stride_cv'])} | "
            f"{_f(r['cpg_frequency_hz'], 2)} | {_f(r['step_frequency_hz'], 2)} |")


def _upslope_slower(r: dict) -> bool:
    """Whether a slope_down_up run's CPG ran slower on the upslope (thesis Fig. 5.18)."""
    f_down, f_up = (s.get('cpg_frequency_hz') for s in v_segments(r))
    return f_down is not None and f_up is not None and 0 < f_up < f_down


def _walking(rows) -> int:
    """How many runs walked: no fall, at WALKING_MPS or faster."""
    return sum(not r['fell'] and r['mean_speed_mps'] >= WALKING_MPS for r in rows)


def _crosses(r: dict) -> bool:
    """Whether a slope_down_up run walked up the upslope without a fall (gait_search's
    `climbed`: stepping in place at its foot does not count)."""
    return not r['fell'] and climbed(v_segments(r)[1])


def _v_line(r: dict) -> str:
    """A slope_down_up run's rhythm and speed on each slope (thesis Fig. 5.17/5.18)."""
    down, up = v_segments(r)
    f_down, f_up = down.get('cpg_frequency_hz'), up.get('cpg_frequency_hz')
    lower = _upslope_slower(r)
    fell = f"fell at {r['fall_time_s']:.1f} s" if r['fell'] else 'no fall'
    if not r['fell']:
        fell += ', crosses' if _crosses(r) else ', does not cross'
    return (f"{fell}; down CPG {_f(f_down, 2)} Hz at {_f(down.get('mean_speed_mps'))} m/s "
            f"({_f(down.get('duration_s'), 1)} s), up CPG {_f(f_up, 2)} Hz at "
            f"{_f(up.get('mean_speed_mps'))} m/s ({_f(up.get('duration_s'), 1)} s); upslope "
            f"CPG slower: {'yes' if lower else 'no'}")


HEADER = ('| run | result | distance [m] | speed [m/s] | stride_cv | CPG [Hz] | steps [Hz] |\n'
          '|---|---|---|---|---|---|---|')


def _v_section(title: str, rows: list[dict]) -> list[str]:
    """A table of slope_down_up runs, then each run's rhythm and speed on both slopes."""
    return ([f'## {title}', HEADER] + [_row(r) for r in rows] + ['']
            + [f"- {r['case']['label']}: {_v_line(r)}" for r in rows] + [''])


def report(results: list[dict]) -> str:
    """Markdown tables of the envelope."""
    by_group: dict[str, list[dict]] = {}
    for r in results:
        by_group.setdefault(r['case']['group'], []).append(r)
    out = []
    level = by_group.get('level', [])
    if level:
        r = level[0]
        ok = (not r['fell'] and r['stride_cv'] is not None and r['stride_cv'] < 0.05
              and r['mean_speed_mps'] >= WALKING_MPS)
        out += [f"## Level ground ({r['case']['duration_s']:g} s)", HEADER, _row(r),
                f"targets (no fall, stride_cv < 0.05, speed >= {WALKING_MPS:.2f} m/s): "
                f"{'met' if ok else 'NOT met'}", '']
    sdu = by_group.get('slope_down_up', [])
    if sdu:
        out += _v_section('slope_down_up (10 deg down, then 10 deg up)', sdu)
    noisy = by_group.get('v_noise', [])
    if noisy:
        out += _v_section(f'The same V with {V_NOISE_RAD:g} rad of IMU noise, seeds '
                          f"{', '.join(str(k) for k in V_NOISE_SEEDS)}: "
                          f"{sum(not r['fell'] for r in noisy)}/{len(noisy)} without a fall, "
                          f"{sum(_crosses(r) for r in noisy)} crossing, "
                          f"{sum(_upslope_slower(r) for r in noisy)} with the upslope CPG "
                          'slower', noisy)
    ablation = by_group.get('ablation', [])
    if ablation:
        out += [f"## What the V owes to the terms beyond the thesis (10 deg, 1 m down, "
                f"{ablation[0]['case']['duration_s']:g} s)", '']
        out += [f"- {r['case']['label']}: {_v_line(r)}" for r in ablation]
        out.append('')
    for group, title in (('robot', "A real robot's loop and model error, level ground"),
                         ('slope', 'Plain slopes'), ('uneven', 'Uneven ground'),
                         ('thesis', 'Thesis preset (Table 5.2/5.3 verbatim)')):
        rows = by_group.get(group, [])
        if rows:
            survived = sum(not r['fell'] for r in rows)
            walking = ('' if group == 'slope'   # a walk up 10 deg is slower than level ground's
                       else f', {_walking(rows)} walking (>= {WALKING_MPS:.2f} m/s)')
            out += [f'## {title}: {survived}/{len(rows)} without a fall{walking}', HEADER]
            out += [_row(r) for r in rows]
            out.append('')
    actuated = by_group.get('actuated', [])
    if actuated:
        out += _actuated_section(by_group.get('robot', []), actuated)
    pushes = by_group.get('push', [])
    if pushes:
        out += ['## Pushes: runs without a fall / runs, per direction and impulse',
                '| direction | ' + ' | '.join(f'{i:g} N s' for i in PUSH_IMPULSES_NS) + ' |',
                '|---|' + '---|' * len(PUSH_IMPULSES_NS)]
        for direction in PUSH_DIRECTIONS:
            cells = []
            for impulse in PUSH_IMPULSES_NS:
                runs = [r for r in pushes if r['case']['push'][2] == direction
                        and r['case']['push'][1] == impulse]
                cells.append(f"{sum(not r['fell'] for r in runs)}/{len(runs)}" if runs else '-')
            out.append(f'| {direction} | ' + ' | '.join(cells) + ' |')
        out += ['', 'push times: ' + ', '.join(sorted({f"{r['case']['push'][0]:g} s"
                                                     for r in pushes})), '']
        out += ['<details><summary>every push run</summary>', '', HEADER]
        out += [_row(r) for r in pushes]
        out += ['', '</details>', '']
    out.append('Commands (one gait_eval run per row):')
    out += [f"    {r['command']}" for r in results]
    return '\n'.join(out)


def _cell(r: dict | None) -> str:
    if r is None:
        return '-'
    return (f"fell at {r['fall_time_s']:.1f} s" if r['fell']
            else f"no fall, {r['mean_speed_mps']:+.3f} m/s")


def _actuated_section(ideal: list[dict], actuated: list[dict]) -> list[str]:
    """The robot cases with each actuator set: one column per set, the ideal sources first."""
    sets = list(dict.fromkeys(r['case']['actuators'] for r in actuated))
    columns = [('ideal', {r['case']['label']: r for r in ideal})] + [
        (name, {r['case']['label']: r for r in actuated if r['case']['actuators'] == name})
        for name in sets]
    labels = list(dict.fromkeys(r['case']['label'] for r in ideal + actuated))
    counts = ', '.join(f"{name} {sum(not r['fell'] for r in rows.values())}/{len(rows)} "
                       f"({_walking(rows.values())} walking)" for name, rows in columns)
    out = [f"## The same with a robot's actuators (result, mean speed): {counts} without a "
           f'fall (walking: >= {WALKING_MPS:.2f} m/s)',
           '| run | ' + ' | '.join(name for name, _ in columns) + ' |',
           '|---|' + '---|' * len(columns)]
    out += [f'| {label} | ' + ' | '.join(_cell(rows.get(label)) for _, rows in columns) + ' |'
            for label in labels]
    return out + ['']


def _case_of(result: dict) -> Case:
    values = dict(result['case'])
    values['push'] = tuple(values['push']) if values['push'] else None
    values['overrides'] = tuple(tuple(item) for item in values['overrides'])
    return Case(**values)


def main(argv=None) -> int:
    parser = ArgumentParser(description=__doc__.split('\n')[0])
    group = parser.add_mutually_exclusive_group()
    group.add_argument('--preset', default='default', help='preset name (default)')
    group.add_argument('--params', default=None, help='a preset file')
    parser.add_argument('--jobs', type=integer(1, 1024), default=os.cpu_count() or 1)
    parser.add_argument('--quick', action='store_true', help='a smaller, shorter set')
    parser.add_argument('--robot-only', action='store_true',
                        help="only the real robot's timing and model error cases")
    parser.add_argument('--ablation-only', action='store_true',
                        help='only the V with the slope terms off in turn (ablation_cases)')
    parser.add_argument('--latency-ms', type=number(0.0, MAX_EXTRA_LATENCY_MS, 'ms'),
                        default=0.0,
                        help='every case with this command latency (and 1 ms of jitter)')
    parser.add_argument('--target-lag-periods', type=integer(*TARGET_LAG_RANGE_PERIODS),
                        default=0, metavar='N',
                        help='every case with the CPG targets of N states before (1: the '
                        'pipelined sync loop)')
    parser.add_argument('--actuators', default=','.join(NAMED_SETS), metavar='NAME,...',
                        help='the actuator sets (named or files) the robot cases run with too, '
                        "one column each; 'none' for none (default: every named set, "
                        f"{','.join(NAMED_SETS)})")
    parser.add_argument('--json', default=None,
                        help='also write every result here (rewritten as each run ends)')
    args = parser.parse_args(argv)
    flag, preset = ('--params', args.params) if args.params else ('--preset', args.preset)
    try:   # fail early on a bad name, file or value, as scripts/walk does
        check_preset(preset, TerrainSpec(), flag)
    except ValueError as exc:
        parser.error(str(exc))
    actuators = () if args.actuators == 'none' else tuple(args.actuators.split(','))
    for name in actuators:
        try:
            load_actuators(name)
        except ValueError as exc:
            parser.error(f'--actuators: {exc}')
    problem = args.json and unwritable_folder(Path(args.json).absolute().parent)
    if problem:   # before the runs, not after them
        parser.error(f'--json {args.json}: {problem}')
    if args.robot_only:
        cases = robot_cases(preset, 20.0 if args.quick else 60.0, actuators)
    elif args.ablation_only:
        cases = ablation_cases(preset)
    else:
        cases = build_cases(preset, args.quick, actuators)
    if args.latency_ms:
        cases = [dataclasses.replace(c, latency_ms=c.latency_ms + args.latency_ms,
                                     jitter_ms=c.jitter_ms + 1.0)
                 if c.group != 'thesis' else c for c in cases]
    if args.target_lag_periods:
        cases = [dataclasses.replace(c, target_lag_periods=args.target_lag_periods)
                 if c.group != 'thesis' else c for c in cases]
    start = time.time()
    results = []
    order = {case: k for k, case in enumerate(cases)}
    with multiprocessing.get_context('spawn').Pool(max(1, args.jobs)) as pool:
        for k, result in enumerate(pool.imap_unordered(run_case, cases), 1):
            results.append(result)
            results.sort(key=lambda r: order[_case_of(r)])
            if args.json:   # as they come: a run that stops early keeps what it measured
                _write_json(args.json, results)
            print(f"\r[{k}/{len(cases)}] {time.time() - start:5.0f} s  "
                  f"{result['case']['group']}: {result['case']['label']:<28}", end='',
                  file=sys.stderr, flush=True)
    print('', file=sys.stderr)
    print(f'# Walking envelope of preset {preset!r} ({len(cases)} runs, '
          f'{time.time() - start:.0f} s wall on {args.jobs} processes)\n')
    print(report(results))
    return 0


def _write_json(path: str, results: list[dict]) -> None:
    """Every result so far, in the cases' order (replaced whole: never half a file)."""
    part = Path(path).with_name(Path(path).name + '.part')
    with open(part, 'w', encoding='utf-8') as stream:
        json.dump(results, stream, indent=1)
    part.replace(path)


if __name__ == '__main__':
    sys.exit(main())
