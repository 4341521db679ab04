"""Each scalar law of section 5.5 against hand-computed numbers."""

import math
import sys
from pathlib import Path

import pytest

try:
    import posture_controller  # noqa: F401
except ImportError:  # source checkout without the package installed
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from posture_controller import laws  # noqa: E402


def test_hip_pitch_torque_eq_5_4():
    # 300 (0.1 - 0.05) - 10 * 0.2 = 15 - 2
    assert laws.hip_pitch_torque(0.1, 0.05, 0.2, 300.0, 10.0, 0.5, 50.0) == pytest.approx(13.0)


def test_hip_target_above_angle_gives_positive_torque():
    assert laws.hip_pitch_torque(0.2, 0.1, 0.0, 300.0, 10.0, 0.5, 50.0) > 0.0
    assert laws.hip_pitch_torque(0.0, 0.1, 0.0, 300.0, 10.0, 0.5, 50.0) < 0.0


def test_hip_target_is_clamped_to_the_limit():
    # Target 0.8 clamped to 0.5: 300 (0.5 - 0.4) = 30, not 300 (0.8 - 0.4) = 120.
    assert laws.hip_pitch_torque(0.8, 0.4, 0.0, 300.0, 10.0, 0.5, 50.0) == pytest.approx(30.0)
    assert laws.hip_pitch_torque(-0.8, -0.4, 0.0, 300.0, 10.0, 0.5, 50.0) == pytest.approx(
        -30.0)


def test_hip_limit_avoidance_past_the_limit():
    # PD: 300 (0.5 - 0.6) = -30; spring: -50 (0.6 - 0.5) = -5.
    assert laws.hip_pitch_torque(0.5, 0.6, 0.0, 300.0, 0.0, 0.5, 50.0) == pytest.approx(-35.0)
    assert laws.hip_pitch_torque(-0.5, -0.6, 0.0, 300.0, 0.0, 0.5, 50.0) == pytest.approx(35.0)
    # Disabled spring: PD only.
    assert laws.hip_pitch_torque(0.5, 0.6, 0.0, 300.0, 0.0, 0.5, 0.0) == pytest.approx(-30.0)


def test_knee_torque_eq_5_5_corrected():
    # 20 (0.4 - 0.3) - 0.5 (-0.5) = 2 + 0.25
    assert laws.knee_torque(0.4, 0.3, -0.5, 20.0, 0.5, 0.8, 50.0) == pytest.approx(2.25)


def test_knee_target_is_clamped_to_flexion_range():
    # Negative target clamped to 0: 20 (0 - 0.1) = -2.
    assert laws.knee_torque(-0.3, 0.1, 0.0, 20.0, 0.5, 0.8, 50.0) == pytest.approx(-2.0)
    # Target 1.2 clamped to 0.8: 20 (0.8 - 0.7) = 2.
    assert laws.knee_torque(1.2, 0.7, 0.0, 20.0, 0.5, 0.8, 50.0) == pytest.approx(2.0)


def test_knee_limit_avoidance_on_hyperextension_and_overflexion():
    # Angle -0.1: PD 20 (0 - (-0.1)) = 2, spring -50 (-0.1 - 0) = 5.
    assert laws.knee_torque(0.0, -0.1, 0.0, 20.0, 0.0, 0.8, 50.0) == pytest.approx(7.0)
    # Angle 0.9 past 0.8: PD 20 (0.8 - 0.9) = -2, spring -50 (0.1) = -5.
    assert laws.knee_torque(0.8, 0.9, 0.0, 20.0, 0.0, 0.8, 50.0) == pytest.approx(-7.0)


def test_limit_avoidance_is_zero_inside_the_range():
    assert laws.limit_avoidance_torque(0.3, -0.5, 0.5, 50.0) == 0.0
    assert laws.limit_avoidance_torque(0.5, -0.5, 0.5, 50.0) == 0.0


def test_level_foot_target_eq_5_11_rep103():
    # -(0.1 + (-0.3) + 0.5)
    assert laws.level_foot_ankle_target(0.1, -0.3, 0.5) == pytest.approx(-0.3)


def test_level_foot_target_makes_foot_pitch_zero():
    trunk, hip, knee = 0.07, -0.25, 0.41
    ankle = laws.level_foot_ankle_target(trunk, hip, knee)
    assert trunk + hip + knee + ankle == pytest.approx(0.0, abs=1e-15)


def test_ankle_joint_torque_eq_5_10_first_line():
    # target -(0.1 - 0.3 + 0.5) = -0.3; 50 (-0.3 - (-0.2)) - 1 * 0.4 = -5 - 0.4
    assert laws.ankle_joint_torque(-0.2, 0.4, 0.1, -0.3, 0.5, 50.0, 1.0) == pytest.approx(-5.4)


def test_ankle_joint_torque_turns_a_toe_up_foot_down():
    # Foot pitch trunk + hip + knee + ankle = -0.1 < 0 (toe up): torque must be toe-down (> 0).
    assert laws.ankle_joint_torque(-0.1, 0.0, 0.0, 0.0, 0.0, 50.0, 1.0) > 0.0


def test_ankle_trunk_torque_eq_5_10_second_line_with_derived_sign():
    # +25 * 0.1 + 1 * 0.2
    assert laws.ankle_trunk_torque(0.1, 0.2, 25.0, 1.0) == pytest.approx(2.7)
    assert laws.ankle_trunk_torque(-0.1, -0.2, 25.0, 1.0) == pytest.approx(-2.7)


def test_trunk_term_is_the_reaction_of_the_thesis_term():
    thesis_term = 25.0 * (0.0 - 0.1) + 1.0 * (0.0 - 0.2)
    assert laws.TRUNK_TERM_SIGN == -1.0
    assert laws.ankle_trunk_torque(0.1, 0.2, 25.0, 1.0) == pytest.approx(-thesis_term)


def test_lateral_pd_eq_5_13_5_14():
    # 200 (0 - 0.02) + 2 (0 - (-0.1)) = -4 + 0.2
    assert laws.lateral_pd_torque(0.02, -0.1, 200.0, 2.0) == pytest.approx(-3.8)
    # 100 (0 - (-0.03)) + 1 (0 - 0.5) = 3 - 0.5
    assert laws.lateral_pd_torque(-0.03, 0.5, 100.0, 1.0) == pytest.approx(2.5)


def test_saturate_and_clamp():
    assert laws.saturate(12.0, 10.0) == 10.0
    assert laws.saturate(-12.0, 10.0) == -10.0
    assert laws.saturate(3.0, 10.0) == 3.0
    assert laws.clamp(-0.1, 0.0, 0.8) == 0.0
    assert laws.clamp(0.9, 0.0, 0.8) == 0.8
    assert laws.clamp(0.4, 0.0, 0.8) == 0.4


def test_slope_flexion_bends_hip_and_knee_uphill_and_the_knee_downhill():
    # 0.2 rad upslope (ground_pitch < 0: toe up): hip 0.1 -> 0.1 - 1.0 * 0.2, knee 0.3 + 1.5 * 0.2
    assert laws.slope_flexion_targets(0.1, 0.3, -0.2, 1.0, 1.5, 2.0) == pytest.approx((-0.1, 0.6))
    # 0.2 rad downslope: the hip as it is, knee 0.3 + 2.0 * 0.2; the uphill gains do nothing
    assert laws.slope_flexion_targets(0.1, 0.3, 0.2, 1.0, 1.5, 2.0) == pytest.approx((0.1, 0.7))
    assert laws.slope_flexion_targets(0.1, 0.3, 0.2, 1.0, 1.5, 0.0) == (0.1, 0.3)
    # level ground leaves the CPG targets alone
    assert laws.slope_flexion_targets(0.1, 0.3, 0.0, 1.0, 1.5, 2.0) == (0.1, 0.3)
    # gains of 0 are the thesis
    assert laws.slope_flexion_targets(0.1, 0.3, -0.2, 0.0, 0.0, 0.0) == (0.1, 0.3)


def test_heading_error_wraps_and_is_clamped():
    assert laws.heading_error(0.1, 0.0) == pytest.approx(0.1)
    assert laws.heading_error(-0.1, 0.2) == pytest.approx(-0.3)
    # across +-pi: 3.1 rad and -3.1 rad are 0.083 rad apart, not 6.2
    assert laws.heading_error(-3.1, 3.1) == pytest.approx(2 * math.pi - 6.2)
    assert laws.heading_error(2.0, 0.0) == laws.HEADING_ERROR_LIMIT
    assert laws.heading_error(-2.0, 0.0) == -laws.HEADING_ERROR_LIMIT


def test_heading_hip_offsets_move_the_legs_oppositely():
    # turned right (error < 0): the left leg's pattern forward (hip target down), the right back
    left, right = laws.heading_hip_offsets(-0.2, 0.5)
    assert left == pytest.approx(-0.1) and right == pytest.approx(0.1)
    assert laws.heading_hip_offsets(0.3, 0.0) == (0.0, -0.0)
