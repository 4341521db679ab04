"""The default preset walks: 10 s of level ground in the in-process closed loop (gait_eval's core).

The README ("Does it walk?") documents, for 60 s of level ground: no fall, 0.145 m/s, stride
CV 0.004, CPG 2.02 Hz, touchdowns 4.04 Hz (locked 2:1). A 10 s run from standstill gives
0.138 m/s, stride CV 0.009, CPG 2.05 Hz. The bands below are what "walks" means, not those
digits: a changed but walking gait passes, a robot that falls, stands, steps in place, shuffles
or limps does not.

Checked against broken presets when this test was written (the default of then, now the preset
lockstep, with one value changed, 10 s each): ankle_trunk_kp 0 falls at 1.7 s; tonic_input 0.5
shuffles regularly at 0.043 m/s, CV 0.006, CPG 2.26 Hz (only the speed checks catch it);
output_gain_knee 0.2 limps at 0.086 m/s, CV 0.25, 4.69 touchdowns/s at 2.53 Hz, one foot
stepping twice in a row (the stride CV, the 2:1 lock and the alternation catch it, the speed
check alone would not); hip_kp 300 stands, 0 steps, 0 Hz; tonic_input 0.2 stands with the CPG
free-running at 3.77 Hz. The last test keeps such controls in the suite, with presets that do
not depend on the default's tuning.
"""
import warnings

import numpy as np

from biped_sim.simulator import DEFAULT_FALL_TILT_DEG
from biped_sim.terrain import TerrainSpec
from cpg_generator.conditions import OscillationConditionWarning
from gait_tools.gait_eval import DEFAULT_PRESET
from gait_tools.harness import ClosedLoop, load_preset
from gait_tools.robot_timing import CONTROL_PERIOD_RANGE_S, LoopTiming
from gait_tools.walk_options import REALTIME_CONTROL_PERIOD_S

DURATION_S = 10.0
#: The walking target of the README is 0.10 m/s. 20 % below it still is walking (the 10 s
#: figure includes the start-up from standstill); a gait stepping in place, as the searched
#: gaits before main7 did at the foot of the upslope, gives ~0, a shuffling one 0.04.
MIN_SPEED_MPS = 0.08
#: The README's target for a steady limit cycle (< 0.05). The default gives 0.001-0.002; the
#: irregular gait some pushes leave the robot in has 0.4, a limping variant 0.25.
MAX_STRIDE_CV = 0.05
#: The hip rhythm must be there (a CPG that settles gives 0 Hz, as the thesis preset does).
#: The isolated default CPG runs at 2.65 Hz; entrained with the body it walks at 2.06 Hz on
#: level ground and 2.25 Hz uphill. 1.5-3 Hz leaves that entrainment room either way, and
#: excludes a CPG that runs free of the body (a standing robot's CPG at 3.8 Hz).
CPG_BAND_HZ = (1.5, 3.0)
#: One CPG cycle is one stride, a left and a right step: touchdowns / CPG cycles = 2 when the
#: legs follow the rhythm (README: 4.11 / 2.06 Hz = 2.0). 5 % either way: a foot that bounces
#: (counted touchdowns far above 2 per cycle), drags or misses steps breaks the lock.
STEPS_PER_CPG_CYCLE = (1.9, 2.1)
#: Independent of the simulator's fall detector (trunk below 0.15 m, tilt beyond 45 deg): the
#: trunk stays near its standing height (0.239 m; walking dips it 2 mm) and upright (pitch
#: within 0.05 rad walking). 90 % of the height and 0.3 rad (17 deg) tell a crouching or
#: lurching robot that has not yet "fallen" from a walking one.
MIN_TRUNK_HEIGHT_FRACTION = 0.9
MAX_TRUNK_PITCH_RAD = 0.3
#: The start-up from standstill (thesis 5.7: entrained after about three steps; the first 2 s
#: average 0.077 m/s): the alternation of the feet is checked after it (the default
#: alternates from its first step).
SETTLE_S = 2.0

# The thesis preset (Table 5.2 verbatim, eq. 4.21 fails): the CPG settles, the robot stands.
# LIMP: no controller torque at all, the robot collapses.
LIMP = {'cpg_node': {}, 'posture_controller_node': {
    name: 0.0 for name in ('hip_kp', 'hip_kd', 'knee_kp', 'knee_kd', 'ankle_kp', 'ankle_kd',
                           'ankle_trunk_kp', 'ankle_trunk_kd', 'hip_roll_kp', 'hip_roll_kd',
                           'ankle_roll_kp', 'ankle_roll_kd', 'limit_stiffness',
                           'safe_damping')}}


#: The realtime graph (scripts/walk --mode realtime) as the harness models it: its control
#: period, the command latency the EventsExecutor's graph measures on 2 cores (p50 1.1-1.3 ms,
#: p99 2-2.6 ms, docs/robot_timing.md: here 1 ms + U(0, 2 ms)) and the CPG targets one period
#: old (the controller answers a state with the newest targets it has).
REALTIME_GRAPH = LoopTiming(control_period_s=REALTIME_CONTROL_PERIOD_S, latency_s=0.001,
                            jitter_s=0.002, target_lag_periods=1)


def run_level(preset, duration_s=DURATION_S, timing=LoopTiming()):
    return ClosedLoop(preset, TerrainSpec(), timing=timing).run(duration_s, record=True)


def gait_faults(result) -> list[str]:
    """What keeps `result` (ClosedLoop.run with record=True) from being a walk; [] if none."""
    faults = []
    if result['fell']:
        faults.append(f"fell at {result['fall_time_s']} s")
    # a run ends at its last whole control period (10 s at 3 ms: 9.999 s)
    if result['sim_time_s'] <= DURATION_S - CONTROL_PERIOD_RANGE_S[1]:
        faults.append(f"the run ended at {result['sim_time_s']} s")
    speed = result['mean_speed_mps']
    if not speed >= MIN_SPEED_MPS:
        faults.append(f'mean speed {speed:.4f} m/s < {MIN_SPEED_MPS}')
    trace = result['trace']
    t, x = trace['time_ns'] * 1e-9, trace['trunk'][:, 0]
    late = t >= t[-1] - DURATION_S / 2
    if t[-1] > DURATION_S / 2:
        late_speed = (x[late][-1] - x[late][0]) / (t[late][-1] - t[late][0])
        if not late_speed >= MIN_SPEED_MPS:   # walking at the end too, not slowing to a stop
            faults.append(f'speed over the last {DURATION_S / 2:g} s {late_speed:.4f} m/s')
    cv = result['stride_cv']
    if cv is None or not cv < MAX_STRIDE_CV:
        faults.append(f'stride CV {cv}' + (' (fewer than 5 strides after the start-up)'
                                           if cv is None else f' >= {MAX_STRIDE_CV}'))
    cpg = result['cpg_frequency_hz']
    if not CPG_BAND_HZ[0] <= cpg <= CPG_BAND_HZ[1]:
        faults.append(f'CPG frequency {cpg:.3f} Hz outside {CPG_BAND_HZ}')
    ratio = result['step_frequency_hz'] / cpg if cpg > 0 else 0.0
    if not STEPS_PER_CPG_CYCLE[0] <= ratio <= STEPS_PER_CPG_CYCLE[1]:
        faults.append(f"{result['step_frequency_hz']:.3f} touchdowns/s at {cpg:.3f} Hz: "
                      f'{ratio:.3f} per CPG cycle, not 2')
    feet = [foot for time_s, foot in result['touchdowns'] if time_s >= SETTLE_S]
    if any(a == b for a, b in zip(feet, feet[1:])):
        faults.append(f'touchdowns do not alternate left/right after {SETTLE_S} s: {feet}')
    z, pitch = trace['trunk'][:, 2], trace['pitch']
    if not z.min() >= MIN_TRUNK_HEIGHT_FRACTION * z[0]:
        faults.append(f'trunk down to {z.min():.3f} m from {z[0]:.3f} m')
    if not np.abs(pitch).max() <= MAX_TRUNK_PITCH_RAD:
        faults.append(f'trunk pitch up to {np.abs(pitch).max():.3f} rad')
    return faults


def test_default_preset_walks_level_ground():
    result = run_level(load_preset(DEFAULT_PRESET))
    faults = gait_faults(result)
    summary = {k: v for k, v in result.items() if k not in ('trace', 'touchdowns')}
    assert faults == [], f'{faults}; {summary}'


def test_default_preset_walks_level_ground_in_the_realtime_graphs_timing():
    result = run_level(load_preset(DEFAULT_PRESET), timing=REALTIME_GRAPH)
    faults = gait_faults(result)
    summary = {k: v for k, v in result.items() if k not in ('trace', 'touchdowns')}
    assert faults == [], f'{faults}; {summary}'


def test_the_mx28_preset_walks_on_its_servos_with_5_ms_of_latency():
    """The preset found on the MX-28 servos (biped_sim.actuators) walks there with 5 ms + 1 ms
    of command latency on a 2 ms period, where the default on those servos shuffles at 0.05 m/s
    (docs/robot_timing.md): the same checks as the default's."""
    from biped_sim.actuators import NAMED_SETS
    from gait_tools.robot_timing import ModelError
    result = ClosedLoop(load_preset('mx28'), TerrainSpec(),
                        timing=LoopTiming(control_period_s=0.002, latency_s=0.005, jitter_s=0.001),
                        model=ModelError(actuators=NAMED_SETS['mx28'])).run(DURATION_S,
                                                                            record=True)
    faults = gait_faults(result)
    summary = {k: v for k, v in result.items() if k not in ('trace', 'touchdowns', 'actuators')}
    assert faults == [], f'{faults}; {summary}'


def test_the_latency5_preset_walks_with_5_ms_of_latency():
    """The preset searched for late commands walks level ground with 5 ms + 1 ms of command
    latency on a 2 ms period (as the default now does too, less steadily: docs/robot_timing.md):
    the same checks as the default's, over 20 s: with the latency its CPG runs fast for the
    first steps, so over 10 s it counts 1.88 touchdowns per CPG cycle, over 20 s 1.94."""
    result = run_level(load_preset('latency5'), 2 * DURATION_S,
                       timing=LoopTiming(control_period_s=0.002, latency_s=0.005, jitter_s=0.001))
    faults = gait_faults(result)
    summary = {k: v for k, v in result.items() if k not in ('trace', 'touchdowns')}
    assert faults == [], f'{faults}; {summary}'


def test_the_checks_reject_a_robot_that_stands_or_falls():
    """The checks can fail: the thesis preset stands (no step, CPG 0 Hz), LIMP collapses.

    Both use Table 5.2's CPG, which warns that eq. 4.21 fails (that is the point here)."""
    with warnings.catch_warnings():
        warnings.simplefilter('ignore', OscillationConditionWarning)
        standing = gait_faults(run_level(load_preset('thesis')))
        limp = run_level(LIMP, 3.0)
    assert any(f.startswith('mean speed') for f in standing), standing
    assert any(f.startswith('CPG frequency 0.000') for f in standing), standing
    assert any(f.startswith('stride CV None') for f in standing), standing
    assert limp['fell']
    limp_faults = gait_faults(limp)
    assert any(f.startswith('fell at') for f in limp_faults), limp_faults
    # the trunk checks do not lean on the fall detector: the collapse trips them too
    assert DEFAULT_FALL_TILT_DEG > np.degrees(MAX_TRUNK_PITCH_RAD)
    assert any(f.startswith(('trunk down', 'trunk pitch')) for f in limp_faults), limp_faults
