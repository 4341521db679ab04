"""How gait_search scores a point: each rollout (rollout_score, with the thesis' Fig. 5.17 and
5.18 terms on the V), the trial over its rollouts (trial_score), and running them
(evaluate_preset)."""
from __future__ import annotations

import math
import warnings
from collections.abc import Mapping, Sequence
from typing import Any

from cpg_generator.conditions import OscillationConditionWarning

from gait_tools.harness import ClosedLoop, with_speed
from gait_tools.gait_search.scenarios import Scenario


GATE_SCENARIO = 'level'
"""Run first. When the robot falls there or does not walk (rollout_score below 0: too slow or
no counted steps), the other rollouts are not run and are assumed to fail at once (they score
FALL_SCORE): a pattern that does not walk on level ground is not worth the harder tracks'
time, and must not score better than one that walks there and fails elsewhere (with the gate's
own score for the skipped rollouts, a search under hard timing settled on standing still)."""
GATE_SPEED_MPS = 0.025

TARGET_SPEED_MPS = 0.15
"""The walking target: mean forward speed >= 0.15 m/s on level ground."""
BONUS_SPEED_MPS = 0.10
"""Speed above the target earns a bonus up to TARGET + BONUS (0.25 m/s), then nothing more."""
SPEED_WEIGHT = 2.0
"""Weight of reaching the target speed in a rollout's score."""
STEADY_WEIGHT = 2.0
"""Weight of a steady stride (v10 and before: 1; the searches then settled on fast, irregular
shuffles, stride CV 0.3-0.8 at 4-8 Hz, over the steady limit cycle of the default)."""
STEADY_CV = 0.10
"""stride_cv at which the steadiness term reaches 0 (the target is < 0.05: half the term)."""
FALL_SCORE = -2.0
"""Score of a fall at t = 0; a fall at time t scores FALL_SCORE + t / T + 0.5 progress, at most
-0.5, below any rollout without a fall (>= 0)."""
NOT_OSCILLATING_SCORE = -3.0
"""Score of a point whose isolated CPG does not oscillate: below any rollout."""


def rollout_score(result: Mapping[str, Any], duration_s: float) -> float:
    """Score of one rollout (higher is better) from its gait_eval summary.

    Walking: 2 p + 0.5 min(max(v - v_t, 0) / v_b, 1) + 2 p (1 - min(stride_cv / STEADY_CV, 1)),
             p = clip(v / v_t, 0, 1); steadiness counts only as far as the robot walks (p),
             so stepping in place earns nothing. Speed and steadiness weigh the same
             (SPEED_WEIGHT, STEADY_WEIGHT); on a V, + the V's terms.        in [0, 8.5]
    Fall at t: FALL_SCORE + t / T + 0.5 clip(d / (v_t T), 0, 1)          in [-2, -0.5]
    No walk: scored as a fall at T (about -1): no fall but a mean speed below GATE_SPEED_MPS
    (standing still is a failure of a walking controller, or a search under hard timing
    settles on standing), or no stride_cv (fewer than 5 strides after step 3: the feet
    shuffle without leaving the ground long enough to count as steps, GaitMonitor).

    v = mean forward speed, d = distance, v_t = TARGET_SPEED_MPS, v_b = BONUS_SPEED_MPS,
    T = rollout duration. Every fall scores below every run without one; among falls, later
    and further is better (so the search climbs out of falling regions).
    """
    distance = float(result['distance_m'])
    speed = float(result['mean_speed_mps'] or 0.0)
    cv = result['stride_cv']
    if result['fell'] or speed < GATE_SPEED_MPS or cv is None:
        survived = (min(float(result['fall_time_s'] or 0.0) / duration_s, 1.0) if result['fell']
                    else 1.0)
        progress = min(max(distance / (TARGET_SPEED_MPS * duration_s), 0.0), 1.0)
        return FALL_SCORE + survived + 0.5 * progress
    progress = min(max(speed / TARGET_SPEED_MPS, 0.0), 1.0)
    score = SPEED_WEIGHT * progress
    score += 0.5 * min(max(speed - TARGET_SPEED_MPS, 0.0) / BONUS_SPEED_MPS, 1.0)
    score += STEADY_WEIGHT * progress * (1.0 - min(cv / STEADY_CV, 1.0))
    return score + slope_rhythm_term(result) + slope_speed_term(result)


CLIMB_M = 0.2
"""How far up the upslope a run must walk to count as crossing the V [m]."""


def climbed(up: Mapping[str, Any]) -> bool:
    """Whether a V run's upslope segment (metrics' segments) walked up it: at least CLIMB_M at a
    walking speed (GATE_SPEED_MPS), not only stepped in place at its foot."""
    speed, duration = up.get('mean_speed_mps') or 0.0, up.get('duration_s') or 0.0
    return speed >= GATE_SPEED_MPS and speed * duration >= CLIMB_M


def v_segments(result: Mapping[str, Any]) -> tuple[Mapping[str, Any], Mapping[str, Any]]:
    """A V run's downslope and upslope segments (metrics' segments; {} where missing)."""
    segments = {s['name']: s for s in result.get('segments') or []}
    return segments.get('down', {}), segments.get('up', {})


def _shift_term(weight: float, down: float, up: float, saturation: float) -> float:
    """weight (1 + clip((down - up) / (saturation down), -1, 1)) / 2: the whole weight for an
    upslope value `saturation` (relative) below the downslope's, half for the same, none for
    one as much above."""
    shift = min(max((down - up) / (saturation * down), -1.0), 1.0)
    return weight * 0.5 * (1.0 + shift)


SLOPE_RHYTHM_WEIGHT = 2.0
"""Range of slope_rhythm_term, from a CPG clearly faster on the upslope to one clearly slower:
as much as a steady stride is worth (STEADY_WEIGHT), since it is one of the thesis' results."""
SLOPE_RHYTHM_SHIFT = 0.05
"""The relative shift |f_down - f_up| / f_down at which slope_rhythm_term saturates."""


def slope_rhythm_term(result: Mapping[str, Any]) -> float:
    """Thesis Fig. 5.18 as a score: on a slope_down_up terrain (a result with segments) the
    CPG slows on the upslope. _shift_term of the segments' CPG frequencies, saturating at
    SLOPE_RHYTHM_SHIFT: a 5 % slowdown earns the whole weight, a 5 % speed-up nothing, the same
    rhythm on both slopes half the weight. A run that measures no upslope rhythm (it stops
    short of the upslope or stands on it) earns nothing: stopping before the V must not pay.
    0 on terrains without segments. Never negative, so a walk still scores above any fall.
    """
    down, up = (s.get('cpg_frequency_hz') for s in v_segments(result))
    if not down or not up:
        return 0.0
    return _shift_term(SLOPE_RHYTHM_WEIGHT, down, up, SLOPE_RHYTHM_SHIFT)


SLOPE_SPEED_WEIGHT = 2.0
"""Range of slope_speed_term: as slope_rhythm_term's (the other half of the thesis' V)."""
SLOPE_SPEED_SHIFT = 0.2
"""The relative slowdown (v_down - v_up) / v_down at which slope_speed_term saturates."""


def slope_speed_term(result: Mapping[str, Any]) -> float:
    """Thesis Fig. 5.17 as a score: on a slope_down_up terrain the robot walks slower up the
    slope than down it. _shift_term of the segments' speeds along the slope, saturating at
    SLOPE_SPEED_SHIFT (20 % slower up earns the whole weight). Only a run that climbed
    (climbed) earns any: stalling or standing on the upslope, the slowest climb of all, must
    not pay. 0 on terrains without segments; never negative.
    """
    down, up = v_segments(result)
    if not climbed(up) or not down.get('mean_speed_mps'):
        return 0.0
    return _shift_term(SLOPE_SPEED_WEIGHT, down['mean_speed_mps'], up['mean_speed_mps'],
                       SLOPE_SPEED_SHIFT)


TRACKING_TOLERANCE = 0.2
"""A segment tracks its command when its speed is within 20 % of it (or TRACKING_FLOOR_MPS)."""
TRACKING_FLOOR_MPS = 0.02
TRACKING_WEIGHT = 2.0
"""Weight of tracking the commanded speeds in a speed rollout's score (as SPEED_WEIGHT)."""


def speed_tracking_score(result: Mapping[str, Any], duration_s: float) -> float:
    """Score of a rollout with commanded speeds (a gait table's, Scenario.speed_schedule).

    No fall: TRACKING_WEIGHT mean_k (1 - min(e_k, 3) / 3) over the segments of
    command_segments, e_k = |v_k - c_k| / max(0.2 c_k, 0.02 m/s) (v_k the speed over the second
    half of segment k, c_k its command; within the target's tolerance e_k <= 1), and for one
    held speed above 0 + STEADY_WEIGHT (1 - min(stride_cv / STEADY_CV, 1)) (a shuffle without
    counted strides earns none of that).                                        in [0, 4]
    Fall at t: FALL_SCORE + t / T, below any rollout without a fall.            in [-2, -1]
    """
    if result['fell']:
        return FALL_SCORE + min(float(result['fall_time_s'] or 0.0) / duration_s, 1.0)
    segments = [s for s in result['command_segments'] or [] if s['mean_speed_mps'] is not None]
    if not segments:
        return FALL_SCORE + 1.0
    terms = []
    for segment in segments:
        commanded = segment['commanded_mps']
        tolerance = max(TRACKING_TOLERANCE * commanded, TRACKING_FLOOR_MPS)
        error = abs(segment['mean_speed_mps'] - commanded) / tolerance
        terms.append(1.0 - min(error, 3.0) / 3.0)
    score = TRACKING_WEIGHT * sum(terms) / len(terms)
    if len(segments) == 1 and segments[0]['commanded_mps'] > 0.0:
        cv = result['stride_cv']
        score += 0.0 if cv is None else STEADY_WEIGHT * (1.0 - min(cv / STEADY_CV, 1.0))
    return score


WORST_SHARE = 0.25
"""trial_score weighs the worst quarter of the rollouts as much as all of them together."""


def trial_score(scores: Sequence[float]) -> float:
    """The objective: (mean of all rollout scores + mean of the worst WORST_SHARE of them) / 2.

    A gait that walks in most worlds but falls in one (a knife edge in timing or model) loses
    about as much as the fall costs (>= 2.5 against walking), not a twelfth of it.
    """
    ordered = sorted(float(s) for s in scores)
    worst = ordered[:max(1, math.ceil(WORST_SHARE * len(ordered)))]
    return 0.5 * (sum(ordered) / len(ordered) + sum(worst) / len(worst))


def _rollout_figures(result: Mapping[str, Any], score: float) -> dict[str, Any]:
    return {'score': score, 'fell': result['fell'], 'fall_time_s': result['fall_time_s'],
            'distance_m': result['distance_m'], 'mean_speed_mps': result['mean_speed_mps'],
            'stride_cv': result['stride_cv'], 'cpg_frequency_hz': result['cpg_frequency_hz'],
            'command_segments': result['command_segments'], 'skipped': False}


def evaluate_preset(preset: Mapping[str, Mapping[str, Any]], scenarios: Sequence[Scenario],
                    duration_s: float, gate: bool = True) -> dict[str, Any]:
    """Score `preset` over `scenarios` (rollout_score, trial_score).

    With `gate`, GATE_SCENARIO runs first and decides whether the rest run (see there).
    Returns {'score', 'rollouts': {name: {'score', 'fell', 'fall_time_s', 'distance_m',
    'mean_speed_mps', 'stride_cv', 'cpg_frequency_hz', 'skipped'}}}.
    """
    ordered = sorted(scenarios, key=lambda s: s.name != GATE_SCENARIO) if gate else scenarios
    rollouts: dict[str, dict[str, Any]] = {}
    scores = []
    gate_score = None
    for scenario in ordered:
        duration = scenario.duration_s or duration_s
        if gate_score is not None:
            rollouts[scenario.name] = {'score': gate_score, 'skipped': True}
            scores.append(gate_score)
            continue
        commanded = scenario.speed_schedule is not None
        with warnings.catch_warnings():
            warnings.simplefilter('ignore', OscillationConditionWarning)
            loop = ClosedLoop(with_speed(preset, schedule=scenario.speed_schedule) if commanded
                              else preset, scenario.terrain, timing=scenario.timing,
                              model=scenario.model)
        result = loop.run(duration, push=scenario.push)
        score = (speed_tracking_score if commanded else rollout_score)(result, duration)
        scores.append(score)
        rollouts[scenario.name] = _rollout_figures(result, score)
        if gate and scenario.name == GATE_SCENARIO and score < 0.0:   # fell or did not walk
            gate_score = FALL_SCORE
    return {'score': trial_score(scores), 'rollouts': rollouts}
