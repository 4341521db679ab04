"""gait_search: the search runs end to end on a tiny budget, resumes, and writes a preset."""

import dataclasses
import json
import math
import re
import signal
import subprocess
import sys
import warnings

import pytest
import yaml

from biped_sim.terrain import TerrainSpec
from cpg_generator.analysis import frequency_hz, run_isolated
from cpg_generator.conditions import OscillationConditionWarning
from cpg_generator.factory import create_cpg
from cpg_generator.params import PARAMETER_SPECS, load_params_file
from cpg_generator.rhythm import NotOscillating
from gait_tools import gait_eval, gait_search
from gait_tools.gait_search.preset_file import (SIGNIFICANT_DIGITS, history_path, preset_text,
                                                rounded)
from gait_tools.gait_search.scenarios import (JITTER_SEEDS, JITTERED_CORNERS, SCENARIOS,
                                             random_world)
from gait_tools.gait_search.scoring import (FALL_SCORE, SLOPE_RHYTHM_WEIGHT, SLOPE_SPEED_WEIGHT,
                                            rollout_score, slope_rhythm_term, slope_speed_term,
                                            trial_score)
from gait_tools.gait_search.space import (SEARCH_SPACE, SEARCH_SPACE_BY_NAME, apply_overrides,
                                          cpg_from_search_point, pd_gains, pd_inertias, pd_point,
                                          nominal_preset, preset_overrides, search_base,
                                          search_point_from_preset)
from gait_tools.gait_search.study import (CMAES_SIGMA0, cmaes_start, describe_runs, make_sampler,
                                          study_runs)
from gait_tools.harness import ClosedLoop, load_preset
from posture_controller.parameters import SPECS_BY_NAME as CONTROLLER_SPECS

# A point in the middle of every range (a CPG that oscillates).
MIDDLE = {p.name: (math.sqrt(p.low * p.high) if p.log else 0.5 * (p.low + p.high))
          for p in SEARCH_SPACE}
TINY = ['--trials', '3', '--jobs', '1', '--duration', '1.0', '--scenarios', 'level,uneven_s1',
        '--startup-trials', '2', '--seed', '3', '--quiet']


def _optuna():
    optuna = pytest.importorskip('optuna')
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    return optuna


def _result(fell, distance, duration, cv=None, fall_time=None):
    return {'fell': fell, 'fall_time_s': fall_time, 'distance_m': distance,
            'mean_speed_mps': distance / (fall_time or duration), 'stride_cv': cv}


def test_rollout_score_ranks_falls_and_standing_below_any_walk():
    best_fall = rollout_score(_result(True, 5.0, 10.0, 0.01, fall_time=9.99), 10.0)
    standing = rollout_score(_result(False, 0.0, 10.0), 10.0)
    walking = rollout_score(_result(False, 1.0, 10.0, cv=0.5), 10.0)
    steady = rollout_score(_result(False, 1.0, 10.0, cv=0.02), 10.0)
    early_fall = rollout_score(_result(True, 0.0, 10.0, fall_time=0.5), 10.0)
    # standing still the whole run scores as a fall at its end without progress: below a
    # fall that came after walking most of the way, above an early fall
    assert FALL_SCORE <= early_fall < standing < best_fall < 0.0 < walking < steady
    assert standing == pytest.approx(FALL_SCORE + 1.0)
    # stepping in place earns no steadiness
    assert rollout_score(_result(False, 0.0, 10.0, cv=0.0), 10.0) == standing
    # moving without counted steps (no stride_cv: a shuffle) is no walk either
    assert rollout_score(_result(False, 2.0, 10.0), 10.0) < 0.0
    # a steady stride is worth as much as the target speed: a steady walk at the target beats
    # an irregular one faster than it
    steady_target = rollout_score(_result(False, 1.5, 10.0, cv=0.0), 10.0)
    irregular_fast = rollout_score(_result(False, 2.5, 10.0, cv=0.3), 10.0)
    assert steady_target == pytest.approx(4.0) and irregular_fast == pytest.approx(2.5)


def _v_result(down_hz, up_hz, fell=False):
    result = _result(fell, 1.0, 10.0, cv=0.02, fall_time=5.0 if fell else None)
    result['segments'] = [{'name': 'down', 'cpg_frequency_hz': down_hz},
                          {'name': 'up', 'cpg_frequency_hz': up_hz}]
    return result


def test_the_v_scores_a_cpg_slower_on_the_upslope_thesis_fig_5_18():
    level = rollout_score(_result(False, 1.0, 10.0, cv=0.02), 10.0)
    slower = rollout_score(_v_result(2.0, 1.9), 10.0)      # 5 % slower: the whole weight
    same = rollout_score(_v_result(2.0, 2.0), 10.0)
    faster = rollout_score(_v_result(2.0, 2.2), 10.0)
    assert slower == pytest.approx(level + SLOPE_RHYTHM_WEIGHT)
    assert same == pytest.approx(level + SLOPE_RHYTHM_WEIGHT / 2)
    assert faster == pytest.approx(level)
    assert slope_rhythm_term(_v_result(2.0, 1.95)) == pytest.approx(0.75 * SLOPE_RHYTHM_WEIGHT)
    # never reaching the upslope (or standing on it) earns nothing; falls stay falls
    assert slope_rhythm_term(_v_result(2.0, None)) == 0.0
    assert slope_rhythm_term(_v_result(2.0, 0.0)) == 0.0
    assert rollout_score(_v_result(2.0, 1.5, fell=True), 10.0) < 0.0 < faster
    assert slope_rhythm_term(_result(False, 1.0, 10.0, cv=0.02)) == 0.0


def _v_speeds(down_mps, up_mps, up_s=20.0):
    result = _result(False, 1.0, 10.0, cv=0.02)
    result['segments'] = [{'name': 'down', 'mean_speed_mps': down_mps, 'duration_s': 15.0},
                          {'name': 'up', 'mean_speed_mps': up_mps, 'duration_s': up_s}]
    return result


def test_the_v_scores_a_climb_slower_than_the_descent_thesis_fig_5_17():
    level = rollout_score(_result(False, 1.0, 10.0, cv=0.02), 10.0)
    assert rollout_score(_v_speeds(0.10, 0.08), 10.0) == pytest.approx(level + SLOPE_SPEED_WEIGHT)
    assert slope_speed_term(_v_speeds(0.10, 0.10)) == pytest.approx(SLOPE_SPEED_WEIGHT / 2)
    assert slope_speed_term(_v_speeds(0.10, 0.09)) == pytest.approx(0.75 * SLOPE_SPEED_WEIGHT)
    assert slope_speed_term(_v_speeds(0.10, 0.13)) == 0.0
    # stalling at the foot of the upslope is the slowest climb of all and earns nothing: a
    # walking speed (0.025 m/s) for 0.2 m at least
    assert slope_speed_term(_v_speeds(0.10, 0.02)) == 0.0
    assert slope_speed_term(_v_speeds(0.10, 0.03, up_s=5.0)) == 0.0
    assert slope_speed_term(_v_speeds(0.10, 0.03, up_s=8.0)) == pytest.approx(SLOPE_SPEED_WEIGHT)
    assert slope_speed_term(_v_speeds(0.10, None)) == 0.0
    assert slope_speed_term(_result(False, 1.0, 10.0, cv=0.02)) == 0.0


def test_trial_score_weighs_the_worst_quarter_as_much_as_the_mean():
    walks = [3.0] * 11
    # one fall in twelve costs half its gap to the mean plus half its gap in the worst three
    assert trial_score(walks + [3.0]) == pytest.approx(3.0)
    one_fall = trial_score(walks + [-2.0])
    mean = (33.0 - 2.0) / 12
    worst_three = (-2.0 + 3.0 + 3.0) / 3
    assert one_fall == pytest.approx(0.5 * (mean + worst_three))
    # the fall costs more than twice what it would cost the plain mean
    assert 3.0 - one_fall > 2 * (3.0 - mean)
    assert trial_score([1.0]) == 1.0


def test_search_point_sets_the_isolated_frequency_and_amplitudes():
    """tau and the output gains come from a probe; the scaled CPG has the asked rhythm."""
    point = dict(MIDDLE, cpg_frequency_hz=1.7, hip_amplitude_rad=0.3, knee_amplitude_rad=-0.2)
    cpg_values, probe = cpg_from_search_point(point)
    assert probe['frequency_hz'] > 0
    tau, tau_a = cpg_values['tau_membrane'], cpg_values['tau_adaptation']
    assert tau_a == pytest.approx(point['adaptation_time_ratio'] * tau)
    # the oscillation condition (eq. 4.21) and Matsuoka's upper bound hold by construction
    assert 1 + tau / tau_a < cpg_values['w_extensor_flexor'] < 1 + cpg_values['adaptation_gain']
    assert cpg_values['output_gain_knee'] < 0  # negative knee amplitude flips the phase
    alone = {k: (0.0 if k.startswith('feedback_') else v) for k, v in cpg_values.items()}
    with warnings.catch_warnings():
        warnings.simplefilter('ignore', OscillationConditionWarning)
        _, targets = run_isolated(create_cpg(alone), 12.0, 0.001)
    tail = targets[6000:]
    assert frequency_hz(tail[:, 0], 0.001) == pytest.approx(1.7, rel=0.02)
    assert 0.5 * (tail[:, 0].max() - tail[:, 0].min()) == pytest.approx(0.3, rel=0.03)
    assert 0.5 * (tail[:, 1].max() - tail[:, 1].min()) == pytest.approx(0.2, rel=0.03)


def test_pd_gains_give_each_joint_the_searched_natural_frequency_and_damping():
    inertia = pd_inertias()
    assert inertia['knee'] == pytest.approx(0.00745, rel=0.01)   # shank and foot about the knee
    assert inertia['hip'] > inertia['knee'] > inertia['ankle'] > 0
    point = dict(MIDDLE, knee_bandwidth=40.0, knee_damping_ratio=0.7)
    gains = pd_gains(point)
    assert gains['knee_kp'] == pytest.approx(inertia['knee'] * 40.0 ** 2)
    assert gains['knee_kd'] == pytest.approx(2 * 0.7 * inertia['knee'] * 40.0)
    back = pd_point(gains)
    for name, value in back.items():
        assert value == pytest.approx(point[name]), name
    # a preset's gains map back to the same point (inside the ranges)
    preset = apply_overrides(load_preset('thesis'), preset_overrides(point))
    assert search_point_from_preset(preset)['knee_bandwidth'] == pytest.approx(40.0)


def test_a_settling_network_is_rejected():
    # strong hip/knee coupling on top of w_ef near its upper bound: the network settles
    point = dict(MIDDLE, adaptation_gain=1.5, w_extensor_flexor_fraction=0.6, w_hip_knee=2.5)
    with pytest.raises(NotOscillating):
        cpg_from_search_point(point)


def test_preset_text_reads_back_and_keeps_the_base():
    base = load_preset('thesis')
    text = preset_text(base, MIDDLE, ['test header'])
    assert text.startswith('# test header')
    document = yaml.safe_load(text)
    expected = apply_overrides(base, preset_overrides(MIDDLE))
    # one value per line, floats rounded to SIGNIFICANT_DIGITS, each with its unit
    assert {n: s['ros__parameters'] for n, s in document.items()} == \
        {n: {k: rounded(v) for k, v in s.items()} for n, s in expected.items()}
    assert rounded(0.05812187777251009) == 0.05812 and SIGNIFICANT_DIGITS == 4
    lines = {line.split(':')[0].strip(): line for line in text.splitlines() if ': ' in line}
    assert '# [s] derived' in lines['tau_membrane']
    assert '# [N m/rad] derived' in lines['hip_kp']
    assert '# [N m s/rad] derived' in lines['hip_kd']
    assert '[' not in lines['w_hip_knee'].split('#')[1].split('searched')[0]   # dimensionless
    # searched keys are the point's (the PD gains from its bandwidths); the rest stay the base's
    assert expected['posture_controller_node']['hip_roll_kp'] == \
        pytest.approx(pd_gains(MIDDLE)['hip_roll_kp'])
    for node, section in base.items():
        for name, value in section.items():
            if name not in preset_overrides(MIDDLE).get(node, {}):
                assert expected[node][name] == value, name
    assert 'searched [' in text and 'derived' in text


def test_the_search_keeps_the_base_controllers_but_not_its_control_period():
    thesis = load_preset('thesis')
    base = search_base(thesis)
    assert base == {node: thesis[node] for node in ('cpg_node', 'posture_controller_node')}
    with warnings.catch_warnings():
        warnings.simplefilter('ignore', OscillationConditionWarning)
        loop = ClosedLoop(apply_overrides(base, preset_overrides(MIDDLE)), TerrainSpec())
    assert thesis['biped_sim_node']['control_period'] == 0.0005
    assert loop.sim.control_period == 0.001     # the simulator's default, as the graph's


def test_tiny_search_writes_a_loadable_preset_and_resumes(tmp_path, capsys):
    optuna = _optuna()
    storage = f'sqlite:///{tmp_path / "study.db"}'
    out = tmp_path / 'found.yaml'
    assert gait_search.main(TINY + ['--storage', storage, '--study', 'tiny',
                                    '--out', str(out)]) == 0
    study = optuna.load_study(study_name='tiny', storage=storage)
    assert len(study.trials) == 3
    text = out.read_text()
    # a short header: the study, the trial count, the seed and the command; the rollouts and
    # the search runs in the history file next to it
    header = re.sub(r'\n#\s+', ' ', text)   # the header's wrapped lines joined
    assert "study 'tiny'" in header and '3 complete trials, seed 3,' in header
    assert 'gait_search --trials 3' in header and 'found.history.txt' in header
    history = history_path(out).read_text()
    assert history_path(out).name == 'found.history.txt'
    assert '3 trials' in history and 'seed 3,' in history and 'gait_search --trials 3' in history
    assert 'level' in history and 'uneven_s1' in history
    preset = load_preset(str(out))
    assert 'biped_sim_node' not in preset     # the base's 0.5 ms period is not the gait's
    best = study.best_trial
    assert preset['cpg_node']['tau_membrane'] == \
        rounded(preset_overrides(best.params)['cpg_node']['tau_membrane'])
    with warnings.catch_warnings():
        warnings.simplefilter('ignore', OscillationConditionWarning)
        result = ClosedLoop(preset, TerrainSpec()).run(0.3)
    assert result['sim_time_s'] > 0
    capsys.readouterr()
    assert gait_eval.main(['--params', str(out), '--duration', '0.3', '--json']) == 0
    assert json.loads(capsys.readouterr().out)['sim_time_s'] > 0

    # same storage and study: resumed, two more trials
    assert gait_search.main(TINY[:1] + ['2'] + TINY[2:] + ['--storage', storage,
                                                           '--study', 'tiny']) == 0
    assert len(optuna.load_study(study_name='tiny', storage=storage).trials) == 5


def test_resuming_with_other_settings_is_refused(tmp_path):
    _optuna()
    storage = f'sqlite:///{tmp_path / "study.db"}'
    args = ['--trials', '0', '--storage', storage, '--study', 's', '--quiet']
    assert gait_search.main(args + ['--duration', '1']) == 0
    assert gait_search.main(args + ['--duration', '2']) == 2
    assert gait_search.main(args + ['--scenarios', 'level']) == 2
    assert gait_search.main(args) == 0  # unspecified: the study's own settings


def test_two_workers_share_one_study(tmp_path):
    optuna = _optuna()
    storage = f'sqlite:///{tmp_path / "study.db"}'
    args = TINY[2:] + ['--trials', '2', '--storage', storage, '--study', 'par']
    args[args.index('--jobs') + 1] = '2'
    assert gait_search.main(args) == 0
    trials = optuna.load_study(study_name='par', storage=storage).trials
    assert len(trials) == 2 and all(t.value is not None for t in trials)


def _take_queued_trials(storage: str) -> list[int]:
    """A worker process of the test below: take queued trials of study 'q' until none is left,
    the way study.optimize asks for each of its trials; the ids it took."""
    import optuna
    from gait_tools.gait_search.study import _POP_LOCK, _pop_under_lock, make_storage
    study = optuna.load_study(study_name='q', storage=make_storage(storage))
    _pop_under_lock(study, _POP_LOCK)
    taken = []
    while (trial_id := study._pop_waiting_trial_id()) is not None:
        taken.append(trial_id)
    return taken


def test_workers_of_one_search_take_each_queued_trial_once(tmp_path):
    """Two workers on one SQLite study with queued (warm-start) trials: each queued trial goes
    to one worker. Without the invocation's lock (set_pop_lock) 2 workers took 4 of 60 twice
    here, and a trial run twice ended the search ("Cannot tell a COMPLETE trial")."""
    import multiprocessing
    optuna = _optuna()
    from gait_tools.gait_search.study import make_storage, set_pop_lock
    storage = f'sqlite:///{tmp_path / "study.db"}'
    study = optuna.create_study(study_name='q', storage=make_storage(storage))
    for k in range(60):
        study.enqueue_trial({'x': float(k)})
    context = multiprocessing.get_context('spawn')
    with context.Pool(2, initializer=set_pop_lock, initargs=(context.Lock(),)) as pool:
        first, second = pool.map(_take_queued_trials, [storage, storage], chunksize=1)
    assert not set(first) & set(second)
    assert sorted(first + second) == sorted(t._trial_id for t in study.trials)


def test_a_two_worker_search_runs_its_warm_start_point_once(tmp_path):
    optuna = _optuna()
    storage = f'sqlite:///{tmp_path / "study.db"}'
    args = TINY[2:] + ['--trials', '4', '--storage', storage, '--study', 'warm',
                       '--warm-start-preset', 'default']
    args[args.index('--jobs') + 1] = '2'
    assert gait_search.main(args) == 0
    trials = optuna.load_study(study_name='warm', storage=storage).trials
    assert len(trials) == 4 and all(t.value is not None for t in trials)
    assert sum('fixed_params' in t.system_attrs for t in trials) == 1


def refused(capsys, argv) -> str:
    """The error line of gait_search refusing `argv`: exit status 2 (argparse's usage error),
    nothing on stdout, the usage and one `gait_search: error: ...` line on stderr."""
    capsys.readouterr()
    with pytest.raises(SystemExit) as exit_info:
        gait_search.main(argv)
    assert exit_info.value.code == 2
    out, err = capsys.readouterr()
    assert out == ''
    lines = err.strip().splitlines()
    assert lines[0].startswith('usage: gait_search'), err
    assert lines[-1].startswith('gait_search: error: '), err
    assert 'Traceback' not in err
    return lines[-1]


def test_bad_arguments_are_refused(capsys):
    line = refused(capsys, ['--scenarios', 'level,moon'])
    assert "--scenarios: unknown ['moon']; known: level, slope_down_up" in line
    assert refused(capsys, ['--jobs', '0']) == 'gait_search: error: --jobs=0 must be >= 1'


@pytest.mark.parametrize('out, problem', [('/proc/found.yaml', 'cannot write in /proc'),
                                          ('/nonexistent/found.yaml', 'is not a folder')])
def test_an_out_that_could_not_be_written_is_refused_before_the_search(tmp_path, capsys, out,
                                                                       problem):
    storage = f'sqlite:///{tmp_path / "study.db"}'
    line = refused(capsys, ['--trials', '1', '--storage', storage, '--out', out])
    assert line.startswith(f'gait_search: error: --out {out}: ') and problem in line, line
    assert not (tmp_path / 'study.db').exists(), 'the study was opened before the check'


def test_a_chosen_trial_is_written_with_a_note(tmp_path, capsys):
    optuna = _optuna()
    storage = f'sqlite:///{tmp_path / "study.db"}'
    assert gait_search.main(TINY + ['--storage', storage, '--study', 'pick']) == 0
    study = optuna.load_study(study_name='pick', storage=storage)
    chosen = min((t for t in study.trials if t.value is not None
                  and 'not_oscillating' not in t.user_attrs), key=lambda t: t.value)
    out = tmp_path / 'chosen.yaml'
    args = ['--trials', '0', '--storage', storage, '--study', 'pick', '--out', str(out)]
    assert gait_search.main(args + ['--trial', str(chosen.number),
                                    '--note', 'picked on held-out runs']) == 0
    text = out.read_text()
    assert f'trial {chosen.number} of study' in text and 'Note: picked on held-out runs' in text
    assert f'Trial {chosen.number} of study' in history_path(out).read_text()
    assert load_preset(str(out))['cpg_node']['tau_membrane'] == \
        rounded(preset_overrides(chosen.params)['cpg_node']['tau_membrane'])
    capsys.readouterr()
    assert gait_search.main(args + ['--trial', '999']) == 2
    assert capsys.readouterr().err.strip().splitlines()[-1] == \
        "gait_search: error: --trial 999: no complete trial with that number in study 'pick'"
    assert refused(capsys, ['--trial', '1', '--out', str(out)]) == \
        'gait_search: error: --trial N writes a chosen trial: use it with --out and --trials 0'


@pytest.mark.parametrize('signum, jobs, ignore_sigint', [
    (signal.SIGINT, '1', True),    # as a shell starts a background job: SIGINT ignored
    (signal.SIGTERM, '2', False),  # the worker pool
])
def test_a_signal_stops_the_search_and_records_the_run(tmp_path, signum, jobs, ignore_sigint):
    optuna = _optuna()
    storage = f'sqlite:///{tmp_path / "study.db"}'
    args = ['--trials', '1000', '--jobs', jobs, '--duration', '2.0', '--scenarios', 'level',
            '--startup-trials', '2', '--seed', '3', '--storage', storage, '--study', 'sig']
    code = 'import sys; from gait_tools.gait_search import main; sys.exit(main())'
    preexec = (lambda: signal.signal(signal.SIGINT, signal.SIG_IGN)) if ignore_sigint else None
    process = subprocess.Popen([sys.executable, '-c', code, *args], stderr=subprocess.PIPE,
                               text=True, preexec_fn=preexec)
    try:
        seen = []
        for line in process.stderr:  # wait for the first finished trial
            seen.append(line)
            if ' trial ' in line and 'score' in line:
                break
        else:
            pytest.fail('the search never finished a trial:\n' + ''.join(seen))
        process.send_signal(signum)
        process.stderr.read()
        assert process.wait(timeout=60) == 128 + signum
    finally:
        process.kill()
        process.wait()
    study = optuna.load_study(study_name='sig', storage=storage)
    runs = study_runs(study)
    assert len(runs) == 1 and runs[0]['note'] == \
        f'interrupted ({signal.Signals(signum).name}' + \
        (', Ctrl-C)' if signum == signal.SIGINT else ')')
    assert runs[0]['trials'] >= 1
    assert any(t.value is not None for t in study.trials)


def test_the_search_point_of_a_preset_maps_back_to_the_preset():
    # the warm start from a preset (--warm-start-preset) inverts cpg_from_search_point and
    # pd_gains (for gains inside the searched ranges; the default's stiff knee is not)
    preset = apply_overrides(load_preset('default'), {'posture_controller_node': pd_gains(MIDDLE)})
    point = search_point_from_preset(preset)
    preset = nominal_preset(preset)   # the default's gait table at its nominal speed
    cpg_values, _ = cpg_from_search_point(point)
    for name, value in cpg_values.items():
        if isinstance(value, float):   # a key the preset lacks has the CPG's default
            expected = preset['cpg_node'].get(name, PARAMETER_SPECS[name].default)
            assert value == pytest.approx(expected, rel=1e-6), name
    for name, value in preset_overrides(point)['posture_controller_node'].items():
        expected = preset['posture_controller_node'].get(name, CONTROLLER_SPECS[name].default)
        assert value == pytest.approx(expected), name


def test_random_worlds_are_fixed_and_within_the_ranges():
    for k in range(6):
        world = random_world(k)
        assert world == random_world(k) == SCENARIOS[f'random_{k}']
        period = world.timing.control_period_s
        assert 0.001 <= period <= 0.005 and round(period / 0.0005) * 0.0005 == period
        assert 0 <= world.timing.latency_s <= 0.006 and 0 <= world.timing.jitter_s <= 0.001
        assert 0.85 <= world.model.mass_scale <= 1.15
        assert 20000 <= world.model.ground_stiffness <= 320000
        assert 0.5 <= world.model.friction <= 1.0 and world.model.imu_noise_rad <= 0.01
    assert len({random_world(k).timing for k in range(6)}) == 6


def test_the_jittered_corners_differ_from_their_base_only_in_the_draw_of_the_jitter():
    preset = load_preset('default')
    for base in JITTERED_CORNERS:
        distances = set()
        for seed in JITTER_SEEDS:
            scenario = SCENARIOS[f'{base}_j{seed}']
            assert scenario.timing.seed == seed and scenario.timing.jitter_s > 0
            assert dataclasses.replace(scenario, name=base,
                                       timing=SCENARIOS[base].timing) == SCENARIOS[base]
            assert f'jitter seed {seed}' in scenario.describe()
        for seed in JITTER_SEEDS[:2]:   # the seed reaches the loop: other delays, another walk
            scenario = SCENARIOS[f'{base}_j{seed}']
            loop = ClosedLoop(preset, scenario.terrain, timing=scenario.timing,
                              model=scenario.model)
            distances.add(loop.run(1.0)['distance_m'])
        assert len(distances) == 2


def test_search_only_holds_the_other_parameters_at_the_presets_point(tmp_path):
    optuna = _optuna()
    storage = f'sqlite:///{tmp_path / "study.db"}'
    searched = ['knee_bandwidth', 'knee_damping_ratio']
    assert gait_search.main(TINY + ['--storage', storage, '--study', 'only',
                                    '--search-only', ','.join(searched),
                                    '--warm-start-preset', 'default']) == 0
    point = search_point_from_preset(load_preset('default'))
    trials = optuna.load_study(study_name='only', storage=storage).trials
    assert len(trials) == 3
    for trial in trials:
        for name, value in trial.params.items():
            if name not in searched:
                assert value == pytest.approx(point[name]), name
    assert len({trial.params['knee_bandwidth'] for trial in trials}) > 1
    # --search-only needs the preset whose point holds the rest
    assert gait_search.main(TINY + ['--storage', storage, '--study', 'only2',
                                    '--search-only', 'knee_bandwidth']) == 2


def test_a_controller_only_search_runs_and_writes_the_warm_start_presets_cpg_as_it_is(
        tmp_path):
    optuna = _optuna()
    storage = f'sqlite:///{tmp_path / "study.db"}'
    out = tmp_path / 'found.yaml'
    args = ['--trials', '2', '--jobs', '1', '--duration', '1.0', '--scenarios', 'level',
            '--startup-trials', '1', '--seed', '5', '--quiet', '--storage', storage,
            '--study', 'slopes', '--base', 'default', '--warm-start-preset', 'default',
            '--search-only', 'uphill_hip_flexion_gain,ground_pitch_adaptation']
    assert gait_search.main(args) == 0
    default = load_preset('default')
    study = optuna.load_study(study_name='slopes', storage=storage)
    assert study.user_attrs['fixed_cpg'] == json.loads(json.dumps(default['cpg_node']))
    # each trial walked the default's own gait (its gait table), the slope terms changed
    trial = study.trials[1]
    preset = apply_overrides(default, {'posture_controller_node': {
        name: trial.params[name] for name in ('uphill_hip_flexion_gain',
                                              'ground_pitch_adaptation')}})
    walked = ClosedLoop(preset, SCENARIOS['level'].terrain).run(1.0)
    assert trial.user_attrs['rollouts']['level']['distance_m'] == pytest.approx(
        walked['distance_m'], abs=1e-12)
    assert gait_search.main(args[:-4] + ['--trials', '0', '--trial', '1', '--out', str(out)]) == 0
    written = load_params_file(out)
    assert written['cpg_node'] == {k: rounded(v) for k, v in default['cpg_node'].items()}
    assert written['posture_controller_node']['uphill_hip_flexion_gain'] == rounded(
        trial.params['uphill_hip_flexion_gain'])
    hip_kp = next(line for line in out.read_text().splitlines() if 'hip_kp:' in line)
    assert 'derived: I w^2, w = hip_bandwidth' in hip_kp, hip_kp
    # the header says whose CPG it is (the warm-start preset's, not the base's)
    header = ' '.join(line.lstrip('# ').strip() for line in out.read_text().splitlines()
                      if line.startswith('#'))
    assert "its cpg_node section replaced by the warm-start preset's (default)" in header, header


def test_cmaes_starts_its_local_search_at_the_warm_start_point(tmp_path):
    optuna = _optuna()
    storage = f'sqlite:///{tmp_path / "study.db"}'
    point = search_point_from_preset(load_preset('default'))

    def where_in_range(name, value):
        """0..1 across the parameter's range (log ranges in log space)."""
        p = SEARCH_SPACE_BY_NAME[name]
        return (math.log(value / p.low) / math.log(p.high / p.low) if p.log
                else (value - p.low) / (p.high - p.low))
    searched = {name: where_in_range(name, point[name])
                for name in ('ankle_roll_damping_ratio', 'uphill_hip_flexion_gain')}
    # the default's point lies far from the middle of each range, where CMA-ES would start
    # without a warm start
    assert all(abs(where - 0.5) > 0.1 for where in searched.values()), searched
    assert gait_search.main(TINY + ['--storage', storage, '--study', 'local', '--sampler',
                                    'cmaes', '--startup-trials', '0',
                                    '--search-only', ','.join(searched),
                                    '--warm-start-preset', 'default']) == 0
    trials = optuna.load_study(study_name='local', storage=storage).trials
    assert len(trials) == 3
    # resumed before CMA-ES saved its state (at the end of a generation): it starts again at
    # the study's warm-start point, not at the middle of the ranges
    assert gait_search.main(TINY + ['--storage', storage, '--study', 'local',
                                    '--trials', '2']) == 0
    trials = optuna.load_study(study_name='local', storage=storage).trials
    assert len(trials) == 5
    for trial in trials[1:]:            # the first is the warm-start point itself
        for name, where in searched.items():
            value = trial.params[name]
            assert abs(where_in_range(name, value) - where) < 4 * CMAES_SIGMA0, (name, value)


def test_a_resumed_study_goes_on_with_its_last_runs_sampler(tmp_path):
    optuna = _optuna()
    storage = f'sqlite:///{tmp_path / "study.db"}'
    local = ['--storage', storage, '--study', 'local', '--trials', '1']
    assert gait_search.main(TINY + local + ['--sampler', 'cmaes', '--search-only',
                                            'uphill_hip_flexion_gain',
                                            '--warm-start-preset', 'default']) == 0
    assert gait_search.main(TINY + local) == 0                      # resumed: still CMA-ES
    assert gait_search.main(TINY + local + ['--sampler', 'random']) == 0
    runs = study_runs(optuna.load_study(study_name='local', storage=storage))
    assert [run['sampler'] for run in runs] == ['cmaes', 'cmaes', 'random']


def test_random_startup_trials_default_to_the_samplers_own(tmp_path):
    optuna = _optuna()
    storage = f'sqlite:///{tmp_path / "study.db"}'
    tiny = [a for a in TINY if a not in ('--startup-trials', '2')]
    local = ['--storage', storage, '--study', 'local', '--trials', '1']
    # CMA-ES searches from the warm-start point at once; TPE first draws 40 at random
    assert gait_search.main(tiny + local + ['--sampler', 'cmaes', '--search-only',
                                            'uphill_hip_flexion_gain',
                                            '--warm-start-preset', 'default']) == 0
    assert gait_search.main(tiny + local + ['--sampler', 'tpe']) == 0
    assert gait_search.main(tiny + local + ['--sampler', 'tpe', '--startup-trials', '5']) == 0
    study = optuna.load_study(study_name='local', storage=storage)
    assert [run['startup_trials'] for run in study_runs(study)] == [1, 40, 5]
    history = '\n'.join(describe_runs(storage, 'local'))
    assert 'cmaes (1 random trials first)' in history


def test_a_cmaes_sampler_with_a_start_point_prints_no_deprecation_warning():
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter('always')
        make_sampler('cmaes', 0, 1, {'cpg_frequency_hz': 2.0})
    assert not [w for w in caught if 'deprecated' in str(w.message)], caught


def test_cmaes_start_fills_what_the_point_lacks_with_the_middle_of_the_range():
    start = cmaes_start({'hip_bandwidth': 20.0}, {'knee_bandwidth': 30.0})
    assert start['hip_bandwidth'] == 20.0 and 'knee_bandwidth' not in start
    assert start['cpg_frequency_hz'] == pytest.approx(MIDDLE['cpg_frequency_hz'])
    assert set(start) == {p.name for p in SEARCH_SPACE} - {'knee_bandwidth'}


@pytest.mark.parametrize('model', ['matsuoka', 'van_der_pol', 'gait_table'])
def test_list_names_every_searched_number_and_every_scenario(capsys, model):
    from gait_tools.gait_search.cli import main
    from gait_tools.gait_search.scenarios import DEFAULT_SCENARIOS, SCENARIOS
    from gait_tools.gait_search.space import SPACES
    space = SPACES[model]
    assert main(['--list', '--model', model]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith(f'{model} search space v{space.version}: '
                               f'{len(space.parameters)} ')
    for p in space.parameters:
        assert any(line.startswith(f'  {p.name} [{p.low:g}, {p.high:g}]') for line in lines)
    for name in SCENARIOS:
        mark = '*' if name in (space.scenarios or DEFAULT_SCENARIOS) else ' '
        assert any(line.startswith(f'{mark} {name}: ') for line in lines), name
    assert '10 deg down for 1 m, then 10 deg up, always 40 s' in '\n'.join(lines)


def test_a_van_der_pol_point_makes_a_van_der_pol_preset_and_maps_back():
    """The Van der Pol space: a point's CPG replaces the base's Matsuoka section (none of its
    values carry over), the controller stays the base's, and the preset maps back to the
    point (so a warm start from it starts there)."""
    from gait_tools.gait_search.space import VAN_DER_POL
    point = {p.name: (math.sqrt(p.low * p.high) if p.log else 0.5 * (p.low + p.high))
             for p in VAN_DER_POL.parameters}
    base = load_preset('default')
    preset = apply_overrides(base, VAN_DER_POL.overrides(point))
    assert preset['cpg_node']['model'] == 'van_der_pol'
    assert 'tau_membrane' not in preset['cpg_node']
    assert preset['posture_controller_node'] == base['posture_controller_node']
    cpg = create_cpg(preset['cpg_node'])
    assert cpg.model == 'van_der_pol'
    back = VAN_DER_POL.point_of(preset)
    assert back == pytest.approx(point)
    # Table A.1's preset maps into the ranges (its 50 deg hip range is clipped to the top)
    a1 = VAN_DER_POL.point_of(load_preset('vdp_appendix_a'))
    assert a1['vdp_hip_half_range_rad'] == VAN_DER_POL.by_name['vdp_hip_half_range_rad'].high
    with pytest.raises(ValueError, match='not van_der_pol'):
        VAN_DER_POL.point_of(base)


def test_a_tiny_van_der_pol_search_writes_a_preset_that_walks_the_harness(tmp_path):
    db = tmp_path / 's.db'
    out = tmp_path / 'vdp.yaml'
    assert gait_search.main(['--model', 'van_der_pol', '--base', 'default', '--trials', '2',
                             '--jobs', '1', '--duration', '0.5', '--scenarios', 'level',
                             '--startup-trials', '1', '--quiet', '--storage',
                             f'sqlite:///{db}', '--study', 'v', '--warm-start-preset',
                             'vdp_appendix_a', '--out', str(out)]) == 0
    text = out.read_text()
    assert 'van_der_pol search space v1' in text
    assert 'vdp_angular_frequency_knee' in text and 'derived: vdp_knee_frequency_ratio' in text
    preset = load_preset(str(out))
    assert preset['cpg_node']['model'] == 'van_der_pol'
    result = ClosedLoop(preset, TerrainSpec()).run(0.2)
    assert result['sim_time_s'] == pytest.approx(0.2)
    # resuming it as a Matsuoka study is refused: the scores would not compare
    assert gait_search.main(['--model', 'matsuoka', '--trials', '1', '--storage',
                             f'sqlite:///{db}', '--study', 'v', '--quiet']) == 2


def test_a_gait_table_point_makes_a_table_around_the_base_and_maps_back():
    """The gait_table space: standing, the base's nominal row unchanged and the searched rows
    relative to it, the table's plain columns removed; the preset's point is the point."""
    from cpg_generator.speed import table_from_values
    from gait_tools.gait_search.space import (GAIT_TABLE, TABLE_ROW_SPEEDS, nominal_preset,
                                              table_parameter_name)
    base = search_base(load_preset('default'))
    point = {p.name: (math.sqrt(p.low * p.high) if p.log else 0.5 * (p.low + p.high))
             for p in GAIT_TABLE.parameters}
    point[table_parameter_name(0.20, 'frequency_scale')] = 1.25
    preset = apply_overrides(base, GAIT_TABLE.overrides(point, base))
    cpg = preset['cpg_node']
    assert 'output_gain_hip' not in cpg and 'tau_membrane' not in cpg   # the table holds them
    table = table_from_values(cpg, 'matsuoka')
    nominal = nominal_preset(base)['cpg_node']
    assert table.speeds == (0.0, 0.05, 0.10, nominal['speed'], 0.20, 0.25, 0.30)
    assert table.row(0.0)['output_gain_hip'] == 0.0
    for name, value in table.row(nominal['speed']).items():
        assert value == pytest.approx(nominal[name]), name
    assert table.row(0.20)['tau_membrane'] == pytest.approx(nominal['tau_membrane'] / 1.25)
    back = GAIT_TABLE.point_of(preset)
    assert back.keys() == point.keys()
    for name, value in point.items():
        assert back[name] == pytest.approx(value, abs=1e-9), name
    assert set(TABLE_ROW_SPEEDS) < set(table.speeds)
    # and the preset runs: the harness reads the table
    result = ClosedLoop(preset, TerrainSpec()).run(0.5)
    assert result['command_segments'][0]['commanded_mps'] == nominal['speed']


def test_a_gait_table_point_keeps_the_columns_of_the_base_table_it_does_not_search():
    """The default's table varies K_hd, K_kp, K_kd beyond the searched columns (the nominal
    row's own, the rest of the rows another): a table search keeps them row by row, rather
    than the nominal row's values in every row."""
    from cpg_generator.speed import table_from_values
    from gait_tools.gait_search.space import GAIT_TABLE
    base = search_base(load_preset('default'))
    base_table = table_from_values(base['cpg_node'], 'matsuoka')
    preset = apply_overrides(base, GAIT_TABLE.overrides(GAIT_TABLE.point_of(base), base))
    table = table_from_values(preset['cpg_node'], 'matsuoka')
    assert table.speeds == base_table.speeds
    for name in ('feedback_hip_velocity_gain', 'feedback_knee_position_gain',
                 'feedback_knee_velocity_gain'):
        assert name not in preset['cpg_node']                  # a column, not a plain value
        assert [table.row(v)[name] for v in table.speeds] == pytest.approx(
            [base_table.row(v)[name] for v in table.speeds]), name
    assert len({base_table.row(v)['feedback_knee_velocity_gain'] for v in table.speeds}) == 2


def test_speed_tracking_scores_every_segment_and_ranks_falls_below():
    from gait_tools.gait_search.scoring import speed_tracking_score

    def result(segments, fell=False, cv=0.01):
        return {'fell': fell, 'fall_time_s': 5.0 if fell else None, 'stride_cv': cv,
                'command_segments': [{'commanded_mps': c, 'mean_speed_mps': v}
                                     for c, v in segments]}
    exact = speed_tracking_score(result([(0.2, 0.2)]), 20.0)
    assert exact == pytest.approx(2.0 + 2.0 * 0.9)
    assert speed_tracking_score(result([(0.2, 0.16)]), 20.0) == pytest.approx(
        2.0 * (1 - 1 / 3) + 1.8)                               # at the 20 % tolerance
    assert speed_tracking_score(result([(0.2, 0.0)]), 20.0) == pytest.approx(1.8)
    steps = speed_tracking_score(result([(0.1, 0.1), (0.0, 0.02)]), 20.0)
    assert steps == pytest.approx(2.0 * (1 + 2 / 3) / 2)     # no stride term for a schedule
    assert speed_tracking_score(result([(0.2, 0.2)], fell=True), 20.0) == FALL_SCORE + 0.25


def test_a_gait_table_search_needs_a_base_with_a_nominal_speed(tmp_path, capsys):
    from gait_tools.gait_search.cli import main
    assert main(['--model', 'gait_table', '--base', 'thesis', '--storage',
                 f'sqlite:///{tmp_path / "s.db"}', '--trials', '1', '--quiet']) == 2
    assert 'needs a base with a nominal speed' in capsys.readouterr().err
