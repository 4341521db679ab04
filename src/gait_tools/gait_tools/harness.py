"""The in-process closed loop: the same cores the three nodes wrap, composed in one process.

Per control period, exactly what the graph does in sync mode:

1. the simulator's state of tick t (biped_sim.BipedSim arrays);
2. the CPG update (cpg_node): dt = stamp difference (0 on the first tick), hip/knee angles
   and rates as feedback, stance per leg from the foot normal force
   (cpg_generator.stance.leg_in_stance);
3. the controller (posture_controller_node): trunk pitch, pitch rate and yaw from the IMU
   quaternion and gyro, PostureController.compute;
4. the simulator holds those torques for one control period.

No ROS import: the harness runs many times faster than real time, which is what makes the
gait searchable (gait_search) and the graph testable against it.
"""
from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from biped_sim.gait_monitor import GaitMonitor
from biped_sim.model import JOINT_NAMES
from biped_sim.simulator import BipedSim, SimulationDiverged
from biped_sim.terrain import SLOPE_START_M, TerrainSpec
from cpg_generator.factory import create_cpg
from cpg_generator.matsuoka import CpgDivergedError
from cpg_generator.params import CPG_JOINT_NAMES, load_params_file, preset_path
from cpg_generator.stance import STANCE_FORCE_THRESHOLD_N, leg_in_stance
from posture_controller import (PostureController, PostureControllerParams,
                                trunk_pitch_from_quaternion, trunk_pitch_rate_from_gyro,
                                trunk_yaw_from_quaternion)

from gait_tools import metrics

# Node parameters that configure the node, not the core (the harness has no topics).
CPG_NODE_ONLY = ('mode', 'joint_names', 'stance_force_threshold', 'use_sim_time')
CONTROLLER_NODE_ONLY = ('mode', 'joints', 'input_timeout', 'sync_wait_timeout', 'use_sim_time')
SIM_KEYS = ('control_period', 'physics_timestep', 'torque_limits', 'initial_pose',
            'fall_height', 'fall_tilt_deg')

PUSH_WINDOW_S = 0.1
"""Pushes are a constant force over this window: force = impulse / PUSH_WINDOW_S."""
PUSH_DIRECTIONS = {'forward': (1.0, 0.0, 0.0), 'backward': (-1.0, 0.0, 0.0),
                   'left': (0.0, 1.0, 0.0), 'right': (0.0, -1.0, 0.0)}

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
        if not (math.isfinite(self.impulse_ns) and 0 <= self.impulse_ns <= 100):
            raise ValueError(f'push impulse={self.impulse_ns} N s out of range [0, 100]')


def load_preset(name_or_path: str) -> dict[str, dict[str, Any]]:
    """A preset (name in share/cpg_generator/config, or a params-file path) by node name."""
    path = name_or_path if name_or_path.endswith(('.yaml', '.yml')) else \
        preset_path(name_or_path)
    return load_params_file(path)


def _without(section: Mapping[str, Any], keys) -> dict[str, Any]:
    return {k: v for k, v in section.items() if k not in keys}


def segment_boundaries(terrain: TerrainSpec) -> list[tuple[str, float, float]] | None:
    """Trunk-x ranges of the 'down' and 'up' parts of a slope_down_up terrain, else None."""
    if terrain.kind != 'slope_down_up':
        return None
    turn = SLOPE_START_M + terrain.transition_m
    return [('down', SLOPE_START_M, turn), ('up', turn, math.inf)]


class ClosedLoop:
    """Simulator, CPG and controller cores wired as the ROS graph wires the nodes."""

    def __init__(self, preset: Mapping[str, Mapping[str, Any]], terrain: TerrainSpec):
        cpg_values = dict(preset.get('cpg_node', {}))
        controller_values = dict(preset.get('posture_controller_node', {}))
        sim_values = dict(preset.get('biped_sim_node', {}))
        unknown = sorted(set(sim_values) - set(SIM_KEYS) - {'mode', 'use_sim_time'})
        if unknown:
            raise ValueError(f'biped_sim_node section: parameters {unknown} are not used by '
                             f'the harness (known: {list(SIM_KEYS)})')
        self.stance_force = float(cpg_values.get('stance_force_threshold',
                                                 STANCE_FORCE_THRESHOLD_N))
        self.terrain = terrain
        self.cpg = create_cpg(_without(cpg_values, CPG_NODE_ONLY))
        self.controller = PostureController(PostureControllerParams.from_dict(
            _without(controller_values, CONTROLLER_NODE_ONLY)))
        sim_kwargs = {k: sim_values[k] for k in SIM_KEYS if k in sim_values}
        if 'initial_pose' in sim_kwargs and not sim_kwargs['initial_pose']:
            sim_kwargs['initial_pose'] = None
        self.sim = BipedSim(terrain=terrain, **sim_kwargs)
        self.monitor = GaitMonitor()

    def run(self, duration_s: float, push: Push | None = None,
            progress: Callable[[dict], None] | None = None,
            record: bool = False) -> dict:
        """Run from the home pose for `duration_s` of sim time or until the robot falls.

        Returns the summary of gait_tools.metrics.summary; with `record`, also 'trace':
        arrays of time, joint positions/velocities/efforts, CPG targets, trunk x/z/pitch.
        """
        if not (math.isfinite(duration_s) and 0 < duration_s <= 3600):
            raise ValueError(f'duration={duration_s} s out of range (0, 3600]')
        sim, cpg, controller, monitor = self.sim, self.cpg, self.controller, self.monitor
        sim.reset()
        cpg.reset()
        controller.reset()
        monitor.reset(sim.trunk_position[0], sim.time_ns)
        ticks = int(round(duration_s / sim.control_period))
        times = np.zeros(ticks + 1)
        trunk_x = np.zeros(ticks + 1)
        hip_target = np.zeros(ticks + 1)
        trace = _Trace(ticks + 1) if record else None
        push_tick = None if push is None else int(round(push.time_s / sim.control_period))
        positions, velocities = sim.joint_positions, sim.joint_velocities
        orientation, gyro = sim.imu_orientation, sim.imu_angular_velocity
        left, right = sim.left_foot_wrench, sim.right_foot_wrench
        threshold = self.stance_force
        last_ns = None
        fell, fall_time = False, None
        wall_start = time.perf_counter()
        next_progress = 1.0
        n = 0
        for n in range(ticks + 1):
            t_ns = sim.time_ns
            # cpg_node
            dt = 0.0 if last_ns is None else (t_ns - last_ns) * 1e-9
            last_ns = t_ns
            try:
                targets = cpg.step(dt, positions[_CPG_INDEX], velocities[_CPG_INDEX],
                                   leg_in_stance(left[2], threshold),
                                   leg_in_stance(right[2], threshold))
            except CpgDivergedError:
                cpg.reset()
                targets = cpg.targets
            # posture_controller_node
            x, y, z, w = orientation.tolist()
            pitch = trunk_pitch_from_quaternion(x, y, z, w)
            pitch_rate = trunk_pitch_rate_from_gyro(x, y, z, w, *gyro.tolist())
            torques = controller.compute(positions, velocities, targets, pitch, pitch_rate,
                                         left[2], right[2], trunk_yaw_from_quaternion(x, y, z, w))
            times[n] = t_ns / 1e9
            trunk_x[n] = sim.trunk_position[0]
            hip_target[n] = targets[0]
            if trace is not None:
                trace.store(n, t_ns, sim, targets, pitch)
            if fell or n == ticks:
                break
            if push_tick is not None and n == push_tick:
                force = push.impulse_ns / PUSH_WINDOW_S
                sim.apply_push([force * c for c in PUSH_DIRECTIONS[push.direction]],
                               PUSH_WINDOW_S)
            # biped_sim_node
            try:
                sim.step(torques)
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
        touchdowns = [(t / 1e9, foot) for t, foot in monitor.touchdowns]
        boundaries = segment_boundaries(self.terrain)
        result = metrics.summary(
            fell=fell, fall_time_s=fall_time, sim_time_s=float(times[-1]),
            distance_m=float(trunk_x[-1] - trunk_x[0]), touchdowns=touchdowns, times=times,
            hip_target=hip_target,
            segments=None if boundaries is None else metrics.segment_metrics(
                times, trunk_x, hip_target, boundaries),
            wall_time_s=wall)
        if trace is not None:
            result['trace'] = trace.arrays(used)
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
        self.trunk = np.zeros((size, 3))
        self.pitch = np.zeros(size)

    def store(self, n, t_ns, sim, targets, pitch):
        self.time_ns[n] = t_ns
        self.positions[n] = sim.joint_positions
        self.velocities[n] = sim.joint_velocities
        self.efforts[n] = sim.joint_efforts
        self.targets[n] = targets
        self.trunk[n] = sim.trunk_position
        self.pitch[n] = pitch

    def arrays(self, used: int) -> dict[str, np.ndarray]:
        return {name: value[:used] for name, value in vars(self).items()}
