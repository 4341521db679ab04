"""The rollouts gait_search can score a point on (--scenarios): terrains, pushes, a robot's
timing and model error, random worlds and the realtime graph's timing."""
from __future__ import annotations

import dataclasses

import numpy as np

from biped_sim.actuators import NAMED_SETS
from biped_sim.terrain import TerrainSpec

from gait_tools.harness import Push
from gait_tools.robot_timing import LoopTiming, ModelError


@dataclasses.dataclass(frozen=True)
class Scenario:
    """One rollout of the objective: a terrain, optionally a push, a robot's timing and
    model error, for `duration_s`."""

    name: str
    terrain: TerrainSpec
    push: Push | None = None
    duration_s: float | None = None  # None: the search's --duration
    timing: LoopTiming = LoopTiming()
    model: ModelError = ModelError()
    speed_schedule: str | None = None
    """Commanded speeds (cpg_node's speed_schedule) for a preset with a gait table; such a
    rollout is scored on speed tracking (scoring.speed_tracking_score)."""

    def describe(self) -> str:
        """The rollout in words: terrain, push, duration and whatever of the robot's timing
        and model differs from the 1 ms lockstep on the nominal model."""
        parts = [self.terrain.describe()]
        if self.push is not None:
            parts.append(f'a {self.push.direction} push of {self.push.impulse_ns:g} N s at '
                         f'{self.push.time_s:g} s')
        timing, model = self.timing, self.model
        if timing.control_period_s is not None:
            parts.append(f'{timing.control_period_s * 1e3:g} ms control period')
        if timing.latency_s or timing.jitter_s:
            parts.append(f'{timing.latency_s * 1e3:.3g} ms latency' + (
                f' + U(0, {timing.jitter_s * 1e3:.3g}) ms jitter' if timing.jitter_s else ''))
        if timing.jitter_s and timing.seed:
            parts.append(f'jitter seed {timing.seed}')
        if timing.target_lag_periods:
            parts.append(f'CPG targets {timing.target_lag_periods} period late')
        if model.mass_scale != 1.0:
            parts.append(f'mass x{model.mass_scale:.3g}')
        if model.ground_stiffness != _THESIS_STIFFNESS:
            parts.append(f'ground stiffness x{model.ground_stiffness / _THESIS_STIFFNESS:.3g}')
        if model.friction != ModelError().friction:
            parts.append(f'friction {model.friction:.3g}')
        if model.imu_noise_rad:
            parts.append(f'IMU noise {model.imu_noise_rad:.3g} rad')
        if model.ground_model != ModelError().ground_model:
            parts.append(f'ground constants at each sole corner ({model.ground_model})')
        if model.actuators is not None:
            parts.append(f'actuators {model.actuators.name}')
        if self.speed_schedule is not None:
            parts.append(f'commanded speeds {self.speed_schedule} [s:m/s]')
        if self.duration_s is not None:
            parts.append(f'always {self.duration_s:g} s')
        return ', '.join(parts)

    def with_duration(self, duration_s: float) -> Scenario:
        """This scenario with its duration fixed (explicit durations win)."""
        return dataclasses.replace(self, duration_s=self.duration_s or duration_s)


_THESIS_STIFFNESS = ModelError().ground_stiffness
RANDOM_WORLDS = 6
"""How many random_<k> scenarios exist (random_world)."""


def random_world(k: int) -> Scenario:
    """Level ground in world k, drawn from the ranges a gait must survive on a real robot:
    control period 1-5 ms (0.5 ms steps), latency 0-6 ms with 0-1 ms jitter, mass x0.85-1.15,
    ground stiffness x0.5-x8 of the thesis' (log-uniform; x8 is the reading in which 40000 N/m
    acts at each sole corner), friction 0.5-1.0, IMU noise 0-0.01 rad. World k is the same in
    every trial and study (seeded by k), so trials compare on the same worlds."""
    rng = np.random.default_rng([20061, k])
    period = 0.0005 * int(rng.integers(2, 11))
    timing = LoopTiming(control_period_s=period, latency_s=float(rng.uniform(0.0, 0.006)),
                        jitter_s=float(rng.uniform(0.0, 0.001)), seed=k)
    model = ModelError(mass_scale=float(rng.uniform(0.85, 1.15)),
                       ground_stiffness=_THESIS_STIFFNESS * float(np.exp(rng.uniform(
                           np.log(0.5), np.log(8.0)))),
                       friction=float(rng.uniform(0.5, 1.0)),
                       imu_noise_rad=float(rng.uniform(0.0, 0.01)))
    return Scenario(f'random_{k}', TerrainSpec(), timing=timing, model=model)


def realtime_graph(name: str, period_s: float, latency_s: float, jitter_s: float) -> Scenario:
    """Level ground for 40 s in the realtime graph's timing (docs/robot_timing.md): control
    period `period_s`, command latency latency_s + U(0, jitter_s), and the controller answering
    each state with the CPG targets of the previous one (in realtime mode it takes the newest
    it has). The graph on 2 cores measures p50 about 1.2 ms, p99 2.6-3 ms with the
    EventsExecutor, 2.4 / 4.4 ms with the SingleThreadedExecutor at 5 ms; it fell after
    15-60 s, hence 40 s whatever the search's duration."""
    return Scenario(name, TerrainSpec(), duration_s=40.0,
                    timing=LoopTiming(control_period_s=period_s, latency_s=latency_s,
                                      jitter_s=jitter_s, target_lag_periods=1))


ACTUATED_BASES = ('level', 'level_latency5', 'level_2ms_latency5', 'level_5ms_latency5',
                  'level_5ms_latency5_steady', 'level_2ms_latency2', 'level_5ms_latency1',
                  'level_stiff8', 'level_soft')
"""The rollouts that also exist with each named actuator set on (<name>_<set>)."""


ACTUATED_JITTER_SEED = 1
"""The jitter seed of the actuated rollouts: bench/walking_envelope.py's robot cases draw
theirs with seed 0, so a gait searched on these is checked on other delays."""


def actuated(scenario: Scenario, actuator_set: str) -> Scenario:
    """`scenario` with the named actuator set on the joints (biped_sim.actuators), its jitter
    drawn with ACTUATED_JITTER_SEED."""
    return dataclasses.replace(
        scenario, name=f'{scenario.name}_{actuator_set}',
        timing=dataclasses.replace(scenario.timing, seed=ACTUATED_JITTER_SEED),
        model=dataclasses.replace(scenario.model, actuators=NAMED_SETS[actuator_set]))


JITTERED_CORNERS = ('level_latency5', 'level_2ms_latency5', 'level_5ms_latency5')
"""The robot corners whose outcome turns on the draw of the jitter: with 5 ms of latency and
1 ms of jitter a run walks, steps in place or falls with the last bits of a value, so one run
per corner says little. Each also exists as <name>_j<seed> for each of JITTER_SEEDS."""
JITTER_SEEDS = (2, 3, 4, 5)
"""Seeds of the jittered corners: bench/walking_envelope.py's robot cases draw with seed 0 and
the actuated rollouts with ACTUATED_JITTER_SEED (1), so these stay apart from both."""


def jittered(scenario: Scenario, seed: int) -> Scenario:
    """`scenario` with its jitter drawn with `seed` (<name>_j<seed>)."""
    return dataclasses.replace(scenario, name=f'{scenario.name}_j{seed}',
                               timing=dataclasses.replace(scenario.timing, seed=seed))


SPEED_STEPS = '0:0.10,8:0.20,16:0.25,24:0.15,32:0,40:0.05,48:0.15'
"""Steps up and down the speed range, a stop and a restart [s:m/s], 56 s in all."""


def speed_scenarios() -> tuple[Scenario, ...]:
    """Rollouts for a gait table: each target speed held 20 s on level ground, and the
    SPEED_STEPS schedule nominal, with 2 ms of latency and 1 ms of jitter, and on 3 mm uneven
    ground."""
    held = tuple(Scenario(f'speed_{v:.2f}', TerrainSpec(), duration_s=20.0,
                          speed_schedule=f'0:{v:g}') for v in (0.05, 0.10, 0.15, 0.20, 0.25, 0.30))
    return held + (
        Scenario('speed_steps', TerrainSpec(), duration_s=56.0, speed_schedule=SPEED_STEPS),
        Scenario('speed_steps_latency2', TerrainSpec(), duration_s=56.0,
                 timing=LoopTiming(latency_s=0.002, jitter_s=0.001),
                 speed_schedule=SPEED_STEPS),
        Scenario('speed_steps_uneven', TerrainSpec('uneven', roughness_m=0.003, seed=1),
                 duration_s=56.0, speed_schedule=SPEED_STEPS))


SCENARIOS: dict[str, Scenario] = {s.name: s for s in (
    Scenario('level', TerrainSpec()),
    Scenario('slope_down_up', TerrainSpec('slope_down_up', slope_deg=10.0, transition_m=0.6)),
    Scenario('slope_down_up_long', TerrainSpec('slope_down_up', slope_deg=10.0,
                                                transition_m=1.5)),
    Scenario('slope_down_up_40s', TerrainSpec('slope_down_up', slope_deg=10.0,
                                               transition_m=1.0), duration_s=40.0),
    Scenario('slope_down_up_60s', TerrainSpec('slope_down_up', slope_deg=10.0,
                                               transition_m=1.0), duration_s=60.0),
    Scenario('slope_down_up_2m_60s', TerrainSpec('slope_down_up', slope_deg=10.0,
                                                  transition_m=2.0), duration_s=60.0),
    *(Scenario(f'slope_down_up_noisy_s{seed}', TerrainSpec('slope_down_up', slope_deg=10.0,
                                                            transition_m=1.5),
               duration_s=60.0, timing=LoopTiming(seed=seed),
               model=ModelError(imu_noise_rad=0.002)) for seed in (11, 12)),
    Scenario('slope_up5', TerrainSpec('slope', slope_deg=5.0)),
    Scenario('slope_down5', TerrainSpec('slope', slope_deg=-5.0)),
    Scenario('slope_up10', TerrainSpec('slope', slope_deg=10.0)),
    Scenario('slope_down10', TerrainSpec('slope', slope_deg=-10.0)),
    Scenario('uneven_s1', TerrainSpec('uneven', roughness_m=0.003, seed=1)),
    Scenario('uneven_s2', TerrainSpec('uneven', roughness_m=0.003, seed=2)),
    Scenario('uneven_s3', TerrainSpec('uneven', roughness_m=0.003, seed=3)),
    Scenario('push_forward', TerrainSpec(), Push(5.0, 0.3, 'forward')),
    Scenario('push_backward', TerrainSpec(), Push(6.3, 0.3, 'backward')),
    Scenario('push_left', TerrainSpec(), Push(5.6, 0.3, 'left')),
    # A real robot's loop (gait_tools.robot_timing): the corners of the ranges a gait must
    # survive, one variation or a few at a time.
    Scenario('level_2ms_latency2', TerrainSpec(),
             timing=LoopTiming(control_period_s=0.002, latency_s=0.002, jitter_s=0.001)),
    Scenario('level_5ms_latency5', TerrainSpec(),
             timing=LoopTiming(control_period_s=0.005, latency_s=0.005, jitter_s=0.001)),
    Scenario('level_latency5_heavy_soft', TerrainSpec(),
             timing=LoopTiming(latency_s=0.005, jitter_s=0.001),
             model=ModelError(mass_scale=1.15, ground_stiffness=0.5 * _THESIS_STIFFNESS)),
    Scenario('level_2ms_light_stiff_slippery', TerrainSpec(),
             timing=LoopTiming(control_period_s=0.002),
             model=ModelError(mass_scale=0.85, ground_stiffness=8 * _THESIS_STIFFNESS,
                              friction=0.6)),
    Scenario('slope_down_up_latency2', TerrainSpec('slope_down_up', slope_deg=10.0,
                                                    transition_m=0.6),
             timing=LoopTiming(latency_s=0.002, jitter_s=0.001)),
    Scenario('uneven_s1_latency1_noisy', TerrainSpec('uneven', roughness_m=0.003, seed=1),
             timing=LoopTiming(latency_s=0.001, jitter_s=0.001),
             model=ModelError(imu_noise_rad=0.01)),
    Scenario('push_forward_latency2', TerrainSpec(), Push(5.0, 0.3, 'forward'),
             timing=LoopTiming(latency_s=0.002, jitter_s=0.001)),
    Scenario('level_5ms_latency1', TerrainSpec(),
             timing=LoopTiming(control_period_s=0.005, latency_s=0.001, jitter_s=0.001)),
    Scenario('level_latency1_grippy', TerrainSpec(), timing=LoopTiming(latency_s=0.001),
             model=ModelError(friction=1.0)),
    # The realtime graph (realtime_graph): EventsExecutor-like latency at 5, 3 and 2 ms,
    # SingleThreadedExecutor-like latency at 5 and 3 ms (_slow) and on a busy host (_busy).
    realtime_graph('level_realtime_5ms', 0.005, 0.001, 0.0025),
    realtime_graph('level_realtime_5ms_slow', 0.005, 0.002, 0.0025),
    realtime_graph('level_realtime_3ms', 0.003, 0.0012, 0.002),
    realtime_graph('level_realtime_2ms', 0.002, 0.001, 0.002),
    realtime_graph('level_realtime_3ms_slow', 0.003, 0.001, 0.0025),
    # The SingleThreadedExecutor with the recorder on a saturated 2-core host (the loop's
    # processes and the recorder at 180 % CPU): p50 1.8 ms, p99 3.6-5.6 ms, 22-70 % of the
    # periods stale. In process 1.5 + U(0, 5) ms makes the default fall (seeds 0 and 1) and
    # not van_der_pol; in that graph both fell (docs/robot_timing.md).
    realtime_graph('level_realtime_3ms_busy', 0.003, 0.0015, 0.005),
    # Corners of the robot table (docs/robot_timing.md) taken alone: the latency cases that
    # fall or step in place with ideal torque sources, the stiffest and the softest ground.
    Scenario('level_latency5', TerrainSpec(),
             timing=LoopTiming(latency_s=0.005, jitter_s=0.001)),
    Scenario('level_2ms_latency5', TerrainSpec(),
             timing=LoopTiming(control_period_s=0.002, latency_s=0.005, jitter_s=0.001)),
    Scenario('level_5ms_latency5_steady', TerrainSpec(),
             timing=LoopTiming(control_period_s=0.005, latency_s=0.005)),
    Scenario('level_stiff8', TerrainSpec(),
             model=ModelError(ground_stiffness=8 * _THESIS_STIFFNESS)),
    # The same ground with 1e-4 rad of IMU noise, a draw of the chaotic walk that the envelope's
    # run (no noise) does not make: on it the feet bounce (stance phases of 5-30 ms).
    *(Scenario(f'level_stiff8_noisy_s{seed}', TerrainSpec(), timing=LoopTiming(seed=seed),
               model=ModelError(ground_stiffness=8 * _THESIS_STIFFNESS, imu_noise_rad=1e-4))
      for seed in (11, 12)),
    Scenario('level_soft', TerrainSpec(),
             model=ModelError(ground_stiffness=0.5 * _THESIS_STIFFNESS)),
    *(random_world(k) for k in range(RANDOM_WORLDS)),
    *speed_scenarios(),
)}
SCENARIOS.update({s.name: s for s in (actuated(SCENARIOS[base], name) for name in NAMED_SETS
                                      for base in ACTUATED_BASES)})
SCENARIOS.update({s.name: s for s in (jittered(SCENARIOS[base], seed) for base in JITTERED_CORNERS
                                      for seed in JITTER_SEEDS)})
"""Rollouts the objective can use (--scenarios). slope_down_up uses a 0.6 m downhill part so a
short rollout reaches the uphill, slope_down_up_long 1.5 m (a rollout of 30 s reaches the V
at another phase of the gait, with more speed), slope_down_up_40s 1 m for 40 s whatever the
search's duration (a slow downhill walker reaches the V after 20-25 s); slope_down_up_60s and
slope_down_up_2m_60s are the V runs of the thesis page and of bench/walking_envelope.py (1 and
2 m, 60 s), slope_down_up_noisy_s<seed> a 1.5 m V with 0.002 rad of IMU noise at seeds the
envelope does not use (its noisy V runs are held out), level_stiff8_noisy_s<seed> the stiffest
ground with 1e-4 rad of IMU noise at such seeds. <corner>_j<seed>: JITTERED_CORNERS with
the jitter drawn at other seeds (JITTER_SEEDS).
The pushes come at different times so no phase of the gait is singled out."""

DEFAULT_SCENARIOS = ('level', 'slope_down10', 'slope_up10', 'slope_down_up',
                     'level_2ms_latency2', 'level_5ms_latency5', 'level_latency5_heavy_soft',
                     'level_2ms_light_stiff_slippery', 'slope_down_up_latency2',
                     'uneven_s1_latency1_noisy', 'push_forward_latency2', 'random_0',
                     'random_1', 'random_2', 'random_3')
"""A new study's rollouts: the nominal loop on level ground and the thesis' 10 deg slopes,
the corners of a real robot's timing and model error, and four worlds drawn from the whole
range (random_world). The nominal slopes keep the thesis' envelope in the objective: without
them the robust rollouts favour small, fast steps that fall on the V."""
