"""The gait_search command line: options, the study's settings, the worker pool, the preset
written at the end (the tool is described in gait_tools.gait_search)."""
from __future__ import annotations

import argparse
import datetime
import math
import multiprocessing
import os
import shlex
import sys
import time
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from node_support.cli import unwritable_folder

from gait_tools.harness import load_preset
from gait_tools.gait_search.preset_file import (SIGNIFICANT_DIGITS, describe_rollouts, history_path,
                                                write_preset)
from gait_tools.gait_search.scenarios import DEFAULT_SCENARIOS, SCENARIOS
from gait_tools.gait_search.space import (CPG, GAIT_TABLE, MATSUOKA, SPACES, Space,
                                          apply_overrides, nominal_preset, search_base)
from gait_tools.gait_search.study import (StopSignals, WorkerJob, cmaes_start, describe_runs,
                                          make_sampler, make_storage, record_run, run_tag,
                                          run_worker, set_pop_lock, split_trials, study_runs,
                                          warm_start_points)


DEFAULT_STORAGE = 'sqlite:///runs/search/study.db'
DEFAULT_STUDY = 'gait'
DEFAULT_BASE = 'thesis'
DEFAULT_DURATION_S = 10.0
DEFAULT_MODEL = MATSUOKA.model
DEFAULT_SAMPLER = 'tpe'
STARTUP_TRIALS = {'tpe': 40, 'cmaes': 1, 'random': 0}
"""--startup-trials when not given, per sampler: TPE models the results once the study has 40
finished trials, drawn at random before; CMA-ES is a local search from the warm-start point, so
it starts there at once (with 40, a study's first 40 trials were random draws over the whole
space)."""


def build_parser() -> argparse.ArgumentParser:
    """The gait_search command line."""
    parser = argparse.ArgumentParser(
        prog='gait_search',
        description='search CPG, feedback and controller parameters that walk (thesis section 6.2)')
    parser.add_argument('--trials', type=int, default=100,
                        help='trials to run in this invocation, over all workers (100)')
    parser.add_argument('--timeout', type=float, default=None,
                        help='stop starting trials after this many seconds (none)')
    parser.add_argument('--jobs', type=int, default=os.cpu_count() or 1,
                        help='worker processes (default: every core)')
    parser.add_argument('--seed', type=int, default=0, help='sampler seed (0)')
    parser.add_argument('--storage', default=DEFAULT_STORAGE,
                        help=f'optuna RDB storage URL ({DEFAULT_STORAGE})')
    parser.add_argument('--study', default=DEFAULT_STUDY,
                        help=f'study name; an existing one is resumed ({DEFAULT_STUDY})')
    parser.add_argument('--model', choices=tuple(SPACES), default=None,
                        help='the CPG model whose search space is searched (new study: '
                        f'{DEFAULT_MODEL}; resumed: the study\'s); --list prints its space')
    parser.add_argument('--base', default=None,
                        help=f'preset whose other values the result keeps (new study: '
                        f'{DEFAULT_BASE}; resumed: the study\'s)')
    parser.add_argument('--scenarios', default=None,
                        help=f'rollouts of the objective, from: {", ".join(SCENARIOS)} '
                        f'(new study: {",".join(DEFAULT_SCENARIOS)}; resumed: the study\'s)')
    parser.add_argument('--duration', type=float, default=None,
                        help=f'sim time of each rollout [s] (new study: '
                        f'{DEFAULT_DURATION_S:g}; resumed: the study\'s)')
    parser.add_argument('--sampler', choices=('tpe', 'random', 'cmaes'), default=None,
                        help="optuna sampler (new study: tpe; resumed: its last run's; "
                             "'cmaes' starts at the warm-start point: a local search around a "
                             'walking gait)')
    parser.add_argument('--startup-trials', type=int, default=None,
                        help='trials of the study drawn at random before the sampler models '
                        'the results (TPE: 40, CMA-ES: 1)')
    parser.add_argument('--warm-start', default=None, metavar='STUDY',
                        help='a new study first tries the best --warm-start-trials points of '
                        'this other study (same storage), clipped into the current ranges')
    parser.add_argument('--warm-start-trials', type=int, default=5)
    parser.add_argument('--warm-start-preset', default=None, metavar='PRESET',
                        help='a new study first tries the search point of this preset (name '
                        'or file; Space.point_of), e.g. the current default')
    parser.add_argument('--search-only', default=None, metavar='NAME,NAME,...',
                        help='search only these parameters of the space; a new study holds '
                        'the others at the point of --warm-start-preset (e.g. new gains for '
                        "the default's rhythm); with controller numbers only, every trial "
                        "runs that preset's CPG section as it is (its gait table too)")
    parser.add_argument('--out', default=None, help='write the best trial as this preset')
    parser.add_argument('--trial', type=int, default=None, metavar='N',
                        help='with --out: write trial N instead of the best (e.g. one chosen on '
                        'held-out runs such as bench/walking_envelope.py)')
    parser.add_argument('--note', default=None,
                        help='with --out: a line for the preset header (e.g. why this trial)')
    parser.add_argument('--quiet', action='store_true', help='no per-trial progress lines')
    parser.add_argument('--list', action='store_true',
                        help='print the search space and every scenario, then exit')
    return parser


def _check_args(parser, args) -> list[str]:
    if args.trials < 0:
        parser.error(f'--trials={args.trials} must be >= 0')
    if args.jobs < 1:
        parser.error(f'--jobs={args.jobs} must be >= 1')
    if args.timeout is not None and not args.timeout > 0:
        parser.error(f'--timeout={args.timeout} must be > 0 s')
    if args.duration is not None and not (math.isfinite(args.duration)
                                          and 0 < args.duration <= 600):
        parser.error(f'--duration={args.duration} s out of range (0, 600]')
    if args.startup_trials is not None and args.startup_trials < 0:
        parser.error(f'--startup-trials={args.startup_trials} must be >= 0')
    if args.trial is not None and (args.out is None or args.trials != 0):
        parser.error('--trial N writes a chosen trial: use it with --out and --trials 0')
    problem = args.out and unwritable_folder(Path(args.out).absolute().parent)
    if problem:   # before the search, which may take hours
        parser.error(f'--out {args.out}: {problem}')
    if args.scenarios is None:
        return None
    names = [n.strip() for n in args.scenarios.split(',') if n.strip()]
    unknown = [n for n in names if n not in SCENARIOS]
    if unknown or not names:
        parser.error(f'--scenarios: unknown {unknown or "(none given)"}; known: '
                     f'{", ".join(SCENARIOS)}')
    return names


def _settle_settings(args, scenarios: list[str] | None, stored: Mapping[str, Any]
                     ) -> tuple[dict[str, Any], list[str]]:
    """The study's settings: given options, else the stored ones, else the defaults.

    Returns (settings, conflicts): conflicts name the options that differ from the stored
    study (scores under other rollouts or another search space would not compare).
    """
    space = SPACES[args.model or stored.get('model', DEFAULT_MODEL)]
    asked = {'model': space.model, 'search_space_version': space.version, 'base': args.base,
             'scenarios': scenarios, 'duration_s': args.duration,
             'search_only': (None if args.search_only is None
                             else sorted(args.search_only.split(',')))}
    defaults = {'base': DEFAULT_BASE, 'scenarios': list(space.scenarios or DEFAULT_SCENARIOS),
                'duration_s': DEFAULT_DURATION_S, 'search_only': None}
    settings, conflicts = {}, []
    for key, value in asked.items():
        if value is None:
            value = stored.get(key, defaults.get(key))
        elif key in stored and stored[key] != value:
            conflicts.append(f'{key}: study has {stored[key]!r}, asked {value!r}')
        settings[key] = value
    return settings, conflicts


def _held_cpg_words(runs) -> str:
    """For a controller-only study's preset: whose cpg_node section its trials ran."""
    source = next((run['warm_start_preset'] for run in runs if run.get('warm_start_preset')),
                  None)
    return (", its cpg_node section replaced by the warm-start preset's"
            + (f' ({source})' if source else '') + ', held as it is')


def main(argv=None) -> int:
    """Entry point of the gait_search CLI."""
    parser = build_parser()
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    if args.list:
        print('\n'.join(describe_search(SPACES[args.model or DEFAULT_MODEL])))
        return 0
    scenarios = _check_args(parser, args)
    import optuna
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    try:
        make_sampler(args.sampler or DEFAULT_SAMPLER, args.seed, args.startup_trials or 0)
        storage = make_storage(args.storage)
    except ValueError as exc:
        print(f'gait_search: error: {exc}', file=sys.stderr)
        return 2
    study = optuna.create_study(storage=storage, study_name=args.study, direction='maximize',
                                load_if_exists=True)
    settings, conflicts = _settle_settings(args, scenarios, study.user_attrs)
    if args.sampler is None:   # a resumed study goes on as its last run searched
        runs = study_runs(study)
        args.sampler = (runs[-1].get('sampler') if runs else None) or DEFAULT_SAMPLER
    if args.startup_trials is None:
        args.startup_trials = STARTUP_TRIALS[args.sampler]
    if args.trials == 0 and 'search_space_version' in study.user_attrs:
        # Only writing a preset: nothing is scored, so a study of an older search space is
        # fine (its trials' missing controller keys keep the base's values).
        conflicts = [c for c in conflicts if not c.startswith('search_space_version')]
        settings['search_space_version'] = study.user_attrs['search_space_version']
    if conflicts:
        print(f'gait_search: error: study {args.study!r} was made with other settings ('
              f'{"; ".join(conflicts)}). Scores would not compare: use another --study.',
              file=sys.stderr)
        return 2
    args.base, scenarios, args.duration = (settings['base'], settings['scenarios'],
                                           settings['duration_s'])
    space = SPACES[settings['model']]
    try:
        base = search_base(load_preset(args.base))
        if space is GAIT_TABLE:   # its rows are relative to the base's nominal gait
            space.overrides(space.point_of(base), base)
    except (ValueError, FileNotFoundError) as exc:
        print(f'gait_search: error: {exc}', file=sys.stderr)
        return 2
    fixed = dict(study.user_attrs.get('fixed', {}))
    if settings['search_only'] and not fixed:
        unknown = sorted(set(settings['search_only']) - set(space.by_name))
        if unknown or not args.warm_start_preset or len(study.trials):
            print('gait_search: error: --search-only needs a new study, names of the search '
                  f'space (unknown: {unknown}) and --warm-start-preset for the others',
                  file=sys.stderr)
            return 2
        try:
            point = space.point_of(load_preset(args.warm_start_preset))
        except (ValueError, KeyError, FileNotFoundError) as exc:
            print(f'gait_search: error: --warm-start-preset {args.warm_start_preset}: {exc}',
                  file=sys.stderr)
            return 2
        fixed = {name: value for name, value in point.items()
                 if name not in settings['search_only']}
        study.set_user_attr('fixed', fixed)
        if set(settings['search_only']) <= set(space.controller_names):
            # controller numbers only: every trial runs the warm-start preset's CPG as it is
            study.set_user_attr('fixed_cpg', dict(load_preset(args.warm_start_preset)[CPG]))
    fixed_cpg = study.user_attrs.get('fixed_cpg')
    if fixed_cpg is not None:
        base = {**base, CPG: dict(fixed_cpg)}
        space = space.controller_only()
    for key, value in settings.items():
        study.set_user_attr(key, value)
    done_before = len(study.trials)
    queued: list[dict[str, float]] = []   # warm-start points, best first
    if args.warm_start and done_before == 0 and args.trials > 0:
        try:
            points = warm_start_points(storage, args.warm_start, args.warm_start_trials, space)
        except KeyError:
            print(f'gait_search: error: --warm-start: no study {args.warm_start!r} in '
                  f'{args.storage}', file=sys.stderr)
            return 2
        for point in points:
            study.enqueue_trial({**point, **fixed})
        queued += points
        print(f'gait_search: warm start: {len(points)} points of study {args.warm_start!r} '
              'queued', file=sys.stderr)
    if args.warm_start_preset and done_before == 0 and args.trials > 0:
        try:
            point = space.point_of(load_preset(args.warm_start_preset))
            study.enqueue_trial({**point, **fixed})
            queued.insert(0, point)
        except (ValueError, KeyError) as exc:
            print(f'gait_search: error: --warm-start-preset {args.warm_start_preset}: {exc}',
                  file=sys.stderr)
            return 2
        print(f'gait_search: warm start: the point of preset {args.warm_start_preset!r} queued',
              file=sys.stderr)
    if not queued and done_before:
        # A resumed study: CMA-ES restores its state only at the end of a generation (about 14
        # trials here), so a search stopped earlier would restart at the middle of the ranges;
        # it restarts at the study's first warm-start point instead.
        queued = [dict(t.params) for t in study.trials
                  if 'fixed_params' in t.system_attrs and t.params][:1]
    started = time.time()
    run = run_tag(started)
    interrupted = False
    if args.trials > 0:
        print(f'gait_search: study {args.study!r} in {args.storage}: {done_before} trials so far;'
              f' running {args.trials} more on {args.jobs} worker(s), sampler {args.sampler}, '
              f'seed {args.seed}, rollouts {", ".join(scenarios)} of {args.duration:g} s',
              file=sys.stderr, flush=True)
        jobs = [WorkerJob(k, args.storage, args.study, args.sampler, args.seed,
                          args.startup_trials, n, args.timeout, base, tuple(scenarios),
                          args.duration, started, args.quiet, fixed,
                          cmaes_start(queued[0], fixed, space) if queued else None, run,
                          space.model, fixed_cpg is not None)
                for k, n in enumerate(split_trials(args.trials, args.jobs)) if n > 0]
        stop = StopSignals()
        try:
            if len(jobs) == 1:
                run_worker(jobs[0])
            else:
                context = multiprocessing.get_context('spawn')
                with context.Pool(len(jobs), initializer=set_pop_lock,
                                  initargs=(context.Lock(),)) as pool:
                    pool.map(run_worker, jobs, chunksize=1)
        except KeyboardInterrupt:
            print(f'\ngait_search: interrupted ({stop.name}); finished trials are in the study',
                  file=sys.stderr)
            interrupted = True
        finally:
            stop.restore()
    elapsed = time.time() - started
    study = optuna.load_study(study_name=args.study, storage=make_storage(args.storage))
    command = 'gait_search ' + ' '.join(shlex.quote(a) for a in
                                        (sys.argv[1:] if argv is None else argv))
    # this invocation's trials only: other processes may work on the same study meanwhile
    new_trials = sum(t.user_attrs.get('run') == run for t in study.trials)
    if new_trials > 0:
        record_run(study, run, {'command': command, 'seed': args.seed, 'jobs': args.jobs,
                                'sampler': args.sampler,
                                'startup_trials': args.startup_trials, 'trials': new_trials,
                                'started': started, 'wall_s': round(elapsed, 1),
                                'finished': _now(),
                                'warm_start': args.warm_start if done_before == 0 else None,
                                'warm_start_preset': (args.warm_start_preset
                                                      if done_before == 0 else None),
                                **({'note': f'interrupted ({stop.name})'}
                                   if interrupted else {})})
    if interrupted:
        return 128 + stop.signum
    complete = [t for t in study.trials if t.value is not None]
    print(f'gait_search: {new_trials} trials in {elapsed:.0f} s; the study has '
          f'{len(complete)} complete trials', file=sys.stderr)
    if not complete:
        print('gait_search: no complete trial yet; nothing to write', file=sys.stderr)
        return 1 if args.out else 0
    best = study.best_trial
    if args.trial is not None:
        chosen = [t for t in complete if t.number == args.trial]
        if not chosen:
            print(f'gait_search: error: --trial {args.trial}: no complete trial with that number '
                  f'in study {args.study!r}', file=sys.stderr)
            return 2
        best = chosen[0]
    if 'not_oscillating' in best.user_attrs:
        print(f'gait_search: no trial with an oscillating CPG yet (best trial {best.number}: '
              f"{best.user_attrs['not_oscillating']}); nothing to write", file=sys.stderr)
        return 1 if args.out else 0
    rollouts = best.user_attrs.get('rollouts', {})
    which = 'best trial' if args.trial is None else 'trial'
    summary = [f'{which} {best.number}: score {best.value:+.4f}'] + describe_rollouts(rollouts)
    print('\n'.join(summary))
    if args.out:
        name = Path(args.out).name
        runs = study_runs(study)
        seeds = ', '.join(str(s) for s in sorted({run['seed'] for run in runs}))
        header = [
            f'{name}: found by gait_search, {which} {best.number} of study {args.study!r} '
            f'(score {best.value:+.3f}; {len(complete)} complete trials, seed {seeds}, '
            f'{space.model} search space v{settings["search_space_version"]}). Written by:',
            f'  {command}',
            'A ROS 2 params file for cpg_node and posture_controller_node (--ros-args '
            f'--params-file {name}) and gait_eval (--params {name}).',
            f'Base preset {args.base}{_held_cpg_words(runs) if fixed_cpg is not None else ""}: '
            'values marked searched, derived or fixed were set by the search, the others are '
            'the base\'s. Floats rounded to '
            f'{SIGNIFICANT_DIGITS} significant digits, units in brackets.',
            isolated_cpg_line(space, best.params, base),
            f'The rollouts it was scored on and the search runs behind it: '
            f'{history_path(name).name}.',
        ] + ([f'Note: {args.note}'] if args.note else [])
        history = [
            f'How {name} was found: gait_search, written {_now()} by',
            f'  {command}',
            f'Objective: gait_tools.gait_search.scoring.trial_score ({space.model} search '
            f'space v{settings["search_space_version"]}) of the rollout scores (rollout_score; '
            'speed_tracking_score for rollouts with commanded speeds) over '
            f'{", ".join(scenarios)}, {args.duration:g} s each unless the rollout sets its own '
            '(gait_search --list).',
            f'{which.capitalize()} {best.number} of study {args.study!r} ({len(complete)} '
            f'complete trials; the best scores {study.best_value:+.4f}), score '
            f'{best.value:+.4f}; its rollouts:',
        ] + describe_rollouts(rollouts) + [
            'Search runs, oldest first (warm starts seed a new study with the previous study\'s '
            'best points):',
        ] + describe_runs(storage, args.study) + ([f'Note: {args.note}'] if args.note else [])
        try:
            write_preset(args.out, base, best.params, header, history, space)
        except OSError as exc:   # e.g. the folder went away during the search
            print(f'gait_search: cannot write {exc.filename or args.out}: {exc.strerror}',
                  file=sys.stderr)
            return 1
        print(f'gait_search: wrote {args.out} and {history_path(args.out)}', file=sys.stderr)
    return 0


def isolated_cpg_line(space: Space, values, base) -> str:
    """The preset header's line on the point's CPG alone (no feedback) at its nominal speed:
    its frequency and left hip and knee half-ranges, measured
    (cpg_generator.rhythm.probe_network)."""
    from cpg_generator.rhythm import probe_network
    preset = nominal_preset(apply_overrides(base, space.overrides(values, base)))
    probe = probe_network(preset[CPG])
    return (f"Isolated CPG (no feedback): {probe['frequency_hz']:.3f} Hz, hip target "
            f"+-{probe['hip_amplitude']:.3f} rad, knee +-{probe['knee_amplitude']:.3f} rad "
            '(before the joint limits).')


def describe_search(space: Space = MATSUOKA) -> list[str]:
    """`--list`: every searched number of `space` (range, scale, why) and every scenario, the
    defaults marked."""
    lines = [f'{space.model} search space v{space.version}: {len(space.parameters)} numbers '
             '(log: sampled on a log scale)']
    for p in space.parameters:
        lines.append(f'  {p.name} [{p.low:g}, {p.high:g}]{" log" if p.log else ""}: {p.why}')
    lines.append(f'scenarios ({len(SCENARIOS)}; * = a new study\'s default, --scenarios)')
    for name, scenario in SCENARIOS.items():
        mark = '*' if name in (space.scenarios or DEFAULT_SCENARIOS) else ' '
        lines.append(f'{mark} {name}: {scenario.describe()}')
    return lines


def _now() -> str:
    return datetime.datetime.now(datetime.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')
