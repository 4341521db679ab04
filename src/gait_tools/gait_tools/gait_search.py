"""gait_search: search CPG, feedback and controller parameters that walk (thesis section 6.2).

    gait_search [--trials N] [--timeout S] [--jobs N] [--seed S]
                [--storage URL] [--study NAME] [--base PRESET]
                [--scenarios NAME,NAME,...] [--duration S] [--sampler tpe|random|cmaes]
                [--warm-start OTHER_STUDY] [--out PRESET.yaml]

The thesis finds its parameters by hand and says there is no systematic way (section 6.2).
This tool is one: an optuna study over the in-process closed loop (gait_tools.harness, the
same cores as the three nodes), scored by gait_eval metrics over several terrains, seeds and
pushes, so a parameter set has to be robust, not tuned to one track.

Storage and parallelism. Trials live in an optuna RDB storage (default SQLite under
runs/search/); the same --storage/--study resumes a study, and several machines can work on
one study through any RDB URL optuna accepts. --jobs worker processes (default: every core)
each run optuna's optimize loop on the shared storage: processes, because the rollouts are
pure-Python loops and threads would serialise on the GIL.

Reproducibility. Rollouts are deterministic, so every trial's score can be recomputed from
its parameters. The sampler of worker k is seeded with seed * 1000 + k; with --jobs 1 a
whole study is reproducible from --seed. With several workers the order in which trials
finish (and so what each sampler has seen) depends on timing.

Output. --out writes the best trial as a preset (ROS 2 params file) that cpg_node,
posture_controller_node, biped_sim_node and gait_eval load: the --base preset with the
searched keys overridden, and comments saying how it was found.

The search space (SEARCH_SPACE) and the objective (rollout_score, trial_score) are
documented where they are defined.
"""
from __future__ import annotations

import argparse
import copy
import dataclasses
import datetime
import functools
import math
import multiprocessing
import os
import shlex
import signal
import sys
import textwrap
import time
import warnings
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from biped_sim.simulator import JOINT_NAMES, BipedSim
from biped_sim.terrain import TerrainSpec
from cpg_generator.conditions import OscillationConditionWarning

from gait_tools.harness import ClosedLoop, Push, load_preset
from gait_tools.robot_timing import LoopTiming, ModelError

DEFAULT_STORAGE = 'sqlite:///runs/search/study.db'
DEFAULT_STUDY = 'gait'
DEFAULT_BASE = 'thesis'
DEFAULT_DURATION_S = 10.0
SEARCH_SPACE_VERSION = 12
"""Bumped when the searched numbers or the objective change (scores of two versions do not
compare). v8: rollouts under a real robot's timing and model error, the worse ones weighted
(trial_score), target speed 0.15 m/s. v9: the lateral PD gains searched too, and lower sagittal
gains allowed (with 5 ms of latency only low gains stand). v10: each joint PD searched as the
natural frequency and damping ratio it gives the joint's inertia (pd_gains). v11: steadiness
weighs as much as speed, and moving without counted steps is no walk (rollout_score). v12: on
the 10 deg V, a CPG slower on the upslope than on the downslope scores (thesis Fig. 5.18), a
faster one or one that never reaches the upslope does not (slope_rhythm_term)."""

CPG = 'cpg_node'
CONTROLLER = 'posture_controller_node'

# ----------------------------------------------------------------------------- search space


@dataclasses.dataclass(frozen=True)
class SearchParameter:
    """One searched number: optuna name, inclusive range, log scale, and why this range."""

    name: str
    low: float
    high: float
    log: bool
    why: str


def _pd_parameters(prefix: str, joint: str, thesis: str) -> tuple[SearchParameter, ...]:
    """The two searched numbers of one joint PD: its natural frequency and damping ratio."""
    return (SearchParameter(f'{prefix}_bandwidth', 10.0, 100.0, True,
                            f'natural frequency w [rad/s] of the {joint}: kp = I w^2. 10 rad/s '
                            "is a 1.6 Hz joint, about the gait's rhythm; 100 leaves no margin "
                            f'for 5 ms of delay. Table 5.3: {thesis}.'),
            SearchParameter(f'{prefix}_damping_ratio', 0.3, 2.0, True,
                            f'damping ratio zeta of the {joint}: kd = 2 zeta I w.'))


SEARCH_SPACE: tuple[SearchParameter, ...] = (
    # --- rhythm: Matsuoka network (eq. 5.1-5.3). Its shape (four numbers below) is searched,
    # its time scale and amplitude are set from a measured probe (see cpg_from_search_point):
    # the isolated network's frequency is searched directly.
    SearchParameter('cpg_frequency_hz', 0.8, 3.0, False,
                    'frequency of the isolated CPG (no feedback): sets tau (eq. 5.1), because '
                    'the network is time-scale invariant (tau, tau\' -> c tau, c tau\' divides '
                    'the frequency by c). 0.8-3 Hz brackets the 0.16 m legs\' pendulum rhythm '
                    '(~1.2 Hz) and the ~2 Hz of a sinusoidal pattern that walks this robot.'),
    SearchParameter('adaptation_time_ratio', 1.0, 15.0, True,
                    "tau'/tau (eq. 5.2). Taga-type walking CPGs use 2-12; the thesis has 0.67, "
                    "which makes eq. 4.21 need w_ef >= 2.5 (it has 2)."),
    SearchParameter('adaptation_gain', 1.5, 6.0, False,
                    'beta (eq. 5.1): sets the upper bound 1 + beta of w_ef and the waveform. '
                    'Below 1.5 the coupled network rarely oscillates (measured). Thesis 3.'),
    SearchParameter('w_extensor_flexor_fraction', 0.02, 0.6, False,
                    "w_ef placed between Matsuoka's (2011) bounds: w_ef = lo + f (hi - lo), "
                    "lo = 1 + tau/tau' (eq. 4.21), hi = 1 + beta, so every sample's "
                    'extensor/flexor pair can oscillate. Above 0.6 the extra inhibition of the '
                    'hip/knee and left/right coupling makes the network settle (measured: 4 % '
                    'oscillate in the top quarter of 0.05-0.95). Thesis w_ef = 2 (lo = 2.5).'),
    SearchParameter('w_hip_knee', 0.0, 2.5, False,
                    'w_hk = w_kh (eq. 5.1): hip-knee phase locking within a leg. Thesis 1.'),
    SearchParameter('w_left_right', 0.25, 4.0, False,
                    'w_rl = w_lr (eq. 5.1): left/right antiphase; > 0 needed to alternate. '
                    'A first study (0.25-3) ran to its top. Thesis 2.'),
    # --- pattern shape: output mapping (beyond the thesis, which reads y_e - y_f as rad).
    SearchParameter('hip_amplitude_rad', 0.1, 0.5, False,
                    'half-range of the isolated CPG\'s hip target: sets output_gain_hip. ~0.2-0.4 '
                    'rad is typical for this robot; the hip limit is 30 deg (0.52 rad).'),
    SearchParameter('knee_amplitude_rad', -0.4, 0.4, False,
                    'half-range of the knee target, sets output_gain_knee; the sign picks the '
                    'knee phase: > 0 flexes the knee while the thigh swings forward (antiphase '
                    'with the hip target through w_hk), < 0 while it is behind.'),
    SearchParameter('output_offset_hip', -0.25, 0.15, False,
                    'hip target bias [rad]: < 0 carries the legs ahead of the trunk. Also '
                    'theta_h0 of eq. 5.8.'),
    SearchParameter('output_offset_knee', 0.0, 0.6, False,
                    'knee flexion bias [rad]: the knee range is 0..50 deg (0..0.87 rad), so a '
                    'symmetric rhythm needs a bias to flex at all. Also theta_k0 of eq. 5.9.'),
    # --- entrainment: sensory feedback, eq. 5.8-5.9 (stance only), thesis sign (> 0 inhibits
    # the extensor when the joint is past its standing angle). Relative to u0 = 1.
    SearchParameter('feedback_hip_position_gain', 0.0, 4.0, False,
                    'K_hp (eq. 5.8). With u0 = 1 the thesis\' 0.2 at u0 = 5 is 0.04; 2 lets a '
                    '0.3 rad hip angle cancel 60 % of the tonic drive; a first study (0-2) ran '
                    'to its top. Thesis 0.2.'),
    SearchParameter('feedback_hip_velocity_gain', 0.0, 0.3, False,
                    'K_hd [s] (eq. 5.8): hip rates are ~2 rad/s, so 0.3 is as strong as the top '
                    'of K_hp. Thesis 0.2.'),
    SearchParameter('feedback_knee_position_gain', 0.0, 2.0, False, 'K_kp (eq. 5.9). Thesis 0.5.'),
    SearchParameter('feedback_knee_velocity_gain', 0.0, 0.3, False,
                    'K_kd [s] (eq. 5.9). Thesis 0.5.'),
    # --- local controllers, eq. 5.4-5.5, 5.10, 5.13-5.14 (Table 5.3). Each joint PD is
    # searched as the natural frequency and damping ratio it gives the joint's own inertia
    # I (a swing leg's, biped_sim's joint_inertias at the home pose): kp = I w^2,
    # kd = 2 zeta I w (pd_gains). A command delay d bounds w (the loop is unstable once w d
    # nears the PD's phase lead, about 1 rad); searched as kp and kd (v9), most points were
    # far under- or over-damped, and only gains near w 40-50 rad/s stood 5 ms of latency.
    *_pd_parameters('hip', 'hip pitch (eq. 5.4), I ~ 0.020 kg m^2', 'kp 300, kd 10'),
    *_pd_parameters('knee', 'knee (eq. 5.5), I ~ 0.0074 kg m^2', 'kp 20, kd 0.5'),
    *_pd_parameters('ankle', 'ankle pitch, joint line of eq. 5.10, I ~ 0.0010 kg m^2',
                    'kp 50, kd 1'),
    *_pd_parameters('hip_roll', 'hip roll (eq. 5.14), I ~ 0.020 kg m^2', 'kp 100, kd 1'),
    *_pd_parameters('ankle_roll', 'ankle roll (eq. 5.13), I ~ 0.0010 kg m^2', 'kp 200, kd 2'),
    SearchParameter('ankle_trunk_kp', 0.0, 60.0, False,
                    'k_p2 [N m/rad] (eq. 5.10) trunk-pitch term; gravity\'s toppling '
                    'stiffness is ~5.5 N m/rad, the 5 N m ankle saturation caps it. Thesis 25.'),
    SearchParameter('ankle_trunk_kd', 0.0, 5.0, False, 'k_d2 [N m s/rad]. Thesis 1.'),
    SearchParameter('ground_pitch_adaptation', 0.0, 1.0, False,
                    'per-step gain of the ground-pitch estimate that tilts the ankle targets '
                    'to the slope (posture_controller.controller.GroundPitchEstimate); 0 is '
                    'the thesis\' level sole (eq. 5.11). Added in search space v4.'),
    SearchParameter('slope_lean_gain', 0.0, 1.5, False,
                    'trunk lean into the slope per rad of the ground-pitch estimate; 0 is the '
                    'thesis\' upright trunk. A v4 study stalled at the foot of the 10 deg '
                    'upslope with the trunk upright. Added in search space v5.'),
    SearchParameter('uphill_hip_flexion_gain', 0.0, 2.0, False,
                    'hip target shift towards flexion per rad of upslope in the ground-pitch '
                    'estimate (posture_controller.laws.uphill_flexion_targets); 0 is the '
                    'thesis. Every v4/v5 trial stepped in place at the foot of the 10 deg '
                    'upslope; by hand, 1 rad/rad (with the knee gain 1) climbed it at 0.09 m/s. '
                    'Added in search space v6.'),
    SearchParameter('uphill_knee_flexion_gain', 0.0, 3.0, False,
                    'knee target shift towards flexion per rad of upslope (see the hip gain); '
                    '0 is the thesis. Added in search space v6.'),
    SearchParameter('heading_gain', 0.0, 0.5, False,
                    'hip target offsets per rad of heading error (posture_controller.laws'
                    '.heading_hip_offsets); 0 lets the heading drift, as in the thesis. A v6 '
                    'best climbed +10 deg for 20 s, then turned +60 deg by 30 s and stalled '
                    'across the slope. Added in search space v7.'),
)
"""The searched numbers. Fixed instead (FIXED_CPG): tonic_input u0 = 1, because the Matsuoka
network is scale-invariant (u0 -> c u0 scales every state, so amplitude ~ u0 and frequency does
not depend on it, Matsuoka 2011): with the output gains and the feedback gains searched
relative to u0, a searched u0 would only add a redundant direction."""

SEARCH_SPACE_BY_NAME = {p.name: p for p in SEARCH_SPACE}

FIXED_CPG: dict[str, Any] = {'model': 'matsuoka', 'adaptation_source': 'output',
                             'tonic_input': 1.0, 'w_knee_left_right': 0.0}
"""CPG values every trial uses: the standard Matsuoka neuron (eq. 4.4; eq. 5.2's u-driven
adaptation is not bounded), u0 = 1 (see SEARCH_SPACE), the thesis' network (no knee coupling)."""

_CPG_DIRECT = ('adaptation_gain', 'w_hip_knee', 'w_left_right', 'output_offset_hip',
               'output_offset_knee', 'feedback_hip_position_gain', 'feedback_hip_velocity_gain',
               'feedback_knee_position_gain', 'feedback_knee_velocity_gain')
_CONTROLLER_DIRECT = ('ankle_trunk_kp', 'ankle_trunk_kd', 'ground_pitch_adaptation',
                      'slope_lean_gain', 'uphill_hip_flexion_gain', 'uphill_knee_flexion_gain',
                      'heading_gain')
PD_JOINTS = {'hip': 'l_hip_pitch', 'knee': 'l_knee', 'ankle': 'l_ankle_pitch',
             'hip_roll': 'l_hip_roll', 'ankle_roll': 'l_ankle_roll'}
"""The controller's joint PDs ({prefix}_kp, {prefix}_kd, N m/rad and N m s/rad) and the joint
whose inertia scales each (both legs are alike)."""
_PD_SEARCHED = tuple(f'{prefix}_{kind}' for prefix in PD_JOINTS
                     for kind in ('bandwidth', 'damping_ratio'))
_PD_GAINS = tuple(f'{prefix}_{kind}' for prefix in PD_JOINTS for kind in ('kp', 'kd'))


@functools.cache
def pd_inertias() -> dict[str, float]:
    """The inertia [kg m^2] each PD's joint turns at the home pose with the foot in the air
    (biped_sim.simulator.BipedSim.joint_inertias), by PD prefix."""
    sim = BipedSim()
    sim.reset()
    inertia = sim.joint_inertias()
    return {prefix: float(inertia[JOINT_NAMES.index(joint)])
            for prefix, joint in PD_JOINTS.items()}


def pd_gains(values: Mapping[str, float]) -> dict[str, float]:
    """The PD gains of the search point's bandwidths w and damping ratios zeta:
    kp = I w^2, kd = 2 zeta I w (I from pd_inertias); PDs the point lacks are left out."""
    gains = {}
    for prefix, inertia in pd_inertias().items():
        if f'{prefix}_bandwidth' in values:
            w = float(values[f'{prefix}_bandwidth'])
            gains[f'{prefix}_kp'] = inertia * w * w
            gains[f'{prefix}_kd'] = 2.0 * float(values[f'{prefix}_damping_ratio']) * inertia * w
    return gains


def pd_point(gains: Mapping[str, float]) -> dict[str, float]:
    """The inverse of pd_gains: w = sqrt(kp / I), zeta = kd / (2 sqrt(kp I)), for the PDs
    whose kp (> 0) and kd `gains` has."""
    point = {}
    for prefix, inertia in pd_inertias().items():
        kp, kd = gains.get(f'{prefix}_kp'), gains.get(f'{prefix}_kd')
        if kp is not None and kd is not None and float(kp) > 0:
            point[f'{prefix}_bandwidth'] = math.sqrt(float(kp) / inertia)
            point[f'{prefix}_damping_ratio'] = float(kd) / (2.0 * math.sqrt(float(kp) * inertia))
    return point


def controller_from_search_point(values: Mapping[str, float]) -> dict[str, float]:
    """The posture_controller_node parameters of a search point: the directly searched ones
    and the PD gains (pd_gains). A trial of an older search space that searched kp and kd
    directly gives them as they are; a key the point lacks keeps the base preset's value."""
    controller = {name: float(values[name]) for name in _CONTROLLER_DIRECT + _PD_GAINS
                  if name in values}
    controller.update(pd_gains(values))
    return controller

PROBE_TAU_S = 0.05
"""tau of the probe run that measures the network shape's frequency and amplitudes."""
PROBE_DURATION_S = 12.0
PROBE_DT_S = 0.002
MIN_TAU_S = 0.01
"""Shortest tau accepted (the CPG integrates in steps of up to 2 ms)."""
MAX_OUTPUT_GAIN = 10.0
"""Largest |output gain| (PARAMETER_SPECS range); a shape whose knee barely moves needs more."""
MIN_PROBE_AMPLITUDE = 0.02
"""Smallest half-range (with u0 = 1) of a probe's hip output that counts as an oscillation."""


class NotOscillating(ValueError):
    """A search point's CPG network does not oscillate (or needs values out of range)."""


def extensor_flexor_bounds(tau: float, tau_adaptation: float,
                           adaptation_gain: float) -> tuple[float, float]:
    """(lo, hi) of w_ef for a two-neuron oscillation: 1 + tau/tau' < w_ef < 1 + beta.

    Eq. 4.21 and Matsuoka (2011); empty (lo >= hi) when beta <= tau/tau'.
    """
    return 1.0 + tau / tau_adaptation, 1.0 + adaptation_gain


def probe_network(cpg_values: Mapping[str, Any], duration_s: float = PROBE_DURATION_S,
                  dt: float = PROBE_DT_S) -> dict[str, float]:
    """Run a CPG alone (no feedback) and measure its last half.

    Returns {'frequency_hz' (0.0 unless a sustained rhythm, cpg_generator.analysis
    .is_oscillating), 'hip_amplitude', 'knee_amplitude'} (half-ranges of the left hip and knee
    targets).
    """
    from cpg_generator.analysis import amplitude, frequency_hz, is_oscillating, run_isolated
    from cpg_generator.factory import create_cpg
    with warnings.catch_warnings():
        warnings.simplefilter('ignore', OscillationConditionWarning)
        cpg = create_cpg(dict(cpg_values))
    _, targets = run_isolated(cpg, duration_s, dt)
    hip = targets[len(targets) // 2:, 0]
    knee = targets[len(targets) // 2:, 1]
    frequency = 0.0
    if is_oscillating(hip, dt, MIN_PROBE_AMPLITUDE * abs(cpg_values.get('output_gain_hip', 1.0))):
        frequency = frequency_hz(hip, dt)
    return {'frequency_hz': frequency, 'hip_amplitude': amplitude(hip),
            'knee_amplitude': amplitude(knee)}


def _probe_shape(values: Mapping[str, float]) -> tuple[dict[str, Any], float, dict]:
    """(the CPG values the shape fixes, tau'/tau, the probe's measurements) of the network
    shape in `values` (the direct CPG keys, adaptation_time_ratio, w_extensor_flexor_fraction),
    run alone at tau = PROBE_TAU_S with unit output gains and no feedback. Raises
    NotOscillating when it does not oscillate."""
    cpg = dict(FIXED_CPG)
    for name in _CPG_DIRECT:
        cpg[name] = float(values[name])
    ratio = float(values['adaptation_time_ratio'])
    lo, hi = extensor_flexor_bounds(1.0, ratio, float(values['adaptation_gain']))
    cpg['w_extensor_flexor'] = lo + float(values['w_extensor_flexor_fraction']) * (hi - lo)
    probe_values = dict(cpg, tau_membrane=PROBE_TAU_S, tau_adaptation=ratio * PROBE_TAU_S,
                        output_gain_hip=1.0, output_gain_knee=1.0, output_offset_hip=0.0,
                        output_offset_knee=0.0)
    for name in _CPG_DIRECT:
        if name.startswith('feedback_'):
            probe_values[name] = 0.0
    probe = probe_network(probe_values)
    if probe['frequency_hz'] <= 0.0:
        raise NotOscillating('the isolated network settles (no sustained rhythm)')
    return cpg, ratio, probe


def cpg_from_search_point(values: Mapping[str, float]) -> tuple[dict[str, Any], dict]:
    """The cpg_node parameters of a search point, and the probe's measurements.

    The network shape (tau'/tau, beta, w_ef fraction, w_hk, w_lr) is run once at tau =
    PROBE_TAU_S with unit output gains; from its frequency f_p and hip/knee half-ranges A_h,
    A_k: tau = PROBE_TAU_S f_p / cpg_frequency_hz, tau' = ratio tau (same shape, so the same
    w_ef), output_gain_hip = hip_amplitude_rad / A_h, output_gain_knee = knee_amplitude_rad /
    A_k. The feedback reference posture theta_h0, theta_k0 (eq. 5.8-5.9) is the pattern's
    centre (the output offsets), so the feedback acts about the gait's mean posture.
    Raises NotOscillating when the shape does not oscillate or the scaling leaves the
    parameter ranges.
    """
    missing = [p.name for p in SEARCH_SPACE if p.name not in values
               and p.name not in _CONTROLLER_DIRECT + _PD_SEARCHED]
    if missing:
        raise ValueError(f'search point lacks {missing}')
    cpg, ratio, probe = _probe_shape(values)
    tau = PROBE_TAU_S * probe['frequency_hz'] / float(values['cpg_frequency_hz'])
    if tau < MIN_TAU_S:
        raise NotOscillating(f'tau_membrane={tau:.4f} s below {MIN_TAU_S} s')
    cpg['tau_membrane'] = tau
    cpg['tau_adaptation'] = ratio * tau
    gains = {}
    for joint, amplitude_key in (('hip', 'hip_amplitude'), ('knee', 'knee_amplitude')):
        gain = float(values[f'{joint}_amplitude_rad']) / max(probe[amplitude_key], 1e-9)
        if abs(gain) > MAX_OUTPUT_GAIN:
            raise NotOscillating(f'output_gain_{joint}={gain:.2f} beyond +-{MAX_OUTPUT_GAIN} '
                                 f'(the {joint} output barely moves)')
        gains[f'output_gain_{joint}'] = gain
    cpg.update(gains)
    cpg['standing_hip_angle'] = cpg['output_offset_hip']
    cpg['standing_knee_angle'] = cpg['output_offset_knee']
    return cpg, probe


def search_point_from_preset(preset: Mapping[str, Mapping[str, Any]]) -> dict[str, float]:
    """The point of SEARCH_SPACE that cpg_from_search_point maps to `preset`'s CPG and
    controller (the inverse of preset_overrides), for a warm start from a preset file.

    The probe is run on the preset's network shape as cpg_from_search_point runs it, so the
    point maps back to the same tau, tau' and output gains. Values are clipped into the
    ranges. Raises NotOscillating when the preset's network does not oscillate.
    """
    cpg, controller = preset.get(CPG, {}), preset.get(CONTROLLER, {})
    ratio = float(cpg['tau_adaptation']) / float(cpg['tau_membrane'])
    lo, hi = extensor_flexor_bounds(1.0, ratio, float(cpg['adaptation_gain']))
    point = {name: float(cpg[name]) for name in _CPG_DIRECT}
    point['adaptation_time_ratio'] = ratio
    point['w_extensor_flexor_fraction'] = (float(cpg['w_extensor_flexor']) - lo) / (hi - lo)
    _, _, probe = _probe_shape(point)
    point['cpg_frequency_hz'] = PROBE_TAU_S * probe['frequency_hz'] / float(cpg['tau_membrane'])
    point['hip_amplitude_rad'] = float(cpg['output_gain_hip']) * probe['hip_amplitude']
    point['knee_amplitude_rad'] = float(cpg['output_gain_knee']) * probe['knee_amplitude']
    for name in _CONTROLLER_DIRECT:
        if name in controller:
            point[name] = float(controller[name])
    point.update(pd_point(controller))
    return {p.name: min(max(point[p.name], p.low), p.high) for p in SEARCH_SPACE
            if p.name in point}


def preset_overrides(values: Mapping[str, float]) -> dict[str, dict[str, Any]]:
    """Node parameters {node: {name: value}} of one point of SEARCH_SPACE (trial params).

    See cpg_from_search_point for the CPG, controller_from_search_point for the controller.
    Raises NotOscillating for a point whose CPG cannot oscillate.
    """
    cpg, _ = cpg_from_search_point(values)
    return {CPG: cpg, CONTROLLER: controller_from_search_point(values)}


def apply_overrides(base: Mapping[str, Mapping[str, Any]],
                    overrides: Mapping[str, Mapping[str, Any]]) -> dict[str, dict[str, Any]]:
    """A deep copy of preset `base` with the `overrides` sections' keys replaced."""
    preset = {node: dict(section) for node, section in copy.deepcopy(dict(base)).items()}
    for node, section in overrides.items():
        preset.setdefault(node, {}).update(section)
    return preset


# --------------------------------------------------------------------------------- rollouts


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


SCENARIOS: dict[str, Scenario] = {s.name: s for s in (
    Scenario('level', TerrainSpec()),
    Scenario('slope_down_up', TerrainSpec('slope_down_up', slope_deg=10.0, transition_m=0.6)),
    Scenario('slope_down_up_long', TerrainSpec('slope_down_up', slope_deg=10.0,
                                                transition_m=1.5)),
    Scenario('slope_down_up_40s', TerrainSpec('slope_down_up', slope_deg=10.0,
                                               transition_m=1.0), duration_s=40.0),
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
    # The realtime graph (realtime_graph): EventsExecutor-like latency at 5, 3 and 2 ms, and
    # SingleThreadedExecutor-like latency at 5 and 3 ms (_slow).
    realtime_graph('level_realtime_5ms', 0.005, 0.001, 0.0025),
    realtime_graph('level_realtime_5ms_slow', 0.005, 0.002, 0.0025),
    realtime_graph('level_realtime_3ms', 0.003, 0.0012, 0.002),
    realtime_graph('level_realtime_2ms', 0.002, 0.001, 0.002),
    realtime_graph('level_realtime_3ms_slow', 0.003, 0.001, 0.0025),
    # Two corners of the robot table (docs/robot_timing.md) taken alone.
    Scenario('level_latency5', TerrainSpec(),
             timing=LoopTiming(latency_s=0.005, jitter_s=0.001)),
    Scenario('level_stiff8', TerrainSpec(),
             model=ModelError(ground_stiffness=8 * _THESIS_STIFFNESS)),
    *(random_world(k) for k in range(RANDOM_WORLDS)),
)}
"""Rollouts the objective can use (--scenarios). slope_down_up uses a 0.6 m downhill part so a
short rollout reaches the uphill, slope_down_up_long 1.5 m (a rollout of 30 s reaches the V
at another phase of the gait, with more speed), slope_down_up_40s 1 m for 40 s whatever the
search's duration (a slow downhill walker reaches the V after 20-25 s);
bench/walking_envelope.py checks 1 and 2 m.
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
             (SPEED_WEIGHT, STEADY_WEIGHT); on a V, + slope_rhythm_term.    in [0, 6.5]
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
    return score + slope_rhythm_term(result)


SLOPE_RHYTHM_WEIGHT = 2.0
"""Range of slope_rhythm_term, from a CPG clearly faster on the upslope to one clearly slower:
as much as a steady stride is worth (STEADY_WEIGHT), since it is one of the thesis' results."""
SLOPE_RHYTHM_SHIFT = 0.05
"""The relative shift |f_down - f_up| / f_down at which slope_rhythm_term saturates."""


def slope_rhythm_term(result: Mapping[str, Any]) -> float:
    """Thesis Fig. 5.18 as a score: on a slope_down_up terrain (a result with segments) the
    CPG slows on the upslope. SLOPE_RHYTHM_WEIGHT (1 + clip((f_down - f_up) / (s f_down), -1,
    1)) / 2, s = SLOPE_RHYTHM_SHIFT: a 5 % slowdown earns the whole weight, a 5 % speed-up
    nothing, the same rhythm on both slopes half the weight. A run that measures no upslope
    rhythm (it stops short of the upslope or stands on it) earns nothing: stopping before the
    V must not pay. 0 on terrains without segments. Never negative, so a walk still scores
    above any fall.
    """
    if not result.get('segments'):
        return 0.0
    frequency = {s['name']: s['cpg_frequency_hz'] for s in result['segments']}
    down, up = frequency.get('down'), frequency.get('up')
    if not down or not up:
        return 0.0
    shift = min(max((down - up) / (SLOPE_RHYTHM_SHIFT * down), -1.0), 1.0)
    return SLOPE_RHYTHM_WEIGHT * 0.5 * (1.0 + shift)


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
            'skipped': False}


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
        with warnings.catch_warnings():
            warnings.simplefilter('ignore', OscillationConditionWarning)
            loop = ClosedLoop(preset, scenario.terrain, timing=scenario.timing,
                              model=scenario.model)
        result = loop.run(duration, push=scenario.push)
        score = rollout_score(result, duration)
        scores.append(score)
        rollouts[scenario.name] = _rollout_figures(result, score)
        if gate and scenario.name == GATE_SCENARIO and score < 0.0:   # fell or did not walk
            gate_score = FALL_SCORE
    return {'score': trial_score(scores), 'rollouts': rollouts}


# ---------------------------------------------------------------------------------- optuna


def suggest(trial, fixed: Mapping[str, float] | None = None) -> dict[str, float]:
    """Sample one point of SEARCH_SPACE from an optuna trial; the names in `fixed` keep their
    value there (a one-value range, so the trial's params hold the whole point)."""
    fixed = fixed or {}
    return {p.name: (trial.suggest_float(p.name, fixed[p.name], fixed[p.name])
                     if p.name in fixed else
                     trial.suggest_float(p.name, p.low, p.high, log=p.log))
            for p in SEARCH_SPACE}


class Objective:
    """Picklable optuna objective: base preset + a search point, scored by evaluate_preset."""

    def __init__(self, base: Mapping[str, Mapping[str, Any]], scenario_names: Sequence[str],
                 duration_s: float, fixed: Mapping[str, float] | None = None):
        self.base = base
        self.fixed = dict(fixed or {})
        self.scenarios = [SCENARIOS[name].with_duration(duration_s) for name in scenario_names]
        self.duration_s = duration_s

    def __call__(self, trial) -> float:
        values = suggest(trial, self.fixed)
        try:
            cpg, probe = cpg_from_search_point(values)
        except NotOscillating as exc:
            trial.set_user_attr('not_oscillating', str(exc))
            return NOT_OSCILLATING_SCORE
        trial.set_user_attr('probe', probe)
        preset = apply_overrides(self.base, {CPG: cpg,
                                             CONTROLLER: controller_from_search_point(values)})
        result = evaluate_preset(preset, self.scenarios, self.duration_s)
        trial.set_user_attr('rollouts', result['rollouts'])
        return result['score']


def make_storage(url: str):
    """An optuna RDBStorage for `url`; SQLite gets WAL journaling, a long lock timeout and its
    directory made."""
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
5.1.)"""


def cmaes_start(point: Mapping[str, float], fixed: Mapping[str, float]) -> dict[str, float]:
    """CMA-ES's first mean: `point`'s searched values (the names not in `fixed`), each name
    the point lacks at the middle of its range (geometric for log ranges)."""
    def middle(p: SearchParameter) -> float:
        return math.sqrt(p.low * p.high) if p.log else 0.5 * (p.low + p.high)
    return {p.name: float(point.get(p.name, middle(p))) for p in SEARCH_SPACE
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


def run_worker(job: WorkerJob) -> int:
    """One worker: optimize `job.trials` trials (or until the timeout) on the shared study."""
    import optuna
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    warnings.simplefilter('ignore', OscillationConditionWarning)
    study = optuna.load_study(study_name=job.study, storage=make_storage(job.storage),
                              sampler=make_sampler(job.sampler, job.seed * 1000 + job.index,
                                                   job.startup_trials, job.x0))
    timeout = None
    if job.timeout_s is not None:
        timeout = max(job.timeout_s - (time.time() - job.started), 0.0)
        if timeout <= 0.0:
            return 0
    if job.trials <= 0:
        return 0
    study.optimize(Objective(job.base, job.scenarios, job.duration_s, job.fixed),
                   n_trials=job.trials,
                   timeout=timeout, callbacks=[_progress_callback(job)])
    return 0


def warm_start_points(storage, study_name: str, count: int) -> list[dict[str, float]]:
    """The `count` best complete trials of another study as points of SEARCH_SPACE.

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
                       for p in SEARCH_SPACE if p.name in params})
    return points


class _StopSignals:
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


# ------------------------------------------------------------------------------ preset file


def _yaml_scalar(value: Any) -> str:
    """A YAML scalar that PyYAML and the ROS params parser read back as the same value."""
    if isinstance(value, bool):
        return 'true' if value else 'false'
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ValueError(f'cannot write non-finite value {value}')
        text = repr(value)
        if 'e' in text and '.' not in text.split('e')[0]:
            mantissa, exponent = text.split('e')
            text = f'{mantissa}.0e{exponent}'  # YAML 1.1 floats need a dot
        return text
    if isinstance(value, int):
        return str(value)
    if isinstance(value, str):
        return yaml.safe_dump(value, default_style=None).strip().removesuffix('...').strip()
    if isinstance(value, (list, tuple)):
        return '[' + ', '.join(_yaml_scalar(v) for v in value) + ']'
    raise ValueError(f'cannot write {value!r} ({type(value).__name__}) to a preset')


def _origin_comment(node: str, name: str, base_values: Mapping[str, Any],
                    overrides: Mapping[str, Mapping[str, Any]]) -> str:
    searched = name in overrides.get(node, {})
    base_text = f"base {_yaml_scalar(base_values[name])}" if name in base_values else 'not in base'
    if not searched:
        return f'# {base_text}'
    if name in SEARCH_SPACE_BY_NAME:
        spec = SEARCH_SPACE_BY_NAME[name]
        return f'# searched [{spec.low:g}, {spec.high:g}]; {base_text}'
    if name in FIXED_CPG and node == CPG:
        return f'# fixed by gait_search; {base_text}'
    derived = {'tau_membrane': 'from cpg_frequency_hz (probe)',
               'tau_adaptation': 'adaptation_time_ratio * tau_membrane',
               'output_gain_hip': 'from hip_amplitude_rad (probe)',
               'output_gain_knee': 'from knee_amplitude_rad (probe)',
               'w_extensor_flexor': "w_extensor_flexor_fraction between 1 + tau/tau' and "
                                    '1 + beta',
               'standing_hip_angle': '= output_offset_hip',
               'standing_knee_angle': '= output_offset_knee',
               **{f'{prefix}_kp': f'I w^2, w = {prefix}_bandwidth (pd_gains)'
                  for prefix in PD_JOINTS},
               **{f'{prefix}_kd': f'2 zeta I w, zeta = {prefix}_damping_ratio'
                  for prefix in PD_JOINTS}}
    return f'# derived: {derived.get(name, "searched")}; {base_text}'


def preset_text(base: Mapping[str, Mapping[str, Any]], values: Mapping[str, float],
                header: Sequence[str]) -> str:
    """The preset file: `base` with the overrides of `values`, commented, as YAML text."""
    overrides = preset_overrides(values)
    preset = apply_overrides(base, overrides)
    lines = []
    for line in header:
        indent = ' ' * (len(line) - len(line.lstrip(' ')))
        wrapped = textwrap.wrap(line, 96, subsequent_indent=indent + '    ',
                                break_long_words=False, break_on_hyphens=False) or ['']
        lines += [f'# {part}'.rstrip() for part in wrapped]
    lines.append('')
    for node, section in preset.items():
        lines += [f'{node}:', '  ros__parameters:']
        base_values = base.get(node, {})
        for name, value in section.items():
            entry = f'    {name}: {_yaml_scalar(value)}'
            lines.append(f'{entry:<44} {_origin_comment(node, name, base_values, overrides)}')
        lines.append('')
    text = '\n'.join(lines)
    reread = {node: section['ros__parameters'] for node, section in yaml.safe_load(text).items()}
    if reread != preset:
        raise AssertionError('preset YAML does not read back as written')  # a writer bug
    return text


def write_preset(path: str | Path, base: Mapping[str, Mapping[str, Any]],
                 values: Mapping[str, float], header: Sequence[str]) -> Path:
    """Write the preset file (see preset_text); creates the directory."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(preset_text(base, values, header), encoding='utf-8')
    return path


def _describe_rollouts(rollouts: Mapping[str, Mapping[str, Any]]) -> list[str]:
    lines = []
    for name, r in rollouts.items():
        if r.get('skipped'):
            lines.append(f'  {name:<14} not run (no walk on level ground): scored as a fall')
            continue
        cv = 'n/a' if r['stride_cv'] is None else f"{r['stride_cv']:.3f}"
        fell = f"FELL at {r['fall_time_s']:.2f} s" if r['fell'] else 'no fall'
        lines.append(f"  {name:<14} {fell:<15} {r['distance_m']:+.2f} m {r['mean_speed_mps']:+.3f}"
                     f" m/s cv {cv:<5} CPG {r['cpg_frequency_hz']:.2f} Hz score "
                     f"{r['score']:+.2f}")
    return lines


# ------------------------------------------------------------------------------------- CLI


def build_parser() -> argparse.ArgumentParser:
    """The gait_search command line."""
    parser = argparse.ArgumentParser(prog='gait_search', description=__doc__.split('\n')[0])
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
    parser.add_argument('--base', default=None,
                        help=f'preset whose other values the result keeps (new study: '
                        f'{DEFAULT_BASE}; resumed: the study\'s)')
    parser.add_argument('--scenarios', default=None,
                        help=f'rollouts of the objective, from: {", ".join(SCENARIOS)} '
                        f'(new study: {",".join(DEFAULT_SCENARIOS)}; resumed: the study\'s)')
    parser.add_argument('--duration', type=float, default=None,
                        help=f'sim time of each rollout [s] (new study: '
                        f'{DEFAULT_DURATION_S:g}; resumed: the study\'s)')
    parser.add_argument('--sampler', choices=('tpe', 'random', 'cmaes'), default='tpe',
                        help="optuna sampler (tpe; 'cmaes' starts at the warm-start point: "
                             'a local search around a walking gait)')
    parser.add_argument('--startup-trials', type=int, default=40,
                        help='random trials per worker before TPE models the results (40)')
    parser.add_argument('--warm-start', default=None, metavar='STUDY',
                        help='a new study first tries the best --warm-start-trials points of '
                        'this other study (same storage), clipped into the current ranges')
    parser.add_argument('--warm-start-trials', type=int, default=5)
    parser.add_argument('--warm-start-preset', default=None, metavar='PRESET',
                        help='a new study first tries the search point of this preset (name '
                        'or file; search_point_from_preset), e.g. the current default')
    parser.add_argument('--search-only', default=None, metavar='NAME,NAME,...',
                        help='search only these parameters of SEARCH_SPACE; a new study holds '
                        'the others at the point of --warm-start-preset (e.g. new gains for '
                        "the default's rhythm)")
    parser.add_argument('--out', default=None, help='write the best trial as this preset')
    parser.add_argument('--trial', type=int, default=None, metavar='N',
                        help='with --out: write trial N instead of the best (e.g. one chosen on '
                        'held-out runs such as bench/walking_envelope.py)')
    parser.add_argument('--note', default=None,
                        help='with --out: a line for the preset header (e.g. why this trial)')
    parser.add_argument('--quiet', action='store_true', help='no per-trial progress lines')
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
    if args.startup_trials < 0:
        parser.error(f'--startup-trials={args.startup_trials} must be >= 0')
    if args.trial is not None and (args.out is None or args.trials != 0):
        parser.error('--trial N writes a chosen trial: use it with --out and --trials 0')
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
    asked = {'search_space_version': SEARCH_SPACE_VERSION, 'base': args.base,
             'scenarios': scenarios, 'duration_s': args.duration,
             'search_only': (None if args.search_only is None
                             else sorted(args.search_only.split(',')))}
    defaults = {'base': DEFAULT_BASE, 'scenarios': list(DEFAULT_SCENARIOS),
                'duration_s': DEFAULT_DURATION_S, 'search_only': None}
    settings, conflicts = {}, []
    for key, value in asked.items():
        if value is None:
            value = stored.get(key, defaults.get(key))
        elif key in stored and stored[key] != value:
            conflicts.append(f'{key}: study has {stored[key]!r}, asked {value!r}')
        settings[key] = value
    return settings, conflicts


def main(argv=None) -> int:
    """Entry point of the gait_search CLI."""
    parser = build_parser()
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    scenarios = _check_args(parser, args)
    import optuna
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    try:
        make_sampler(args.sampler, args.seed, args.startup_trials)
        storage = make_storage(args.storage)
    except ValueError as exc:
        print(f'gait_search: error: {exc}', file=sys.stderr)
        return 2
    study = optuna.create_study(storage=storage, study_name=args.study, direction='maximize',
                                load_if_exists=True)
    settings, conflicts = _settle_settings(args, scenarios, study.user_attrs)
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
    try:
        base = load_preset(args.base)
    except (ValueError, FileNotFoundError) as exc:
        print(f'gait_search: error: {exc}', file=sys.stderr)
        return 2
    if base.get(CPG, {}).get('model', 'matsuoka') != 'matsuoka':
        print(f'gait_search: error: --base {args.base}: the search is over the Matsuoka CPG',
              file=sys.stderr)
        return 2
    fixed = dict(study.user_attrs.get('fixed', {}))
    if settings['search_only'] and not fixed:
        unknown = sorted(set(settings['search_only']) - set(SEARCH_SPACE_BY_NAME))
        if unknown or not args.warm_start_preset or len(study.trials):
            print('gait_search: error: --search-only needs a new study, names of the search '
                  f'space (unknown: {unknown}) and --warm-start-preset for the others',
                  file=sys.stderr)
            return 2
        try:
            point = search_point_from_preset(load_preset(args.warm_start_preset))
        except (ValueError, KeyError, FileNotFoundError) as exc:
            print(f'gait_search: error: --warm-start-preset {args.warm_start_preset}: {exc}',
                  file=sys.stderr)
            return 2
        fixed = {name: value for name, value in point.items()
                 if name not in settings['search_only']}
        study.set_user_attr('fixed', fixed)
    for key, value in settings.items():
        study.set_user_attr(key, value)
    done_before = len(study.trials)
    queued: list[dict[str, float]] = []   # warm-start points, best first
    if args.warm_start and done_before == 0 and args.trials > 0:
        try:
            points = warm_start_points(storage, args.warm_start, args.warm_start_trials)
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
            point = search_point_from_preset(load_preset(args.warm_start_preset))
            study.enqueue_trial({**point, **fixed})
            queued.insert(0, point)
        except (ValueError, KeyError) as exc:
            print(f'gait_search: error: --warm-start-preset {args.warm_start_preset}: {exc}',
                  file=sys.stderr)
            return 2
        print(f'gait_search: warm start: the point of preset {args.warm_start_preset!r} queued',
              file=sys.stderr)
    started = time.time()
    interrupted = False
    if args.trials > 0:
        print(f'gait_search: study {args.study!r} in {args.storage}: {done_before} trials so far;'
              f' running {args.trials} more on {args.jobs} worker(s), sampler {args.sampler}, '
              f'seed {args.seed}, rollouts {", ".join(scenarios)} of {args.duration:g} s',
              file=sys.stderr, flush=True)
        jobs = [WorkerJob(k, args.storage, args.study, args.sampler, args.seed,
                          args.startup_trials, n, args.timeout, base, tuple(scenarios),
                          args.duration, started, args.quiet, fixed,
                          cmaes_start(queued[0], fixed) if queued else None)
                for k, n in enumerate(split_trials(args.trials, args.jobs)) if n > 0]
        stop = _StopSignals()
        try:
            if len(jobs) == 1:
                run_worker(jobs[0])
            else:
                with multiprocessing.get_context('spawn').Pool(len(jobs)) as pool:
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
    new_trials = len(study.trials) - done_before
    if new_trials > 0:
        record_run(study, {'command': command, 'seed': args.seed, 'jobs': args.jobs,
                           'sampler': args.sampler, 'trials': new_trials,
                           'wall_s': round(elapsed, 1), 'finished': _now(),
                           'warm_start': args.warm_start if done_before == 0 else None,
                           'warm_start_preset': (args.warm_start_preset if done_before == 0
                                                 else None),
                           **({'note': f'interrupted ({stop.name})'} if interrupted else {})})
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
    summary = [f'{which} {best.number}: score {best.value:+.4f}'] + _describe_rollouts(rollouts)
    print('\n'.join(summary))
    if args.out:
        name = Path(args.out).name
        header = [
            f'Preset found by gait_search (gait_tools.gait_search); written {_now()} by:',
            f'  {command}',
            'A ROS 2 params file for cpg_node and posture_controller_node (--ros-args '
            f'--params-file {name}) and gait_eval (--params {name}).',
            f'Base preset: {args.base}. Keys commented "searched", "derived" or "fixed" were set '
            "by the search, the others are the base's.",
            f'Objective: gait_tools.gait_search.trial_score (search space v'
            f'{settings["search_space_version"]}) of the rollout scores (rollout_score) over '
            f'{", ".join(scenarios)}, {args.duration:g} s each.',
            f'{which.capitalize()} {best.number} of study {args.study!r} ({len(complete)} '
            f'complete trials; the best scores {study.best_value:+.4f}), score '
            f'{best.value:+.4f}; its rollouts:',
        ] + _describe_rollouts(rollouts) + [
            f'Isolated CPG (no feedback): {best.params["cpg_frequency_hz"]:.3f} Hz, hip target '
            f'+-{best.params["hip_amplitude_rad"]:.3f} rad, knee +-'
            f'{abs(best.params["knee_amplitude_rad"]):.3f} rad (before the joint limits).',
            'How it was found (search runs, oldest first; warm starts seed a new study with the '
            "previous study's best points):",
        ] + _describe_runs(storage, args.study) + ([f'Note: {args.note}'] if args.note else [])
        write_preset(args.out, base, best.params, header)
        print(f'gait_search: wrote {args.out}', file=sys.stderr)
    return 0


def record_run(study, run: Mapping[str, Any]) -> None:
    """Append one search invocation to the study's 'runs' user attribute (provenance)."""
    study.set_user_attr('runs', list(study.user_attrs.get('runs', [])) + [dict(run)])


def _describe_runs(storage, study_name: str, depth: int = 0) -> list[str]:
    """The search runs behind a study, warm-start sources first (a list of text lines)."""
    import optuna
    try:
        study = optuna.load_study(study_name=study_name, storage=storage)
    except KeyError:
        return [f'  study {study_name!r}: not in this storage']
    runs = study.user_attrs.get('runs', [])
    lines = []
    for run in runs:
        if run.get('warm_start') and depth < 5:
            lines += _describe_runs(storage, run['warm_start'], depth + 1)
    settings = {k: study.user_attrs.get(k) for k in ('search_space_version', 'scenarios',
                                                     'duration_s')}
    lines.append(f"  study {study_name!r} (search space v{settings['search_space_version']}, "
                 f"rollouts {','.join(settings['scenarios'] or [])} of "
                 f"{settings['duration_s']} s):")
    for run in runs:
        lines.append(f"    {run['trials']} trials, {run['wall_s']:.0f} s wall, seed "
                     f"{run['seed']}, {run['jobs']} jobs, {run['sampler']}, finished "
                     f"{run['finished']}" + (f", warm start from {run['warm_start']!r}"
                                             if run.get('warm_start') else '')
                     + (f", warm start from preset {run['warm_start_preset']!r}"
                        if run.get('warm_start_preset') else ''))
        lines.append(f"      {run['command']}")
        if run.get('note'):
            lines.append(f"      note: {run['note']}")
    return lines


def _now() -> str:
    return datetime.datetime.now(datetime.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')


if __name__ == '__main__':
    sys.exit(main())
