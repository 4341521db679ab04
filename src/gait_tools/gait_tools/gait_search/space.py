"""The search space of gait_search: the searched numbers, their ranges and why, and how a
point of it becomes node parameters (the CPG through a probe of its rhythm, the controller's PD
gains from natural frequencies and damping ratios) and back (a warm start from a preset)."""
from __future__ import annotations

import copy
import dataclasses
import functools
import math
from collections.abc import Callable, Mapping
from typing import Any

from biped_sim.simulator import JOINT_NAMES, BipedSim
from cpg_generator.params import PARAMETER_SPECS
from cpg_generator.speed import (MAX_TABLE_SPEED_MPS, STAND_COLUMNS, TABLE_COLUMNS, TABLE_PREFIX,
                                 nominal_values, table_from_values)
from cpg_generator.rhythm import extensor_flexor_bounds, matsuoka_for_rhythm, rhythm_of
from posture_controller.parameters import SPECS_BY_NAME as CONTROLLER_SPECS


SEARCH_SPACE_VERSION = 15
"""Bumped when the searched numbers or the objective change (scores of two versions do not
compare). v8: rollouts under a real robot's timing and model error, the worse ones weighted
(trial_score), target speed 0.15 m/s. v9: the lateral PD gains searched too, and lower sagittal
gains allowed (with 5 ms of latency only low gains stand). v10: each joint PD searched as the
natural frequency and damping ratio it gives the joint's inertia (pd_gains). v11: steadiness
weighs as much as speed, and moving without counted steps is no walk (rollout_score). v12: on
the 10 deg V, a CPG slower on the upslope than on the downslope scores (thesis Fig. 5.18), a
faster one or one that never reaches the upslope does not (slope_rhythm_term). v13: the
low-pass on the fed-back joint velocities searched (feedback_velocity_time_constant). v14: on
the V, a climb slower than the descent scores too (thesis Fig. 5.17, slope_speed_term), and
uphill_hip_flexion_gain reaches 3 (the controller's own range). v15: the knees bend more on a
downslope too (downhill_knee_flexion_gain)."""

CPG = 'cpg_node'
CONTROLLER = 'posture_controller_node'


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
    SearchParameter('feedback_velocity_time_constant', 0.0, 0.04, False,
                    'T [s]: low-pass on the fed-back joint velocities (cpg_generator'
                    '.velocity_filter). 0 is the thesis; 0.04 s (a 4 Hz corner) still passes '
                    'the ~2 Hz rhythm. Without it the velocity feedback stiffens the joint PD '
                    'at every frequency and 5 ms of latency makes the knee ring at 25 Hz '
                    '(measured on the v11 default). Added in search space v13.'),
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
    SearchParameter('uphill_hip_flexion_gain', 0.0, 3.0, False,
                    'hip target shift towards flexion per rad of upslope in the ground-pitch '
                    'estimate (posture_controller.laws.slope_flexion_targets); 0 is the '
                    'thesis. Every v4/v5 trial stepped in place at the foot of the 10 deg '
                    'upslope; by hand, 1 rad/rad (with the knee gain 1) climbed it at 0.09 m/s. '
                    'Added in search space v6; up to 2 until v13. Measured by hand on a v14 '
                    'gait: above 2 the climb slows and the CPG with it, as in thesis Fig. '
                    '5.17-5.18 (at 2.5, 16 % and 8 % below the descent), below 1.9 both run '
                    'faster uphill.'),
    SearchParameter('uphill_knee_flexion_gain', 0.0, 3.0, False,
                    'knee target shift towards flexion per rad of upslope (see the hip gain); '
                    '0 is the thesis. Added in search space v6.'),
    SearchParameter('downhill_knee_flexion_gain', 0.0, 2.0, False,
                    'knee target shift towards flexion per rad of downslope in the ground-pitch '
                    'estimate; 0 is the thesis. With 0, every searched gait walked down the '
                    '10 deg slope at 0.04-0.05 m/s (a third of its level speed) and stepped in '
                    'place at its top in most noisy runs, so no climb could be slower than '
                    'the descent without nearly stalling. By hand on the v14 default: 1 '
                    'rad/rad descended at 0.08-0.10 m/s, 2 fell on the downslope. Added in '
                    'search space v15.'),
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
               'feedback_knee_position_gain', 'feedback_knee_velocity_gain',
               'feedback_velocity_time_constant')
_CONTROLLER_DIRECT = ('ankle_trunk_kp', 'ankle_trunk_kd', 'ground_pitch_adaptation',
                      'slope_lean_gain', 'uphill_hip_flexion_gain', 'uphill_knee_flexion_gain',
                      'downhill_knee_flexion_gain',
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


def _network(values: Mapping[str, float]) -> tuple[dict[str, Any], float]:
    """(the Matsuoka values a search point fixes before its rhythm: FIXED_CPG, the direct CPG
    keys and w_ef from its fraction, tau'/tau) of `values`."""
    cpg = dict(FIXED_CPG)
    for name in _CPG_DIRECT:
        cpg[name] = float(values[name])
    ratio = float(values['adaptation_time_ratio'])
    lo, hi = extensor_flexor_bounds(1.0, ratio, float(values['adaptation_gain']))
    cpg['w_extensor_flexor'] = lo + float(values['w_extensor_flexor_fraction']) * (hi - lo)
    return cpg, ratio


def cpg_from_search_point(values: Mapping[str, float]) -> tuple[dict[str, Any], dict]:
    """The cpg_node parameters of a search point, and the probe's measurements.

    The network shape (tau'/tau, beta, w_ef fraction, w_hk, w_lr) gets the point's rhythm from
    cpg_generator.rhythm.matsuoka_for_rhythm: tau and tau' for cpg_frequency_hz, the output
    gains for hip_amplitude_rad and knee_amplitude_rad. The feedback reference posture
    theta_h0, theta_k0 (eq. 5.8-5.9) is the pattern's centre (the output offsets), so the
    feedback acts about the gait's mean posture. Raises NotOscillating when the shape does not
    oscillate or the scaling leaves the parameter ranges.
    """
    missing = [p.name for p in SEARCH_SPACE if p.name not in values
               and p.name not in _CONTROLLER_DIRECT + _PD_SEARCHED]
    if missing:
        raise ValueError(f'search point lacks {missing}')
    network, ratio = _network(values)
    cpg, probe = matsuoka_for_rhythm(network, float(values['cpg_frequency_hz']),
                                     float(values['hip_amplitude_rad']),
                                     float(values['knee_amplitude_rad']), ratio)
    cpg['standing_hip_angle'] = cpg['output_offset_hip']
    cpg['standing_knee_angle'] = cpg['output_offset_knee']
    return cpg, probe


def search_point_from_preset(preset: Mapping[str, Mapping[str, Any]]) -> dict[str, float]:
    """The point of SEARCH_SPACE that cpg_from_search_point maps to `preset`'s CPG and
    controller (the inverse of preset_overrides), for a warm start from a preset file.

    The rhythm is measured on the preset's network shape (cpg_generator.rhythm.rhythm_of) as
    cpg_from_search_point sets it, so the point maps back to the same tau, tau' and output
    gains. Values are clipped into the
    ranges. Raises NotOscillating when the preset's network does not oscillate. A preset with a
    gait table gives the point of its nominal gait (nominal_preset).
    """
    preset = nominal_preset(preset)
    cpg, controller = preset.get(CPG, {}), preset.get(CONTROLLER, {})
    ratio = float(cpg['tau_adaptation']) / float(cpg['tau_membrane'])
    lo, hi = extensor_flexor_bounds(1.0, ratio, float(cpg['adaptation_gain']))
    # a key the preset lacks (a preset older than the parameter) has the CPG's default
    point = {name: float(cpg.get(name, PARAMETER_SPECS[name].default)) for name in _CPG_DIRECT}
    point['adaptation_time_ratio'] = ratio
    point['w_extensor_flexor_fraction'] = (float(cpg['w_extensor_flexor']) - lo) / (hi - lo)
    network, _ = _network(point)
    rhythm = rhythm_of({**network, **{name: cpg[name] for name in (
        'tau_membrane', 'tau_adaptation', 'output_gain_hip', 'output_gain_knee')}})
    point['cpg_frequency_hz'] = rhythm['frequency_hz']
    point['hip_amplitude_rad'] = rhythm['hip_amplitude_rad']
    point['knee_amplitude_rad'] = rhythm['knee_amplitude_rad']
    for name in _CONTROLLER_DIRECT:   # a key the preset lacks: the controller's default
        point[name] = float(controller.get(name, CONTROLLER_SPECS[name].default))
    point.update(pd_point(controller))
    return {p.name: min(max(point[p.name], p.low), p.high) for p in SEARCH_SPACE
            if p.name in point}


def preset_overrides(values: Mapping[str, float]) -> dict[str, dict[str, Any]]:
    """Node parameters {node: {name: value}} of one point of SEARCH_SPACE (trial params).

    See cpg_from_search_point for the CPG, controller_from_search_point for the controller.
    Raises NotOscillating for a point whose CPG cannot oscillate.
    """
    return MATSUOKA.overrides(values)


# ------------------------------------------------------------------------ the Van der Pol CPG
VDP_SEARCH_SPACE_VERSION = 1
"""Bumped when the Van der Pol space's numbers or its objective change."""

VDP_SEARCH_SPACE: tuple[SearchParameter, ...] = (
    # --- rhythm: the four coupled oscillators of appendix A (eq. A.1-A.8)
    SearchParameter('vdp_angular_frequency_hip', 8.0, 20.0, False,
                    'g of the hip oscillators [rad/s] (eq. A.1, A.3): with little damping a '
                    'Van der Pol oscillator swings at about g / 2 pi, so 8-20 rad/s is '
                    '1.3-3.2 Hz, around the ~2-3 Hz that walk this robot. Table A.1 17.'),
    SearchParameter('vdp_knee_frequency_ratio', 0.8, 1.25, False,
                    'g of the knee oscillators over the hips\' (eq. A.2, A.4); the coupling '
                    'locks them to one rhythm. Table A.1 20/17 = 1.18.'),
    SearchParameter('vdp_damping_hip', 0.1, 5.0, True,
                    'mu of the hip oscillators [1/s]: small is a sinusoid, large a relaxation '
                    'oscillation. Table A.1 1.'),
    SearchParameter('vdp_damping_knee', 0.1, 5.0, True,
                    'mu of the knee oscillators [1/s]. Table A.1 2.'),
    SearchParameter('vdp_coupling_left_right_hip', -0.8, 0.8, False,
                    'lambda_13 = lambda_31 (eq. A.5, A.7): hip-to-hip coupling. Table A.1 0.2.'),
    SearchParameter('vdp_coupling_hip_knee', -0.8, 0.8, False,
                    'lambda_12 = lambda_21 = lambda_34 = lambda_43: hip-knee coupling within a '
                    'leg; its sign sets the knee\'s phase against the hip, and so whether the '
                    'robot walks forwards or backwards (measured). Table A.1 -0.2.'),
    SearchParameter('vdp_coupling_left_right_knee', -0.8, 0.8, False,
                    'lambda_24 = lambda_42: knee-to-knee coupling. Table A.1 0.2.'),
    # --- pattern shape: the output mapping (appendix A maps the hips to -50..50 deg, the
    # knees to 25..45 deg; here each range is searched about the output offset)
    SearchParameter('vdp_hip_half_range_rad', 0.1, 0.6, False,
                    'half of the mapped hip range [rad]: x = -/+2 rho -> -/+ this (before the '
                    'offset). Appendix A: 50 deg (0.87 rad), more than the 30 deg hip limit.'),
    SearchParameter('vdp_knee_half_range_rad', 0.05, 0.4, False,
                    'half of the mapped knee range [rad]. Appendix A: 10 deg (0.17 rad).'),
    SearchParameter('output_offset_hip', -0.3, 0.15, False,
                    'hip target bias [rad] (the centre of the hip range); also theta_h0 of '
                    'eq. 5.8. Appendix A: 0.'),
    SearchParameter('output_offset_knee', 0.0, 0.6, False,
                    'knee target bias [rad]; also theta_k0 of eq. 5.9. Appendix A: 35 deg '
                    '(0.61 rad).'),
    # --- entrainment: eq. 5.8-5.9 feedback added to the stiffness term (appendix A has none)
    SearchParameter('feedback_hip_position_gain', 0.0, 2.0, False,
                    'K_hp (eq. 5.8): a steady feed of F rad shifts the hip target by about '
                    '-F rad (cpg_generator.van_der_pol). Appendix A: 0.'),
    SearchParameter('feedback_hip_velocity_gain', 0.0, 0.3, False, 'K_hd [s] (eq. 5.8).'),
    SearchParameter('feedback_knee_position_gain', 0.0, 2.0, False, 'K_kp (eq. 5.9).'),
    SearchParameter('feedback_knee_velocity_gain', 0.0, 0.3, False, 'K_kd [s] (eq. 5.9).'),
    SearchParameter('feedback_velocity_time_constant', 0.0, 0.04, False,
                    'T [s]: low-pass on the fed-back joint velocities, as for the Matsuoka '
                    'CPG.'),
)
"""The Van der Pol CPG's searched numbers. The controller is not searched: it is the base
preset's (gait_search --base default: the Matsuoka default's gains, found under a real
robot's timing), so the two CPGs drive the same controller."""

VDP_FIXED_CPG: dict[str, Any] = {'model': 'van_der_pol', 'vdp_amplitude_scale_hip': 2.0,
                                 'vdp_amplitude_scale_knee': 1.0, 'vdp_drive_hip': 0.0,
                                 'vdp_drive_knee': 0.0, 'output_gain_hip': 1.0,
                                 'output_gain_knee': 1.0}
"""CPG values every Van der Pol trial uses: Table A.1's rho (with the mapped ranges searched
they only set the unit of x), no drives q (a constant q shifts the centre of x by q / g^2,
which the output offsets set directly) and unit output gains (the ranges set the amplitude)."""

_VDP_DIRECT = ('vdp_angular_frequency_hip', 'vdp_damping_hip', 'vdp_damping_knee',
               'vdp_coupling_left_right_hip', 'vdp_coupling_hip_knee',
               'vdp_coupling_left_right_knee', 'output_offset_hip', 'output_offset_knee',
               'feedback_hip_position_gain', 'feedback_hip_velocity_gain',
               'feedback_knee_position_gain', 'feedback_knee_velocity_gain',
               'feedback_velocity_time_constant')


def vdp_cpg_from_search_point(values: Mapping[str, float]) -> tuple[dict[str, Any], dict]:
    """The cpg_node parameters of a Van der Pol search point (no probe: every point
    oscillates from its initial state, eq. A.1-A.4)."""
    cpg = dict(VDP_FIXED_CPG)
    for name in _VDP_DIRECT:
        cpg[name] = float(values[name])
    cpg['vdp_angular_frequency_knee'] = (float(values['vdp_angular_frequency_hip'])
                                         * float(values['vdp_knee_frequency_ratio']))
    for joint in ('hip', 'knee'):
        half = float(values[f'vdp_{joint}_half_range_rad'])
        cpg[f'vdp_{joint}_angle_min'], cpg[f'vdp_{joint}_angle_max'] = -half, half
    cpg['standing_hip_angle'] = cpg['output_offset_hip']
    cpg['standing_knee_angle'] = cpg['output_offset_knee']
    return cpg, {}


def vdp_search_point_from_preset(preset: Mapping[str, Mapping[str, Any]]) -> dict[str, float]:
    """The point of VDP_SEARCH_SPACE closest to a Van der Pol preset's CPG (clipped into the
    ranges): its mapped ranges are read as a half-range about an offset (the preset's offset
    plus gain times the range's centre)."""
    cpg = {name: spec.default for name, spec in PARAMETER_SPECS.items()}
    cpg.update(nominal_preset(preset).get(CPG, {}))
    if cpg['model'] != 'van_der_pol':
        raise ValueError(f"the preset's CPG is {cpg['model']!r}, not van_der_pol")
    point = {name: float(cpg[name]) for name in _VDP_DIRECT}
    point['vdp_knee_frequency_ratio'] = (float(cpg['vdp_angular_frequency_knee'])
                                         / float(cpg['vdp_angular_frequency_hip']))
    for joint in ('hip', 'knee'):
        low, high = float(cpg[f'vdp_{joint}_angle_min']), float(cpg[f'vdp_{joint}_angle_max'])
        gain = float(cpg[f'output_gain_{joint}'])
        point[f'vdp_{joint}_half_range_rad'] = 0.5 * abs(gain) * (high - low)
        point[f'output_offset_{joint}'] += gain * 0.5 * (low + high)
    return {p.name: min(max(point[p.name], p.low), p.high) for p in VDP_SEARCH_SPACE}


@dataclasses.dataclass(frozen=True)
class Space:
    """One CPG model's search space: its numbers and version, the CPG values every trial
    fixes, how a point becomes CPG parameters (and the probe's measurements) and a preset a
    point, and how each derived CPG value follows from the point (for the preset's comments)."""

    model: str
    version: int
    parameters: tuple[SearchParameter, ...]
    fixed_cpg: Mapping[str, Any]
    cpg_of: Callable[[Mapping[str, float], Mapping[str, Any]], tuple[dict[str, Any], dict]]
    point_of: Callable[[Mapping[str, Mapping[str, Any]]], dict[str, float]]
    derived: Mapping[str, str]
    scenarios: tuple[str, ...] = ()
    """A new study's rollouts; empty: scenarios.DEFAULT_SCENARIOS."""
    controller_names: tuple[str, ...] = ()
    """The searched numbers that set the controller alone (controller_only)."""

    @functools.cached_property
    def by_name(self) -> dict[str, SearchParameter]:
        return {p.name: p for p in self.parameters}

    def controller_only(self) -> Space:
        """This space for a search of controller numbers only (gait_search --search-only
        with names of controller_names): a point sets no CPG value, so the trials run the
        base's CPG section as it is, its gait table too. Deriving it from the point instead
        (a probe sets tau and the output gains) would walk another gait than the base's."""
        return dataclasses.replace(self, cpg_of=_no_cpg)

    def overrides(self, values: Mapping[str, float],
                  base: Mapping[str, Mapping[str, Any]] | None = None
                  ) -> dict[str, dict[str, Any]]:
        """Node parameters {node: {name: value}} of one point (trial params) on preset `base`
        (the gait table space's rows are relative to it); the controller keys the point lacks
        keep the base's values (apply_overrides)."""
        cpg, _ = self.cpg_of(values, nominal_values((base or {}).get(CPG, {})))
        return {CPG: cpg, CONTROLLER: controller_from_search_point(values)}


def _no_cpg(values: Mapping[str, float], nominal: Mapping[str, Any]) -> tuple[dict, dict]:
    return {}, {}


_PD_DERIVED = {**{f'{prefix}_kp': f'I w^2, w = {prefix}_bandwidth (pd_gains)'
                  for prefix in PD_JOINTS},
               **{f'{prefix}_kd': f'2 zeta I w, zeta = {prefix}_damping_ratio'
                  for prefix in PD_JOINTS}}

MATSUOKA = Space('matsuoka', SEARCH_SPACE_VERSION, SEARCH_SPACE, FIXED_CPG,
                 lambda values, base: cpg_from_search_point(values),
                 search_point_from_preset, {
                     'tau_membrane': 'from cpg_frequency_hz (probe)',
                     'tau_adaptation': 'adaptation_time_ratio * tau_membrane',
                     'output_gain_hip': 'from hip_amplitude_rad (probe)',
                     'output_gain_knee': 'from knee_amplitude_rad (probe)',
                     'w_extensor_flexor': "w_extensor_flexor_fraction between 1 + tau/tau' "
                                          'and 1 + beta',
                     'standing_hip_angle': '= output_offset_hip',
                     'standing_knee_angle': '= output_offset_knee', **_PD_DERIVED},
                 controller_names=_CONTROLLER_DIRECT + _PD_SEARCHED)
VAN_DER_POL = Space('van_der_pol', VDP_SEARCH_SPACE_VERSION, VDP_SEARCH_SPACE, VDP_FIXED_CPG,
                    lambda values, base: vdp_cpg_from_search_point(values),
                    vdp_search_point_from_preset, {
                        'vdp_angular_frequency_knee':
                            'vdp_knee_frequency_ratio * vdp_angular_frequency_hip',
                        'vdp_hip_angle_min': '= -vdp_hip_half_range_rad',
                        'vdp_hip_angle_max': '= vdp_hip_half_range_rad',
                        'vdp_knee_angle_min': '= -vdp_knee_half_range_rad',
                        'vdp_knee_angle_max': '= vdp_knee_half_range_rad',
                        'standing_hip_angle': '= output_offset_hip',
                        'standing_knee_angle': '= output_offset_knee'})


# ------------------------------------------------------------------- a gait table of the base
GAIT_TABLE_SPACE_VERSION = 1
"""Bumped when the gait table space's numbers or its objective change."""

TABLE_ROW_SPEEDS = (0.05, 0.10, 0.20, 0.25, 0.30)
"""The rows searched [m/s], besides standing (0) and the base's nominal row (its `speed`), which
keep their values: the targets of the speed command (0.05-0.25 m/s, 0.30 the stretch)."""

_ROW_KNOBS = (
    ('frequency_scale', 0.7, 1.5, True, "the rhythm times this: the base's tau_membrane and "
     "tau_adaptation divided by it (the Matsuoka network is time-scale invariant, so its "
     'frequency scales and its shape stays). By hand x0.83-1.43 of the default walk.'),
    ('hip_gain_scale', 0.2, 2.0, True, "the base's output_gain_hip times this: the hip swing. "
     'x0.3 steps in place, x0 stands (measured on the default).'),
    ('knee_gain_scale', 0.2, 2.0, True, "the base's output_gain_knee times this: the knee "
     'swing (foot clearance).'),
    ('hip_offset_shift', -0.1, 0.1, False, "the base's output_offset_hip and standing_hip_angle "
     'plus this [rad]: the hip posture the swing and the feedback are centred on (a forward '
     'lean for speed).'),
    ('knee_offset_shift', -0.1, 0.1, False, "the base's output_offset_knee and "
     'standing_knee_angle plus this [rad]: the knee bend.'),
    ('hip_feedback_scale', 0.5, 1.5, True, "the base's feedback_hip_position_gain times this "
     '(eq. 5.8): how strongly the stance hip entrains the rhythm.'),
)
#: The gait table columns the knobs set (cpg_generator.speed).
TABLE_SEARCH_COLUMNS = ('tau_membrane', 'tau_adaptation', 'output_gain_hip', 'output_gain_knee',
                        'output_offset_hip', 'output_offset_knee', 'standing_hip_angle',
                        'standing_knee_angle', 'feedback_hip_position_gain')


def table_parameter_name(speed: float, knob: str) -> str:
    """The searched number of one row's knob, e.g. 'v0.20_frequency_scale'."""
    return f'v{speed:.2f}_{knob}'


GAIT_TABLE_SEARCH = tuple(
    SearchParameter(table_parameter_name(speed, knob), low, high, log,
                    f'row {speed:g} m/s: {why}')
    for speed in TABLE_ROW_SPEEDS for knob, low, high, log, why in _ROW_KNOBS)
"""The gait table space: each searched row's knobs, relative to the base's nominal gait."""


def _row_of(knobs: Mapping[str, float], nominal: Mapping[str, Any]) -> dict[str, float]:
    """The table columns of one row from its knobs and the base's nominal values."""
    def base(name):
        return float(nominal.get(name, PARAMETER_SPECS[name].default))
    scale = float(knobs['frequency_scale'])
    return {'tau_membrane': base('tau_membrane') / scale,
            'tau_adaptation': base('tau_adaptation') / scale,
            'output_gain_hip': base('output_gain_hip') * float(knobs['hip_gain_scale']),
            'output_gain_knee': base('output_gain_knee') * float(knobs['knee_gain_scale']),
            'output_offset_hip': base('output_offset_hip') + float(knobs['hip_offset_shift']),
            'output_offset_knee': base('output_offset_knee') + float(knobs['knee_offset_shift']),
            'standing_hip_angle': base('standing_hip_angle') + float(knobs['hip_offset_shift']),
            'standing_knee_angle': base('standing_knee_angle')
            + float(knobs['knee_offset_shift']),
            'feedback_hip_position_gain': base('feedback_hip_position_gain')
            * float(knobs['hip_feedback_scale'])}


def table_cpg_from_search_point(values: Mapping[str, float], nominal: Mapping[str, Any]
                                ) -> tuple[dict[str, Any], dict]:
    """The cpg_node parameters of a gait table point on the base's nominal values `nominal`
    (cpg_generator.speed.nominal_values): the gait table (standing, the searched rows and the
    nominal row at the base's `speed`) and that `speed`. No probe."""
    speed = float(nominal.get('speed', 0.0))
    if not 0.0 < speed <= MAX_TABLE_SPEED_MPS or speed in TABLE_ROW_SPEEDS:
        raise ValueError(f'the gait table search needs a base with a nominal speed in (0, '
                         f'{MAX_TABLE_SPEED_MPS:g}] m/s other than the searched rows '
                         f'{TABLE_ROW_SPEEDS}; the base has speed={speed:g}')
    stand = _row_of(dict(_NEUTRAL), nominal)
    stand.update(output_gain_hip=0.0, output_gain_knee=0.0)
    rows = {0.0: stand, speed: _row_of(dict(_NEUTRAL), nominal)}
    for row_speed in TABLE_ROW_SPEEDS:
        rows[row_speed] = _row_of({knob: values[table_parameter_name(row_speed, knob)]
                                   for knob, *_ in _ROW_KNOBS}, nominal)
    speeds = sorted(rows)
    cpg: dict[str, Any] = {'speed': speed, TABLE_PREFIX + 'speed': speeds}
    for column in TABLE_SEARCH_COLUMNS:
        cpg[TABLE_PREFIX + column] = [rows[v][column] for v in speeds]
    return cpg, {}


_NEUTRAL = {'frequency_scale': 1.0, 'hip_gain_scale': 1.0, 'knee_gain_scale': 1.0,
            'hip_offset_shift': 0.0, 'knee_offset_shift': 0.0, 'hip_feedback_scale': 1.0}


def table_search_point_from_preset(preset: Mapping[str, Mapping[str, Any]]) -> dict[str, float]:
    """The gait table point of `preset` (the inverse of table_cpg_from_search_point): its table
    read at each searched row speed (a preset without one: its nominal gait at every row, the
    output gains scaled by speed / nominal below it), relative to its nominal values; clipped
    into the ranges."""
    cpg = preset.get(CPG, {})
    nominal = nominal_values(cpg)
    table = table_from_values(cpg, cpg.get('model', 'matsuoka'))
    speed = float(nominal.get('speed', 0.0)) or TABLE_ROW_SPEEDS[0]

    def base(name):
        return float(nominal.get(name, PARAMETER_SPECS[name].default))
    point = {}
    for row_speed in TABLE_ROW_SPEEDS:
        row = {name: base(name) for name in TABLE_SEARCH_COLUMNS}
        if table is not None:
            row.update(table.row(row_speed))
        else:
            for name in STAND_COLUMNS:
                row[name] *= min(row_speed / speed, 1.0)
        knobs = {'frequency_scale': base('tau_membrane') / row['tau_membrane'],
                 'hip_gain_scale': row['output_gain_hip'] / base('output_gain_hip'),
                 'knee_gain_scale': row['output_gain_knee'] / base('output_gain_knee'),
                 'hip_offset_shift': row['output_offset_hip'] - base('output_offset_hip'),
                 'knee_offset_shift': row['output_offset_knee'] - base('output_offset_knee'),
                 'hip_feedback_scale': row['feedback_hip_position_gain']
                 / base('feedback_hip_position_gain')}
        for knob, value in knobs.items():
            point[table_parameter_name(row_speed, knob)] = value
    by_name = {p.name: p for p in GAIT_TABLE_SEARCH}
    return {name: min(max(value, by_name[name].low), by_name[name].high)
            for name, value in point.items()}


GAIT_TABLE = Space('gait_table', GAIT_TABLE_SPACE_VERSION, GAIT_TABLE_SEARCH, {},
                   table_cpg_from_search_point, table_search_point_from_preset,
                   {'speed': "the base's nominal speed: its row keeps the base's values",
                    **{TABLE_PREFIX + name: "row knobs (v<speed>_<knob>) on the base's nominal "
                       'values' for name in ('speed', *TABLE_SEARCH_COLUMNS)}},
                   scenarios=('speed_0.05', 'speed_0.10', 'speed_0.20', 'speed_0.25',
                              'speed_0.30', 'speed_steps'))
"""A speed table for the base's gait (--model gait_table): the base's CPG and controller are
kept, its nominal gait is the row at its `speed`, and the searched rows are scored on speed
tracking (scoring.speed_tracking_score)."""

SPACES = {space.model: space for space in (MATSUOKA, VAN_DER_POL, GAIT_TABLE)}
"""The search space of each CPG model (gait_search --model), and of a speed table of the base's
gait ('gait_table')."""


def nominal_preset(preset: Mapping[str, Mapping[str, Any]]) -> dict[str, dict[str, Any]]:
    """`preset` with its CPG at its nominal speed and no gait table (speed.nominal_values)."""
    result = {node: dict(section) for node, section in preset.items()}
    if CPG in result:
        result[CPG] = nominal_values(result[CPG])
    return result


def search_base(preset: Mapping[str, Mapping[str, Any]]) -> dict[str, dict[str, Any]]:
    """What a search keeps of its --base preset: the CPG and controller sections. The
    simulator's section is left out, so every rollout runs at the simulator's default control
    period unless its scenario sets one (the preset `thesis` runs its controllers every
    T_s = 0.5 ms; a searched gait runs at 1 ms, as the other presets do), and the written
    preset has no simulator section."""
    return {node: dict(preset[node]) for node in (CPG, CONTROLLER) if node in preset}


def _other_table_columns(base_cpg: Mapping[str, Any], table_cpg: Mapping[str, Any]
                         ) -> dict[str, list[float]]:
    """The columns of `base_cpg`'s gait table that the gait table of `table_cpg` does not
    hold, read at its speeds (none when the base has no table): a table search keeps, row by
    row, what the base's table varies beyond the searched columns."""
    table = table_from_values(base_cpg, base_cpg.get('model', 'matsuoka'))
    if table is None:
        return {}
    speeds = table_cpg[TABLE_PREFIX + 'speed']
    rows = [table.row(speed) for speed in speeds]
    return {TABLE_PREFIX + name: [row[name] for row in rows] for name in rows[0]
            if TABLE_PREFIX + name not in table_cpg}


def apply_overrides(base: Mapping[str, Mapping[str, Any]],
                    overrides: Mapping[str, Mapping[str, Any]]) -> dict[str, dict[str, Any]]:
    """A deep copy of preset `base` with the `overrides` sections' keys replaced; a CPG of
    another model than the base's replaces the base's CPG section (none of its values are
    the new model's). CPG overrides act on the base's nominal gait: a base's gait table is
    replaced by its row at the base's speed (cpg_generator.speed.nominal_values), and a gait
    table among the overrides takes the place of the plain values of its columns; the base
    table's other columns stay columns, read at the overriding table's speeds."""
    preset = {node: dict(section) for node, section in copy.deepcopy(dict(base)).items()}
    for node, section in overrides.items():
        if (node == CPG and 'model' in section
                and section['model'] != preset.get(CPG, {}).get('model', 'matsuoka')):
            preset[CPG] = {}
        if node == CPG and section:   # the base's gait table gives way to its nominal gait
            base_cpg = preset.get(CPG, {})
            preset[CPG] = nominal_values(base_cpg)
            if section.get(TABLE_PREFIX + 'speed'):
                preset[CPG].update(_other_table_columns(base_cpg, section))
        preset.setdefault(node, {}).update(section)
    cpg = preset.get(CPG, {})
    for name in TABLE_COLUMNS:   # an overriding gait table holds its columns' values
        if cpg.get(TABLE_PREFIX + name):
            cpg.pop(name, None)
    return preset
