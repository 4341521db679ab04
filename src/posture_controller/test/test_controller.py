"""PostureController.compute against hand-computed torques, signs, limits and faults."""

import math
import re
import random
import sys
from pathlib import Path

import numpy as np
import pytest

try:
    import posture_controller  # noqa: F401
except ImportError:  # source checkout without the package installed
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from posture_controller import (  # noqa: E402
    JOINT_NAMES, JointIndexCache, PostureController, PostureControllerParams, joint_index_map,
)

INDEX = {name: index for index, name in enumerate(JOINT_NAMES)}
STANCE_N, SWING_N = 20.0, 0.0

# One hand-worked state (default Table 5.3 gains), small enough not to saturate.
TRUNK_PITCH, TRUNK_RATE = 0.02, 0.1
POSITIONS = np.array([0.01, -0.2, 0.3, -0.12, -0.005, -0.02, 0.1, 0.1, -0.2, 0.0])
VELOCITIES = np.array([0.0, 0.1, -0.2, 0.5, 0.1, 0.2, 0.0, 0.0, 0.0, -0.5])
TARGETS = np.array([-0.19, 0.35, 0.11, 0.05])  # l_hip, l_knee, r_hip, r_knee
# Left ankle: target -(0.02 - 0.2 + 0.3) = -0.12 -> joint 50 * 0 - 1 * 0.5 = -0.5;
# trunk term +25 * 0.02 + 1 * 0.1 = 0.6. Right ankle: target -(0.02 + 0.1 + 0.1) = -0.22
# -> joint 50 (-0.22 + 0.2) = -1.0.
LEFT_ANKLE_JOINT, RIGHT_ANKLE_JOINT, TRUNK_TERM = -0.5, -1.0, 0.6
COMMON = {
    'l_hip_roll': -1.0,    # -100 * 0.01
    'l_hip_pitch': 2.0,    # 300 (-0.19 + 0.2) - 10 * 0.1
    'l_knee': 1.1,         # 20 (0.35 - 0.3) - 0.5 (-0.2)
    'l_ankle_roll': 0.8,   # -200 (-0.005) - 2 * 0.1
    'r_hip_roll': 1.8,     # -100 (-0.02) - 1 * 0.2
    'r_hip_pitch': 3.0,    # 300 (0.11 - 0.1)
    'r_knee': -1.0,        # 20 (0.05 - 0.1)
    'r_ankle_roll': 1.0,   # -2 (-0.5)
}


def run(left_force, right_force, controller=None, **overrides):
    controller = controller or PostureController()
    args = dict(positions=POSITIONS, velocities=VELOCITIES, cpg_targets=TARGETS,
                trunk_pitch=TRUNK_PITCH, trunk_pitch_rate=TRUNK_RATE,
                left_normal_force=left_force, right_normal_force=right_force)
    args.update(overrides)
    return controller.compute(**args)


def expected(left_ankle, right_ankle):
    values = dict(COMMON, l_ankle_pitch=left_ankle, r_ankle_pitch=right_ankle)
    return np.array([values[name] for name in JOINT_NAMES])


@pytest.mark.parametrize('left_force, right_force, left_ankle, right_ankle', [
    (STANCE_N, SWING_N, LEFT_ANKLE_JOINT + TRUNK_TERM, RIGHT_ANKLE_JOINT),   # left support
    (SWING_N, STANCE_N, LEFT_ANKLE_JOINT, RIGHT_ANKLE_JOINT + TRUNK_TERM),   # right support
    (STANCE_N, STANCE_N, LEFT_ANKLE_JOINT + 0.5 * TRUNK_TERM,                # double support
     RIGHT_ANKLE_JOINT + 0.5 * TRUNK_TERM),
    (SWING_N, SWING_N, LEFT_ANKLE_JOINT, RIGHT_ANKLE_JOINT),                 # no contact
])
def test_hand_computed_torques(left_force, right_force, left_ankle, right_ankle):
    controller = PostureController()
    torques = run(left_force, right_force, controller)
    np.testing.assert_allclose(torques, expected(left_ankle, right_ankle), atol=1e-12)
    assert controller.last_fault is None and not controller.last_output_safe
    assert (controller.left_in_stance, controller.right_in_stance) == (
        left_force > 0.0, right_force > 0.0)


def test_double_support_total_trunk_torque_equals_single_support():
    single = run(STANCE_N, SWING_N)[INDEX['l_ankle_pitch']] - LEFT_ANKLE_JOINT
    double = run(STANCE_N, STANCE_N).copy()
    total = (double[INDEX['l_ankle_pitch']] - LEFT_ANKLE_JOINT
             + double[INDEX['r_ankle_pitch']] - RIGHT_ANKLE_JOINT)
    assert total == pytest.approx(single)


def test_forward_trunk_pitch_on_stance_foot_gives_backward_restoring_ankle_torque():
    # Foot flat on the ground and level: trunk + hip + knee + ankle = 0, no joint motion.
    # A positive (toe-down) torque on the foot reacts on the shank about -y: it pitches the
    # body backward, against the forward lean.
    for trunk_pitch, trunk_rate in ((0.1, 0.0), (0.0, 0.5)):
        q = np.zeros(10)
        q[INDEX['l_hip_pitch']], q[INDEX['l_knee']] = -0.1, 0.2
        q[INDEX['l_ankle_pitch']] = -(trunk_pitch - 0.1 + 0.2)
        torques = PostureController().compute(q, np.zeros(10), [-0.1, 0.2, 0.0, 0.0],
                                              trunk_pitch, trunk_rate, STANCE_N, SWING_N)
        assert torques[INDEX['l_ankle_pitch']] > 0.0
        # The swing ankle gets no trunk term: it only levels its foot.
        q_swing_level = -(trunk_pitch + 0.0 + 0.0)
        assert torques[INDEX['r_ankle_pitch']] == pytest.approx(50.0 * q_swing_level)


def test_backward_trunk_pitch_gives_toe_up_torque():
    q = np.zeros(10)
    q[INDEX['r_ankle_pitch']] = 0.1  # keeps the right foot level with trunk pitch -0.1
    torques = PostureController().compute(q, np.zeros(10), np.zeros(4), -0.1, 0.0,
                                          SWING_N, STANCE_N)
    assert torques[INDEX['r_ankle_pitch']] == pytest.approx(-2.5)  # 25 * (-0.1)


def test_hip_target_above_angle_gives_positive_hip_torque():
    torques = PostureController().compute(np.zeros(10), np.zeros(10), [0.01, 0.0, -0.01, 0.0],
                                          0.0, 0.0, STANCE_N, STANCE_N)
    assert torques[INDEX['l_hip_pitch']] == pytest.approx(3.0)
    assert torques[INDEX['r_hip_pitch']] == pytest.approx(-3.0)


def test_knee_law_uses_the_knee_angle_not_the_hip_angle():
    def bumped(array, joint, amount):
        return array + amount * np.eye(10)[INDEX[joint]]

    knee = INDEX['l_knee']
    base = run(STANCE_N, SWING_N).copy()
    hip_moved = run(STANCE_N, SWING_N, positions=bumped(POSITIONS, 'l_hip_pitch', 0.01))
    assert hip_moved[knee] == pytest.approx(base[knee])
    knee_moved = run(STANCE_N, SWING_N, positions=bumped(POSITIONS, 'l_knee', 0.01))
    assert knee_moved[knee] == pytest.approx(base[knee] - 20.0 * 0.01)
    knee_rate = run(STANCE_N, SWING_N, velocities=bumped(VELOCITIES, 'l_knee', 1.0))
    assert knee_rate[knee] == pytest.approx(base[knee] - 0.5)


def test_targets_are_clamped_to_joint_limits_before_the_pd():
    q = np.zeros(10)
    q[INDEX['l_hip_pitch']] = math.radians(29.9)
    q[INDEX['l_knee']] = math.radians(49.9)
    q[INDEX['r_knee']] = 0.01
    torques = PostureController().compute(q, np.zeros(10), [1.5, 2.0, 0.0, -0.5],
                                          0.0, 0.0, SWING_N, SWING_N)
    # Hip: 300 * 0.1 deg, not 300 * (1.5 - 0.52) (which would saturate at 10).
    assert torques[INDEX['l_hip_pitch']] == pytest.approx(300.0 * math.radians(0.1))
    assert torques[INDEX['l_knee']] == pytest.approx(20.0 * math.radians(0.1))
    assert torques[INDEX['r_knee']] == pytest.approx(-20.0 * 0.01)  # target -0.5 -> 0


def test_limit_avoidance_when_measured_angle_is_past_the_limit():
    controller = PostureController()
    q = np.zeros(10)
    q[INDEX['l_knee']] = math.radians(55.0)
    torques = controller.compute(q, np.zeros(10), [0.0, math.radians(55.0), 0.0, 0.0],
                                 0.0, 0.0, SWING_N, SWING_N)
    overshoot = math.radians(5.0)
    assert torques[INDEX['l_knee']] == pytest.approx(-(20.0 + 50.0) * overshoot)
    controller.set_parameter('limit_stiffness', 0.0)
    torques = controller.compute(q, np.zeros(10), [0.0, math.radians(55.0), 0.0, 0.0],
                                 0.0, 0.0, SWING_N, SWING_N)
    assert torques[INDEX['l_knee']] == pytest.approx(-20.0 * overshoot)


def test_torques_are_saturated_per_joint():
    controller = PostureController()
    q = np.full(10, 0.3)
    torques = controller.compute(-q, np.zeros(10), [0.5, 0.8, 0.5, 0.8], 0.5, 5.0,
                                 STANCE_N, STANCE_N)
    limits = controller.torque_limits
    np.testing.assert_array_equal(limits, [10, 10, 10, 5, 5, 10, 10, 10, 5, 5])
    # Every law here asks for far more than its limit.
    np.testing.assert_allclose(np.abs(torques), limits)


def test_output_array_is_reused():
    controller = PostureController()
    first = run(STANCE_N, SWING_N, controller)
    second = run(SWING_N, SWING_N, controller)
    assert first is second


def test_wrong_lengths_raise():
    controller = PostureController()
    with pytest.raises(ValueError, match='positions has 9 values; expected 10'):
        controller.compute(np.zeros(9), np.zeros(10), np.zeros(4), 0.0, 0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match='cpg_targets has 5 values; expected 4'):
        controller.compute(np.zeros(10), np.zeros(10), np.zeros(5), 0.0, 0.0, 0.0, 0.0)


def test_shuffled_message_order_with_extras_gives_same_output():
    names = list(JOINT_NAMES) + ['neck', 'l_toe']
    random.Random(7).shuffle(names)
    message_positions = np.array([POSITIONS[INDEX[n]] if n in INDEX else 123.0 for n in names])
    message_velocities = np.array([VELOCITIES[INDEX[n]] if n in INDEX else -5.0 for n in names])
    index_map = JointIndexCache().lookup(names)
    assert np.array_equal(index_map, joint_index_map(names))
    reordered = run(STANCE_N, SWING_N, positions=message_positions[index_map],
                    velocities=message_velocities[index_map]).copy()
    np.testing.assert_array_equal(reordered, run(STANCE_N, SWING_N))


def test_plain_lists_are_accepted():
    from_lists = run(STANCE_N, SWING_N, positions=POSITIONS.tolist(),
                     velocities=tuple(VELOCITIES), cpg_targets=list(TARGETS)).copy()
    np.testing.assert_allclose(from_lists, run(STANCE_N, SWING_N))


# ----------------------------------------------------------------------------- faults

def safe_expected(velocities):
    return np.clip(-0.2 * np.nan_to_num(np.asarray(velocities), nan=0.0, posinf=0.0,
                                        neginf=0.0), -5.0, 5.0)


def test_safe_output_is_saturated_damping():
    controller = PostureController()
    velocities = np.array([1.0, -2.0, 100.0, -100.0, 0.0, math.nan, 3.0, math.inf, 30.0, -1.0])
    out = controller.safe_output(velocities)
    np.testing.assert_allclose(
        out, [-0.2, 0.4, -10.0, 5.0, 0.0, 0.0, -0.6, 0.0, -5.0, 0.2])
    np.testing.assert_array_equal(controller.safe_output(None), np.zeros(10))


@pytest.mark.parametrize('field, index, value, pattern', [
    ('positions', 2, math.nan, r'positions\[l_knee\]=nan'),
    ('velocities', 9, math.inf, r'velocities\[r_ankle_roll\]=inf'),
    ('cpg_targets', 3, -math.inf, r'cpg_targets\[r_knee\]=-inf'),
    ('trunk_pitch', None, math.nan, 'trunk_pitch=nan'),
    ('trunk_pitch_rate', None, math.inf, 'trunk_pitch_rate=inf'),
])
def test_non_finite_state_gives_safe_output_and_a_reason(field, index, value, pattern):
    controller = PostureController()
    arrays = {'positions': POSITIONS.copy(), 'velocities': VELOCITIES.copy(),
              'cpg_targets': TARGETS.copy()}
    if index is None:
        overrides = {field: value}
    else:
        arrays[field][index] = value
        overrides = arrays
    torques = run(STANCE_N, SWING_N, controller, **overrides)
    assert np.all(np.isfinite(torques))
    np.testing.assert_allclose(torques, safe_expected(overrides.get('velocities', VELOCITIES)))
    assert controller.last_output_safe
    assert controller.last_fault is not None
    assert re.search(pattern, controller.last_fault), controller.last_fault
    # Recovers on the next good input.
    run(STANCE_N, SWING_N, controller)
    assert controller.last_fault is None and not controller.last_output_safe


def test_non_finite_normal_force_holds_stance_and_runs_the_laws():
    controller = PostureController()
    run(STANCE_N, SWING_N, controller)
    torques = run(math.nan, math.inf, controller)
    assert controller.left_in_stance and not controller.right_in_stance
    np.testing.assert_allclose(
        torques, expected(LEFT_ANKLE_JOINT + TRUNK_TERM, RIGHT_ANKLE_JOINT), atol=1e-12)
    assert not controller.last_output_safe
    assert 'left_normal_force' in controller.last_fault
    assert 'right_normal_force' in controller.last_fault


def test_stance_is_tracked_through_a_step_with_a_bad_state():
    controller = PostureController()
    run(SWING_N, SWING_N, controller, trunk_pitch=math.nan)
    run(STANCE_N, SWING_N, controller, trunk_pitch=math.nan)
    assert controller.last_output_safe
    assert controller.left_in_stance and not controller.right_in_stance


def test_huge_finite_inputs_never_give_nan():
    controller = PostureController()
    q = np.full(10, 1e308)
    dq = np.full(10, -1e308)  # 300 (target - 1e308) - 10 (-1e308) = -inf + inf = NaN
    torques = controller.compute(q, dq, np.zeros(4), 0.0, 0.0, STANCE_N, STANCE_N)
    assert np.all(np.isfinite(torques))
    assert np.all(np.abs(torques) <= controller.torque_limits)
    assert controller.last_output_safe and controller.last_fault


def test_reset_clears_stance_and_fault():
    controller = PostureController()
    run(STANCE_N, STANCE_N, controller, trunk_pitch=math.nan)
    controller.reset()
    assert controller.last_fault is None
    assert not controller.left_in_stance and not controller.right_in_stance


# ----------------------------------------------------------------- ground-pitch estimate

def single_support(estimate, steps, pitch, leg='left', **step):
    """`steps` control steps of single support on `leg` with that foot at `pitch`."""
    for _ in range(steps):
        estimate.update(leg == 'left', leg == 'right',
                        pitch if leg == 'left' else 0.0, pitch if leg == 'right' else 0.0,
                        **step)


def test_ground_estimate_times_its_phases_so_the_control_period_does_not_matter():
    from posture_controller.controller import GROUND_PITCH_MIN_PHASE_NS, GroundPitchEstimate
    for period_ns in (1_000_000, 2_000_000, 5_000_000):
        steps = GROUND_PITCH_MIN_PHASE_NS // period_ns   # 50, 25, 10 steps: 50 ms each
        short, full = GroundPitchEstimate(adaptation=1.0), GroundPitchEstimate(adaptation=1.0)
        single_support(short, steps - 1, 0.2, 'left', dt_ns=period_ns)
        single_support(full, steps, 0.2, 'left', dt_ns=period_ns)
        for estimate in (short, full):
            estimate.update(True, True, 0.0, 0.0, dt_ns=period_ns)
        assert short.value == 0.0, period_ns           # 49 ms: a bounce
        assert full.value == pytest.approx(0.2), period_ns


def test_ground_estimate_moves_by_the_adaptation_share_at_the_end_of_each_phase():
    from posture_controller.controller import GroundPitchEstimate
    estimate = GroundPitchEstimate(adaptation=0.5)
    single_support(estimate, 100, 0.2, 'left')
    assert estimate.value == 0.0                      # the phase is still open
    single_support(estimate, 100, 0.2, 'right')       # left phase ends: 0 + 0.5 (0.2 - 0)
    assert estimate.value == pytest.approx(0.1)
    estimate.update(True, True, 0.2, 0.2)             # double support ends the right phase
    assert estimate.value == pytest.approx(0.15)


def test_ground_estimate_ignores_bounces_and_is_bounded():
    from posture_controller.controller import (
        DEFAULT_STEP_NS, GROUND_PITCH_LIMIT, GROUND_PITCH_MIN_PHASE_NS, GroundPitchEstimate,
    )
    min_phase_steps = GROUND_PITCH_MIN_PHASE_NS // DEFAULT_STEP_NS   # 50 at 1 ms
    estimate = GroundPitchEstimate(adaptation=1.0)
    single_support(estimate, min_phase_steps - 1, 0.3, 'left')
    estimate.update(True, True, 0.0, 0.0)
    assert estimate.value == 0.0                      # too short: a bounce
    single_support(estimate, min_phase_steps, 2.0, 'left')
    estimate.update(False, False, 0.0, 0.0)
    assert estimate.value == GROUND_PITCH_LIMIT       # a foot tipped 2 rad is not ground
    estimate.reset()
    assert estimate.value == 0.0


def test_without_adaptation_the_sole_stays_level_on_a_slope():
    controller = PostureController()                  # Table 5.3: adaptation 0
    q = np.zeros(10)
    q[INDEX['l_ankle_pitch']] = 0.17                  # left foot flat on a 10 deg downslope
    for _ in range(200):
        torques = controller.compute(q, np.zeros(10), np.zeros(4), 0.0, 0.0, STANCE_N,
                                     SWING_N).copy()
    controller.compute(q, np.zeros(10), np.zeros(4), 0.0, 0.0, SWING_N, STANCE_N)
    assert controller.ground_pitch == 0.0
    # the level target turns the flat foot toe-up against the ground (saturated)
    assert torques[INDEX['l_ankle_pitch']] == pytest.approx(
        -min(50.0 * 0.17, controller.params.ankle_torque_limit))


def test_with_adaptation_the_ankle_targets_follow_the_learnt_slope():
    controller = PostureController(
        PostureControllerParams(ground_pitch_adaptation=1.0))
    q = np.zeros(10)
    q[INDEX['l_ankle_pitch']] = 0.17                  # left foot flat on a 10 deg downslope
    for _ in range(200):
        controller.compute(q, np.zeros(10), np.zeros(4), 0.0, 0.0, STANCE_N, SWING_N)
    assert controller.ground_pitch == 0.0             # learnt when the phase ends
    torques = controller.compute(q, np.zeros(10), np.zeros(4), 0.0, 0.0, STANCE_N, STANCE_N)
    assert controller.ground_pitch == pytest.approx(0.17)
    # Both soles now target the slope: the flat left foot feels no joint torque, the level
    # right foot is turned toe-down towards it (trunk upright: no trunk term).
    assert torques[INDEX['l_ankle_pitch']] == pytest.approx(0.0)
    assert torques[INDEX['r_ankle_pitch']] == pytest.approx(
        min(50.0 * 0.17, controller.params.ankle_torque_limit))
    controller.reset()
    assert controller.ground_pitch == 0.0


def test_slope_lean_gain_moves_the_trunk_target_into_the_slope():
    params = PostureControllerParams(ground_pitch_adaptation=1.0, slope_lean_gain=0.5,
                                     ankle_kp=0.0, ankle_kd=0.0)
    controller = PostureController(params)
    q = np.zeros(10)
    q[INDEX['l_ankle_pitch']] = -0.2                  # left foot flat on an upslope
    for _ in range(100):
        controller.compute(q, np.zeros(10), np.zeros(4), 0.0, 0.0, STANCE_N, SWING_N)
    controller.compute(q, np.zeros(10), np.zeros(4), 0.0, 0.0, STANCE_N, STANCE_N)
    assert controller.ground_pitch == pytest.approx(-0.2)
    # Leaning forward by 0.5 * 0.2 = 0.1 rad is the new upright: no trunk torque there ...
    leaning = controller.compute(q, np.zeros(10), np.zeros(4), 0.1, 0.0,
                                 STANCE_N, SWING_N)
    assert leaning[INDEX['l_ankle_pitch']] == pytest.approx(0.0)
    # ... and an upright trunk is 0.1 rad behind it: toe-up torque pitches the body forward.
    upright = controller.compute(q, np.zeros(10), np.zeros(4), 0.0, 0.0, STANCE_N, SWING_N)
    assert upright[INDEX['l_ankle_pitch']] == pytest.approx(-params.ankle_trunk_kp * 0.1)


def test_uphill_flexion_gains_bend_the_legs_once_an_upslope_is_learnt():
    params = PostureControllerParams(ground_pitch_adaptation=1.0, uphill_hip_flexion_gain=1.0,
                                     uphill_knee_flexion_gain=2.0, hip_kp=20.0, knee_kp=10.0)
    controller = PostureController(params)
    q = np.zeros(10)
    q[INDEX['l_ankle_pitch']] = -0.2                  # left foot flat on an upslope
    before = controller.compute(q, np.zeros(10), np.zeros(4), 0.0, 0.0,
                                STANCE_N, SWING_N).copy()
    for _ in range(100):
        controller.compute(q, np.zeros(10), np.zeros(4), 0.0, 0.0, STANCE_N, SWING_N)
    after = controller.compute(q, np.zeros(10), np.zeros(4), 0.0, 0.0, STANCE_N, STANCE_N)
    assert controller.ground_pitch == pytest.approx(-0.2)
    # zero CPG targets and a straight leg: no hip/knee torque before the slope is learnt ...
    assert before[INDEX['l_hip_pitch']] == 0.0 and before[INDEX['l_knee']] == 0.0
    # ... then the targets are hip -0.2 (thigh forward) and knee +0.4 (flexion), both legs
    for leg in ('l', 'r'):
        assert after[INDEX[f'{leg}_hip_pitch']] == pytest.approx(params.hip_kp * -0.2)
        assert after[INDEX[f'{leg}_knee']] == pytest.approx(params.knee_kp * 0.4)


def test_downhill_knee_flexion_gain_bends_the_knees_once_a_downslope_is_learnt():
    params = PostureControllerParams(ground_pitch_adaptation=1.0, uphill_hip_flexion_gain=1.0,
                                     downhill_knee_flexion_gain=1.5, hip_kp=20.0, knee_kp=10.0)
    controller = PostureController(params)
    q = np.zeros(10)
    q[INDEX['l_ankle_pitch']] = 0.2                   # left foot flat on a downslope
    for _ in range(100):
        controller.compute(q, np.zeros(10), np.zeros(4), 0.0, 0.0, STANCE_N, SWING_N)
    after = controller.compute(q, np.zeros(10), np.zeros(4), 0.0, 0.0, STANCE_N, STANCE_N)
    assert controller.ground_pitch == pytest.approx(0.2)
    # the hips keep the CPG target 0 (the uphill gain does not act downhill); knees +0.3
    for leg in ('l', 'r'):
        assert after[INDEX[f'{leg}_hip_pitch']] == pytest.approx(0.0)
        assert after[INDEX[f'{leg}_knee']] == pytest.approx(params.knee_kp * 0.3)


def test_heading_gain_steers_back_to_the_first_yaw():
    params = PostureControllerParams(heading_gain=0.5, hip_kp=20.0, hip_kd=0.0)
    controller = PostureController(params)
    zero = np.zeros(10)
    # no yaw given: no heading term and nothing held
    torques = controller.compute(zero, zero, np.zeros(4), 0.0, 0.0, STANCE_N, STANCE_N)
    assert controller.heading_reference is None
    assert torques[INDEX['l_hip_pitch']] == 0.0
    # the first yaw is held: no offset at it ...
    torques = controller.compute(zero, zero, np.zeros(4), 0.0, 0.0, STANCE_N, STANCE_N, 0.4)
    assert controller.heading_reference == 0.4
    assert torques[INDEX['l_hip_pitch']] == 0.0 and torques[INDEX['r_hip_pitch']] == 0.0
    # ... turned 0.2 rad right of it: left hip target -0.1 (forward), right +0.1
    torques = controller.compute(zero, zero, np.zeros(4), 0.0, 0.0, STANCE_N, STANCE_N, 0.2)
    assert torques[INDEX['l_hip_pitch']] == pytest.approx(20.0 * -0.1)
    assert torques[INDEX['r_hip_pitch']] == pytest.approx(20.0 * 0.1)
    controller.reset()
    assert controller.heading_reference is None


def test_a_non_finite_yaw_gives_the_safe_output_and_names_it():
    controller = PostureController()
    zero = np.zeros(10)
    controller.compute(zero, zero, np.zeros(4), 0.0, 0.0, STANCE_N, STANCE_N, float('nan'))
    assert controller.last_output_safe
    assert 'trunk_yaw=nan' in controller.last_fault
