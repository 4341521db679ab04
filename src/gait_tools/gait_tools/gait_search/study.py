"""The optuna side of gait_search: the objective, storage, samplers, worker processes, warm
starts, stop signals and the provenance of a study's runs."""
from __future__ import annotations

import dataclasses
import os
import math
import signal
import socket
import sys
import time
import warnings
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from cpg_generator.conditions import OscillationConditionWarning
from cpg_generator.rhythm import NotOscillating
from cpg_generator.speed import nominal_values

from gait_tools.gait_search.scenarios import SCENARIOS
from gait_tools.gait_search.scoring import GATE_SCENARIO, NOT_OSCILLATING_SCORE, evaluate_preset
from gait_tools.gait_search.space import (CONTROLLER, CPG, MATSUOKA, SPACES, SearchParameter,
                                          Space, apply_overrides, controller_from_search_point,
                                          pd_point)


def suggest(trial, fixed: Mapping[str, float] | None = None,
            space: Space = MATSUOKA) -> dict[str, float]:
    """Sample one point of `space` from an optuna trial; the names in `fixed` keep their
    value there (a one-value range, so the trial's params hold the whole point)."""
    fixed = fixed or {}
    return {p.name: (trial.suggest_float(p.name, fixed[p.name], fixed[p.name])
                     if p.name in fixed else
                     trial.suggest_float(p.name, p.low, p.high, log=p.log))
            for p in space.parameters}


class Objective:
    """Picklable optuna objective: base preset + a search point, scored by evaluate_preset."""

    def __init__(self, base: Mapping[str, Mapping[str, Any]], scenario_names: Sequence[str],
                 duration_s: float, fixed: Mapping[str, float] | None = None,
                 run: str | None = None, model: str = MATSUOKA.model, keep_cpg: bool = False):
        self.base = base
        self.model = model   # the space by name: the objective is pickled to the workers
        self.keep_cpg = keep_cpg   # a controller-only search: the base's CPG as it is
        self.run = run   # the invocation's tag on each of its trials (see run_tag)
        self.fixed = dict(fixed or {})
        self.scenarios = [SCENARIOS[name].with_duration(duration_s) for name in scenario_names]
        self.duration_s = duration_s

    def __call__(self, trial) -> float:
        if self.run:
            trial.set_user_attr('run', self.run)
        space = SPACES[self.model]
        if self.keep_cpg:
            space = space.controller_only()
        values = suggest(trial, self.fixed, space)
        try:
            cpg, probe = space.cpg_of(values, nominal_values(self.base.get(CPG, {})))
        except NotOscillating as exc:
            trial.set_user_attr('not_oscillating', str(exc))
            return NOT_OSCILLATING_SCORE
        if probe:
            trial.set_user_attr('probe', probe)
        preset = apply_overrides(self.base, {CPG: cpg,
                                             CONTROLLER: controller_from_search_point(values)})
        result = evaluate_preset(preset, self.scenarios, self.duration_s)
        trial.set_user_attr('rollouts', result['rollouts'])
        return result['score']


STORAGE_ATTEMPTS = 5
"""How often make_storage tries to open a storage whose tables another process is creating."""


def make_storage(url: str):
    """An optuna RDBStorage for `url`; SQLite gets WAL journaling, a long lock timeout and its
    directory made. Workers started at once on a new database (several machines on one
    PostgreSQL) race to create optuna's tables: the loser's error is retried, up to
    STORAGE_ATTEMPTS times, 0.5 s apart; a storage that cannot be opened raises ValueError."""
    import sqlalchemy.exc
    for attempt in range(STORAGE_ATTEMPTS):
        try:
            return _open_storage(url)
        except sqlalchemy.exc.SQLAlchemyError as exc:
            if attempt == STORAGE_ATTEMPTS - 1:
                raise ValueError(f'--storage {url}: {type(exc).__name__}: '
                                 f'{str(exc).splitlines()[0]}') from exc
            time.sleep(0.5)


def _open_storage(url: str):
    import optuna
    engine_kwargs = None
    if url.startswith('sqlite:///'):
        path = url[len('sqlite:///'):]
        if path and path != ':memory:':
            Path(path).parent.mkdir(parents=True, exist_ok=True)
        # several worker processes write one file: wait for the lock instead of failing
        engine_kwargs = {'connect_args': {'timeout': 120}}
        _tune_sqlite_connections()
    with warnings.catch_warnings():
        warnings.simplefilter('ignore', optuna.exceptions.ExperimentalWarning)
        # A heartbeat lets the other workers mark a killed worker's trial as failed.
        return optuna.storages.RDBStorage(url, engine_kwargs=engine_kwargs,
                                          heartbeat_interval=30, grace_period=120)


_SQLITE_TUNED = False


def _tune_sqlite_connections() -> None:
    """WAL journal and synchronous=NORMAL on every SQLite connection of this process.

    optuna commits once per suggested value; with SQLite's default rollback journal each
    commit is an fsync (~15 ms here), i.e. 0.3 s per 22-parameter trial. WAL makes commits
    cheap and lets readers and the writer of several worker processes overlap.
    """
    global _SQLITE_TUNED
    if _SQLITE_TUNED:
        return
    import sqlite3

    import sqlalchemy

    def on_connect(connection, _record):
        if isinstance(connection, sqlite3.Connection):
            cursor = connection.cursor()
            cursor.execute('PRAGMA journal_mode=WAL')
            cursor.execute('PRAGMA synchronous=NORMAL')
            cursor.close()

    sqlalchemy.event.listen(sqlalchemy.engine.Engine, 'connect', on_connect)
    _SQLITE_TUNED = True


CMAES_SIGMA0 = 0.05
"""CMA-ES's initial step, as a share of each searched range (log ranges in log space): with a
warm start, the first generations sample near the warm-start point. In 23 dimensions TPE's
random start-up found nothing that walks in 267 trials (almost every random point falls), so
a local search around a walking point needs the evolution strategy; with a step of 0.1 none of
85 trials around the default scored better than it (a walking point is a narrow optimum).
(optuna deprecated CmaEsSampler's x0 and sigma0 in 4.9 for removal in 6; requirements pin
5.1, and make_sampler silences those two warnings.)"""


def cmaes_start(point: Mapping[str, float], fixed: Mapping[str, float],
                space: Space = MATSUOKA) -> dict[str, float]:
    """CMA-ES's first mean: `point`'s searched values (the names not in `fixed`), each name
    the point lacks at the middle of its range (geometric for log ranges)."""
    def middle(p: SearchParameter) -> float:
        return math.sqrt(p.low * p.high) if p.log else 0.5 * (p.low + p.high)
    return {p.name: float(point.get(p.name, middle(p))) for p in space.parameters
            if p.name not in fixed}


def make_sampler(kind: str, seed: int, startup_trials: int,
                 x0: Mapping[str, float] | None = None):
    """The optuna sampler: 'tpe' (multivariate, constant liar), 'random' or 'cmaes' (started
    at `x0`, the warm-start point's searched values, with step CMAES_SIGMA0; at the middle of
    the ranges without one)."""
    import optuna
    if kind == 'tpe':
        return optuna.samplers.TPESampler(seed=seed, multivariate=True, constant_liar=True,
                                          n_startup_trials=startup_trials)
    if kind == 'random':
        return optuna.samplers.RandomSampler(seed=seed)
    if kind == 'cmaes':
        with warnings.catch_warnings():   # x0 and sigma0's deprecation: see CMAES_SIGMA0
            warnings.filterwarnings('ignore', r'`(x0|sigma0)` has been deprecated',
                                    FutureWarning)
            return optuna.samplers.CmaEsSampler(seed=seed, n_startup_trials=startup_trials,
                                                x0=dict(x0) if x0 else None,
                                                sigma0=CMAES_SIGMA0 if x0 else None)
    raise ValueError(f"sampler={kind!r} not one of ('tpe', 'random', 'cmaes')")


@dataclasses.dataclass(frozen=True)
class WorkerJob:
    """What one worker process runs (picklable)."""

    index: int
    storage: str
    study: str
    sampler: str
    seed: int
    startup_trials: int
    trials: int
    timeout_s: float | None
    base: dict
    scenarios: tuple[str, ...]
    duration_s: float
    started: float
    quiet: bool
    fixed: dict
    x0: dict | None = None  # where CMA-ES starts (the warm-start point's searched values)
    run: str | None = None  # the invocation's tag on each of its trials (run_tag)
    model: str = MATSUOKA.model  # the CPG model whose space is searched (SPACES)
    keep_cpg: bool = False  # controller numbers only: the base's CPG section as it is


def run_tag(started: float) -> str:
    """A tag naming one gait_search invocation (host, process, start time): its trials carry
    it, so a run on a study that other processes or machines work on at the same time counts
    only its own trials."""
    return f'{socket.gethostname()}:{os.getpid()}:{started:.3f}'


def _progress_callback(job: WorkerJob):
    def callback(study, trial):
        if job.quiet:
            return
        try:
            best = study.best_trial
            best_text = f'best {best.value:+.3f} (trial {best.number})'
        except ValueError:
            best_text = 'best n/a'
        value = 'failed' if trial.value is None else f'{trial.value:+.3f}'
        level = (trial.user_attrs.get('rollouts') or {}).get(GATE_SCENARIO) or {}
        walk = ''
        if level and not level.get('skipped'):
            walk = (f"  level {level['distance_m']:+.2f} m"
                    f"{' FELL' if level['fell'] else ''}")
        print(f'[gait_search w{job.index}] trial {trial.number:4d}: score {value}{walk};  '
              f'{best_text};  {time.time() - job.started:6.0f} s', file=sys.stderr, flush=True)
    return callback


_POP_LOCK = None
"""The lock this invocation's worker processes share (set_pop_lock, the pool's initializer)."""


def set_pop_lock(lock) -> None:
    """Give this worker process the invocation's lock around taking a queued trial."""
    global _POP_LOCK
    _POP_LOCK = lock


def _pop_under_lock(study, lock) -> None:
    """Make `study` take its queued (warm-start) trials one worker at a time.

    optuna hands a queued trial to a worker by reading it as WAITING and writing RUNNING, made
    atomic with SELECT ... FOR UPDATE, which SQLite does not have: two workers could both take
    the one warm-start trial, and the second then failed the whole search ("Cannot tell a
    COMPLETE trial"; optuna issue 4621). Measured here: 2 workers taking 60 queued trials of a
    SQLite study took 4 of them twice. Under one lock per invocation, none. (Separate
    invocations on one study get no lock: on PostgreSQL, as test_gait_search_postgres runs
    them, FOR UPDATE does the same.) Study._pop_waiting_trial_id is optuna's, pinned at 5.1.
    """
    pop = study._pop_waiting_trial_id

    def locked_pop():
        with lock:
            return pop()
    study._pop_waiting_trial_id = locked_pop


def run_worker(job: WorkerJob) -> int:
    """One worker: optimize `job.trials` trials (or until the timeout) on the shared study."""
    import optuna
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    warnings.simplefilter('ignore', OscillationConditionWarning)
    study = optuna.load_study(study_name=job.study, storage=make_storage(job.storage),
                              sampler=make_sampler(job.sampler, job.seed * 1000 + job.index,
                                                   job.startup_trials, job.x0))
    if _POP_LOCK is not None:
        _pop_under_lock(study, _POP_LOCK)
    timeout = None
    if job.timeout_s is not None:
        timeout = max(job.timeout_s - (time.time() - job.started), 0.0)
        if timeout <= 0.0:
            return 0
    if job.trials <= 0:
        return 0
    study.optimize(Objective(job.base, job.scenarios, job.duration_s, job.fixed, job.run,
                             job.model, job.keep_cpg),
                   n_trials=job.trials,
                   timeout=timeout, callbacks=[_progress_callback(job)])
    return 0


def warm_start_points(storage, study_name: str, count: int,
                      space: Space = MATSUOKA) -> list[dict[str, float]]:
    """The `count` best complete trials of another study as points of `space`.

    Values are clipped into the current ranges; PD gains searched as kp and kd (before v10)
    are converted (pd_point); parameters the other study lacks are left to the sampler. Raises
    KeyError when there is no such study.
    """
    import optuna
    study = optuna.load_study(study_name=study_name, storage=storage)
    complete = sorted((t for t in study.trials
                       if t.value is not None and 'not_oscillating' not in t.user_attrs),
                      key=lambda t: t.value, reverse=True)[:max(count, 0)]
    points = []
    for trial in complete:
        params = {**pd_point(trial.params), **trial.params}
        points.append({p.name: min(max(float(params[p.name]), p.low), p.high)
                       for p in space.parameters if p.name in params})
    return points


class StopSignals:
    """SIGINT and SIGTERM stop a search as Ctrl-C does: KeyboardInterrupt in the main process,
    whose pool exit terminates the workers; the finished trials stay in the study and the run
    is recorded. Installed explicitly because a shell starts a background job with SIGINT
    ignored (Python then has no KeyboardInterrupt), and SIGTERM would otherwise kill the run
    without recording it. The exit status is 128 + the signal (130, 143)."""

    def __init__(self) -> None:
        self.signum = signal.SIGINT
        self._previous = {sig: signal.signal(sig, self._handler)
                          for sig in (signal.SIGINT, signal.SIGTERM)}

    @property
    def name(self) -> str:
        return signal.Signals(self.signum).name + (', Ctrl-C' if self.signum == signal.SIGINT
                                                   else '')

    def _handler(self, signum, frame) -> None:
        self.signum = signum
        raise KeyboardInterrupt

    def restore(self) -> None:
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)


def split_trials(total: int, jobs: int) -> list[int]:
    """Trials per worker, as even as possible, summing to `total`."""
    return [total // jobs + (1 if k < total % jobs else 0) for k in range(jobs)]


RUN_ATTR_PREFIX = 'run:'
"""Each invocation's record is the study user attribute RUN_ATTR_PREFIX + its run_tag: one key
per run, so runs that finish at the same time on one study (other processes, other machines)
cannot overwrite each other's (a shared list would be read, extended and written back by
each)."""


def record_run(study, tag: str, run: Mapping[str, Any]) -> None:
    """Record one search invocation (provenance) under its own key (RUN_ATTR_PREFIX + tag)."""
    study.set_user_attr(RUN_ATTR_PREFIX + tag, dict(run))


def study_runs(study) -> list[dict[str, Any]]:
    """The recorded invocations of a study, oldest first: those of a study made before runs had
    their own keys (its 'runs' list), then the others by their start time."""
    attrs = study.user_attrs
    tagged = [value for key, value in attrs.items() if key.startswith(RUN_ATTR_PREFIX)]
    return list(attrs.get('runs', [])) + sorted(tagged, key=lambda run: run.get('started', 0.0))


def describe_runs(storage, study_name: str, depth: int = 0) -> list[str]:
    """The search runs behind a study, warm-start sources first (a list of text lines)."""
    import optuna
    try:
        study = optuna.load_study(study_name=study_name, storage=storage)
    except KeyError:
        return [f'  study {study_name!r}: not in this storage']
    runs = study_runs(study)
    lines = []
    for run in runs:
        if run.get('warm_start') and depth < 5:
            lines += describe_runs(storage, run['warm_start'], depth + 1)
    settings = {k: study.user_attrs.get(k) for k in ('search_space_version', 'scenarios',
                                                     'duration_s')}
    lines.append(f"  study {study_name!r} (search space v{settings['search_space_version']}, "
                 f"rollouts {','.join(settings['scenarios'] or [])} of "
                 f"{settings['duration_s']} s):")
    for run in runs:
        lines.append(f"    {run['trials']} trials, {run['wall_s']:.0f} s wall, seed "
                     f"{run['seed']}, {run['jobs']} jobs, {run['sampler']}"
                     + (f" ({run['startup_trials']} random trials first)"
                        if run.get('startup_trials') is not None else '')
                     + f", finished "
                     f"{run['finished']}" + (f", warm start from {run['warm_start']!r}"
                                             if run.get('warm_start') else '')
                     + (f", warm start from preset {run['warm_start_preset']!r}"
                        if run.get('warm_start_preset') else ''))
        lines.append(f"      {run['command']}")
        if run.get('note'):
            lines.append(f"      note: {run['note']}")
    return lines
