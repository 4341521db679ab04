"""The in-process closed loop: the same cores the three nodes wrap, composed in one process.

Per control period, exactly what the graph does in sync mode, through the same per-tick
functions the nodes call:

1. the simulator's state of tick t (biped_sim.BipedSim arrays);
2. the CPG update (cpg_node): cpg_generator.tick.cpg_tick with dt = stamp difference (0 on
   the first tick), hip/knee angles and rates as feedback, stance per leg from the foot
   normal force (node_support.stance, the rule of every node);
3. the controller (posture_controller_node): trunk pitch, pitch rate and yaw from the IMU
   (posture_controller.trunk_angles_from_imu), PostureController.compute;
4. the torques go down the command link (biped_sim.command_link, as in biped_sim_node): with
   no latency the simulator holds them for the next control period; with a latency they act
   that much later, the previous command held until then.

What a real robot adds (gait_tools.robot_timing) is optional: another control period, a
command latency with jitter, and model error (masses, ground, friction, IMU noise).

No ROS import: the harness runs many times faster than real time, which is what makes the
gait searchable (gait_search) and the graph testable against it.
"""
from __future__ import annotations

import collections
import contextlib
import dataclasses
import math
import os
import time
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from biped_sim.gait_monitor import GaitMonitor
from biped_sim.model import JOINT_NAMES
from biped_sim.simulator import BipedSim, SimulationDiverged
from biped_sim.terrain import SLOPE_START_M, TerrainSpec
from cpg_generator.factory import create_cpg
from cpg_generator.params import CPG_JOINT_NAMES, load_params_file, preset_path
from cpg_generator.params import NODE_SPECS as CPG_NODE_SPECS
from cpg_generator.speed import (TABLE_PREFIX, check_speed, parse_schedule,
                                 speed_command_from_values, split_speed_values)
from cpg_generator.tick import cpg_tick
from posture_controller import (PostureController, PostureControllerParams,
                                trunk_angles_from_imu)
from posture_controller.parameters import NODE_SPECS as CONTROLLER_NODE_SPECS
from node_support.spec import check
from node_support.stance import STANCE_SPECS, FeetStance

from gait_tools import metrics
from gait_tools.robot_timing import LoopTiming, ModelError

# Node parameters that configure the node, not the core (the harness has no topics): each
# node's own specs, and use_sim_time.
CPG_NODE_ONLY = tuple(spec.name for spec in CPG_NODE_SPECS) + ('use_sim_time',)
CONTROLLER_NODE_ONLY = tuple(spec.name for spec in CONTROLLER_NODE_SPECS) + ('use_sim_time',)
SIM_KEYS = ('control_period', 'physics_timestep', 'torque_limits', 'initial_pose',
            'fall_height', 'fall_tilt_deg')

PUSH_WINDOW_S = 0.1
"""Pushes are a constant force over this window: force = impulse / PUSH_WINDOW_S."""
PUSH_DIRECTIONS = {'forward': (1.0, 0.0, 0.0), 'backward': (-1.0, 0.0, 0.0),
                   'left': (0.0, 1.0, 0.0), 'right': (0.0, -1.0, 0.0)}
MAX_PUSH_IMPULSE_NS = 100.0
MAX_DURATION_S = 3600.0
"""The longest run [s of sim time]."""

_CPG_INDEX = [JOINT_NAMES.index(name) for name in CPG_JOINT_NAMES]


@dataclasses.dataclass(frozen=True)
class Push:
    """An impulse [N s] on the trunk at `time_s`, spread over PUSH_WINDOW_S."""

    time_s: float
    impulse_ns: float
    direction: str = 'forward'

    def __post_init__(self):
        if self.direction not in PUSH_DIRECTIONS:
            raise ValueError(f'push direction={self.direction!r} must be one of '
                             f'{list(PUSH_DIRECTIONS)}')
        if not (math.isfinite(self.time_s) and self.time_s >= 0):
            raise ValueError(f'push time={self.time_s} s must be >= 0')
        if not (math.isfinite(self.impulse_ns) and 0 <= self.impulse_ns <= MAX_PUSH_IMPULSE_NS):
            raise ValueError(f'push impulse={self.impulse_ns} N s out of range '
                             f'[0, {MAX_PUSH_IMPULSE_NS:g}]')


class Preset(dict):
    """A preset by node name ({node: {param: value}}) that remembers its file (`source`), so
    ClosedLoop's errors about its values can name the file."""

    def __init__(self, sections: Mapping[str, Mapping[str, Any]], source: str | None = None):
        super().__init__(sections)
        self.source = source


def load_preset(name_or_path: str | os.PathLike) -> Preset:
    """A preset: a params file, or a name in share/cpg_generator/config.

    Anything that exists as a path, ends in .yaml/.yml or holds a '/' is read as a file, so a
    folder, a text or a binary file is reported as such. Raises ValueError naming the file
    (or the unknown preset name) and the problem, in one line.
    """
    text = os.fspath(name_or_path)
    is_file = text.endswith(('.yaml', '.yml')) or '/' in text or os.path.lexists(text)
    path = Path(text) if is_file else preset_path(text)
    return Preset(load_params_file(path), source=text if is_file else str(path))


def with_speed(preset: Mapping[str, Mapping[str, Any]], speed: float | None = None,
               schedule: str | None = None) -> dict:
    """A copy of `preset` with cpg_node's `speed` or `speed_schedule` set (None: as it is),
    a Preset's `source` kept. ClosedLoop checks them against the preset's gait table; so does
    cpg_node."""
    sections = {node: dict(values) for node, values in preset.items()}
    cpg = sections.setdefault('cpg_node', {})
    if speed is not None:
        cpg['speed'] = speed
    if schedule is not None:
        cpg['speed_schedule'] = schedule
    return Preset(sections, getattr(preset, 'source', None))


def check_speed_flags(loop: 'ClosedLoop', speed: float | None, schedule: str | None) -> None:
    """ValueError naming --speed or --speed-schedule when `loop`'s preset cannot follow it:
    it has no gait table, or a speed is outside the table's range (the schedule's form is
    cpg_generator.speed.parse_schedule's check)."""
    flag = '--speed' if speed is not None else '--speed-schedule'
    if speed is None and schedule is None:
        return
    if loop.speed is None:
        raise ValueError(f'{flag}: this preset has no gait table, so its speed cannot be '
                         'commanded (docs/walking.md lists the presets with one)')
    table = loop.speed.table
    if speed is not None:
        check_speed(speed, table, '--speed')
    for k, (_, value) in enumerate(parse_schedule(schedule or '', flag), start=1):
        check_speed(value, table, f'--speed-schedule entry {k}: speed')


def _without(section: Mapping[str, Any], keys) -> dict[str, Any]:
    return {k: v for k, v in section.items() if k not in keys}


@contextlib.contextmanager
def _section(node: str):
    """Name the node section in a core's error; a wrong type there is a bad value too."""
    try:
        yield
    except (TypeError, ValueError) as exc:
        raise ValueError(f'{node}: {exc}') from None


def _feet_stance(cpg_values: Mapping[str, Any]) -> FeetStance:
    """cpg_node's stance rule from its stance_threshold_on/_off, checked as the node checks
    them."""
    on, off = (check(spec, cpg_values.get(spec.name, spec.default)) for spec in STANCE_SPECS)
    return FeetStance(on, off)


def segment_boundaries(terrain: TerrainSpec) -> list[tuple[str, float, float]] | None:
    """Trunk-x ranges of the 'down' and 'up' parts of a slope_down_up terrain, else None."""
    if terrain.kind != 'slope_down_up':
        return None
    turn = SLOPE_START_M + terrain.transition_m
    return [('down', SLOPE_START_M, turn), ('up', turn, math.inf)]


class ClosedLoop:
    """Simulator, CPG and controller cores wired as the ROS graph wires the nodes."""

    def __init__(self, preset: Mapping[str, Mapping[str, Any]], terrain: TerrainSpec,
                 timing: LoopTiming = LoopTiming(), model: ModelError = ModelError()):
        """Build the three cores from `preset` ({node: {param: value}}, e.g. load_preset's).

        `timing` (control period, command latency and jitter) and `model` (mass, ground,
        friction, IMU noise, actuators) are what a real robot adds (gait_tools.robot_timing); the
        defaults are the graph's lockstep on the model itself.

        Raises ValueError (and no other exception) for a bad preset: the message names the
        file (a Preset's `source`), the node section, the parameter and the problem.
        """
        source = getattr(preset, 'source', None)
        self.timing, self.model = timing, model
        try:
            self._build(preset, terrain)
        except ValueError as exc:
            raise ValueError(f'{source}: {exc}' if source else str(exc)) from None

    def _build(self, preset, terrain):
        if not isinstance(preset, Mapping):
            raise ValueError(f'a preset maps node names to parameters; got '
                             f'{type(preset).__name__}')
        sections = {}
        for node in ('cpg_node', 'posture_controller_node', 'biped_sim_node'):
            sections[node] = preset.get(node, {})
            if not isinstance(sections[node], Mapping):
                raise ValueError(f'{node}: expected a mapping of parameters, got '
                                 f'{sections[node]!r}')
        cpg_values = dict(sections['cpg_node'])
        controller_values = dict(sections['posture_controller_node'])
        sim_values = dict(sections['biped_sim_node'])
        unknown = sorted(set(sim_values) - set(SIM_KEYS) - {'mode', 'use_sim_time'})
        if unknown:
            raise ValueError(f'biped_sim_node section: parameters {unknown} are not used by '
                             f'the harness (known: {list(SIM_KEYS)})')
        self.terrain = terrain
        with _section('cpg_node'):
            self.feet = _feet_stance(cpg_values)
            speed_values, cpg_values = split_speed_values(_without(cpg_values, CPG_NODE_ONLY))
            self.cpg = create_cpg(cpg_values)
            self.speed = speed_command_from_values(speed_values, self.cpg.model)
            twice = [] if self.speed is None else sorted(set(self.speed.table.columns) &
                                                         set(cpg_values))
            if twice:
                raise ValueError(f'{twice[0]} is given and in the gait table ({TABLE_PREFIX}'
                                 f'{twice[0]}): a preset gives each value once')
        with _section('posture_controller_node'):
            self.controller = PostureController(PostureControllerParams.from_dict(
                _without(controller_values, CONTROLLER_NODE_ONLY)))
        sim_kwargs = {k: sim_values[k] for k in SIM_KEYS if k in sim_values}
        if 'initial_pose' in sim_kwargs and not sim_kwargs['initial_pose']:
            sim_kwargs['initial_pose'] = None
        if self.timing.control_period_s is not None:
            sim_kwargs['control_period'] = self.timing.control_period_s
        with _section('biped_sim_node'):
            self.sim = BipedSim(terrain=terrain, ground=self.model.ground(),
                                mass_scale=self.model.mass_scale,
                                actuators=self.model.actuators, **sim_kwargs)
        self.link = self.timing.command_link(self.sim.physics_step_ns, len(JOINT_NAMES))
        self.monitor = GaitMonitor()

    def settings(self) -> dict[str, float]:
        """The timing and model this loop runs with, in gait_eval's JSON keys and units."""
        return {'control_period_s': self.sim.control_period,
                'latency_ms': self.timing.latency_s * 1e3,
                'jitter_ms': self.timing.jitter_s * 1e3,
                'target_lag_periods': self.timing.target_lag_periods,
                'mass_scale': self.model.mass_scale,
                'ground_stiffness': self.model.ground_stiffness,
                'ground_damping': self.model.ground_damping,
                'friction': self.model.friction,
                'imu_noise_rad': self.model.imu_noise_rad,
                'ground_model': self.model.ground_model,
                'actuators': (None if self.model.actuators is None
                              else self.model.actuators.as_dict())}

    def run(self, duration_s: float, push: Push | None = None,
            progress: Callable[[dict], None] | None = None,
            record: bool = False) -> dict:
        """Run from the home pose for `duration_s` of sim time or until the robot falls.

        Returns the summary of gait_tools.metrics.summary; with `record`, also 'trace':
        per tick, time, joint positions/velocities/efforts (efforts: the torque that acted
        in the period before), CPG targets, the CPG's neuron outputs y_e, y_f and frequency
        estimate, the controller's command, the feet's normal forces, trunk position,
        orientation (quaternion x y z w) and pitch (gait_tools.series.WalkSeries.from_trace
        makes it the series of a recorded walk), and the commanded speed (NaN without a gait
        table).
        """
        if not (math.isfinite(duration_s) and 0 < duration_s <= MAX_DURATION_S):
            raise ValueError(f'duration={duration_s} s out of range (0, {MAX_DURATION_S:g}]')
        sim, cpg, controller, monitor = self.sim, self.cpg, self.controller, self.monitor
        speed = self.speed
        sim.reset()
        cpg.reset()
        if speed is not None:
            speed.reset()
        controller.reset()
        monitor.reset(sim.trunk_position[0], sim.time_ns)
        ticks = int(round(duration_s / sim.control_period))
        times = np.zeros(ticks + 1)
        trunk_x = np.zeros(ticks + 1)
        hip_target = np.zeros(ticks + 1)
        commanded = np.full(ticks + 1, np.nan)
        trace = _Trace(ticks + 1) if record else None
        push_tick = None if push is None else int(round(push.time_s / sim.control_period))
        positions, velocities = sim.joint_positions, sim.joint_velocities
        orientation, gyro = sim.imu_orientation, sim.imu_angular_velocity
        left, right = sim.left_foot_wrench, sim.right_foot_wrench
        feet = self.feet
        feet.reset()
        link = self.link
        link.reset()
        period_ns = int(round(sim.control_period * 1e9))
        imu_noise = self.model.imu_noise_rad
        noise = np.random.default_rng(self.timing.seed)
        last_ns = None
        lag = self.timing.target_lag_periods
        # the targets of the last `lag` + 1 ticks, oldest first (until then: the first ones)
        answered = collections.deque(maxlen=lag + 1) if lag else None
        fell, fall_time = False, None
        wall_start = time.perf_counter()
        next_progress = 1.0
        n = 0
        for n in range(ticks + 1):
            t_ns = sim.time_ns
            # cpg_node
            dt_ns = 0 if last_ns is None else t_ns - last_ns
            dt = dt_ns * 1e-9
            last_ns = t_ns
            cpg_tick(cpg, dt, positions[_CPG_INDEX], velocities[_CPG_INDEX], left[2], right[2],
                     feet, speed, t_ns)
            if speed is not None:
                commanded[n] = speed.commanded
            targets = cpg.targets
            if answered is not None:   # the controller has the targets of `lag` ticks before
                answered.append(targets.copy())
                targets = answered[0]
            # posture_controller_node
            pitch, pitch_rate, yaw = trunk_angles_from_imu(*orientation.tolist(),
                                                           *gyro.tolist())
            if imu_noise:
                pitch += imu_noise * noise.standard_normal()
                pitch_rate += imu_noise * noise.standard_normal()
            torques = controller.compute(positions, velocities, targets, pitch, pitch_rate,
                                         left[2], right[2], yaw, dt_ns)
            link.send(t_ns, torques)
            times[n] = t_ns / 1e9
            trunk_x[n] = sim.trunk_position[0]
            hip_target[n] = targets[0]
            if trace is not None:
                trace.store(n, t_ns, sim, targets, pitch, torques, cpg)
            if fell or n == ticks:
                break
            if push_tick is not None and n == push_tick:
                force = push.impulse_ns / PUSH_WINDOW_S
                sim.apply_push([force * c for c in PUSH_DIRECTIONS[push.direction]],
                               PUSH_WINDOW_S)
            # biped_sim_node
            try:
                for steps, acting in link.hold(t_ns, t_ns + period_ns):
                    sim.step(acting, steps)
            except SimulationDiverged:
                fell, fall_time = True, sim.time_ns / 1e9
                break
            down, reason = sim.fall_status()
            monitor.update(sim.time_ns, left[2], right[2], sim.trunk_position[0], down, reason)
            if down:
                # the graph still answers the state of the fall tick; so does the harness
                fell, fall_time = True, sim.time_ns / 1e9
            if progress is not None and sim.time_ns / 1e9 >= next_progress:
                next_progress += 1.0
                progress({'sim_time_s': sim.time_ns / 1e9, 'distance_m': monitor.distance,
                          'speed_mps': monitor.speed, 'steps': len(monitor.touchdowns)})
        wall = time.perf_counter() - wall_start
        used = n + 1
        times, trunk_x, hip_target = times[:used], trunk_x[:used], hip_target[:used]
        commanded = commanded[:used]
        touchdowns = [(t / 1e9, foot) for t, foot in monitor.touchdowns]
        boundaries = segment_boundaries(self.terrain)
        result = metrics.summary(
            fell=fell, fall_time_s=fall_time, sim_time_s=float(times[-1]),
            distance_m=float(trunk_x[-1] - trunk_x[0]), touchdowns=touchdowns, times=times,
            hip_target=hip_target,
            segments=None if boundaries is None else metrics.segment_metrics(
                times, trunk_x, hip_target, boundaries),
            wall_time_s=wall,
            command_segments=None if speed is None else metrics.command_segments(
                times, trunk_x, commanded, fall_time))
        if trace is not None:
            result['trace'] = trace.arrays(used)
            result['trace']['commanded_speed'] = commanded
            result['touchdowns'] = touchdowns
        return result


class _Trace:
    """Preallocated per-tick record of a run (for plots and the graph comparison)."""

    def __init__(self, size: int):
        self.time_ns = np.zeros(size, dtype=np.int64)
        self.positions = np.zeros((size, len(JOINT_NAMES)))
        self.velocities = np.zeros((size, len(JOINT_NAMES)))
        self.efforts = np.zeros((size, len(JOINT_NAMES)))
        self.targets = np.zeros((size, len(CPG_JOINT_NAMES)))
        self.commands = np.zeros((size, len(JOINT_NAMES)))
        self.trunk = np.zeros((size, 3))
        self.trunk_orientation = np.zeros((size, 4))
        self.pitch = np.zeros(size)
        self.y_extensor = np.zeros((size, len(CPG_JOINT_NAMES)))
        self.y_flexor = np.zeros((size, len(CPG_JOINT_NAMES)))
        self.cpg_frequency = np.zeros(size)
        self.left_force = np.zeros(size)
        self.right_force = np.zeros(size)

    def store(self, n, t_ns, sim, targets, pitch, commands, cpg):
        self.time_ns[n] = t_ns
        self.positions[n] = sim.joint_positions
        self.velocities[n] = sim.joint_velocities
        self.efforts[n] = sim.joint_efforts
        self.targets[n] = targets
        self.commands[n] = commands
        self.trunk[n] = sim.trunk_position
        self.trunk_orientation[n] = sim.trunk_orientation
        self.pitch[n] = pitch
        self.y_extensor[n] = cpg.y_extensor
        self.y_flexor[n] = cpg.y_flexor
        self.cpg_frequency[n] = cpg.frequency_hz
        self.left_force[n] = sim.left_foot_wrench[2]
        self.right_force[n] = sim.right_foot_wrench[2]

    def arrays(self, used: int) -> dict[str, np.ndarray]:
        return {name: value[:used] for name, value in vars(self).items()}
