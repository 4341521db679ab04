"""Parameter table, validation and live changes."""

import dataclasses
import math
import sys
from pathlib import Path

import pytest

try:
    import posture_controller  # noqa: F401
except ImportError:  # source checkout without the package installed
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from posture_controller import (  # noqa: E402
    PARAMETER_SPECS, SPECS_BY_NAME, PostureController, PostureControllerParams,
    validate_parameter,
)
from posture_controller.parameters import SLOPE_TERMS, slope_term_ablations  # noqa: E402

TABLE_5_3 = {
    'hip_kp': 300.0, 'hip_kd': 10.0, 'knee_kp': 20.0, 'knee_kd': 0.5,
    'ankle_kp': 50.0, 'ankle_kd': 1.0, 'ankle_trunk_kp': 25.0, 'ankle_trunk_kd': 1.0,
    'hip_roll_kp': 100.0, 'hip_roll_kd': 1.0, 'ankle_roll_kp': 200.0, 'ankle_roll_kd': 2.0,
}


def test_table_5_3_defaults():
    for name, value in TABLE_5_3.items():
        assert SPECS_BY_NAME[name].default == value, name


def test_joint_limit_and_torque_limit_defaults():
    assert SPECS_BY_NAME['hip_limit'].default == pytest.approx(math.radians(30.0))
    assert SPECS_BY_NAME['knee_limit'].default == pytest.approx(math.radians(50.0))
    limits = {name: SPECS_BY_NAME[name].default for name in (
        'hip_torque_limit', 'knee_torque_limit', 'ankle_torque_limit',
        'hip_roll_torque_limit', 'ankle_roll_torque_limit')}
    assert limits == {'hip_torque_limit': 10.0, 'knee_torque_limit': 10.0,
                      'ankle_torque_limit': 5.0, 'hip_roll_torque_limit': 10.0,
                      'ankle_roll_torque_limit': 5.0}


def test_specs_are_complete_and_consistent():
    names = [spec.name for spec in PARAMETER_SPECS]
    assert len(names) == len(set(names))
    assert names == [field.name for field in dataclasses.fields(PostureControllerParams)]
    defaults = PostureControllerParams()
    for spec in PARAMETER_SPECS:
        assert spec.type is float
        assert spec.min <= spec.default <= spec.max, spec.name
        assert spec.unit and spec.description, spec.name
        assert getattr(defaults, spec.name) == spec.default


def test_validate_message_names_value_range_and_unit():
    with pytest.raises(ValueError) as error:
        validate_parameter('hip_kp', -1.0)
    assert str(error.value) == 'hip_kp=-1.0 out of range [0.0, 10000.0] (N m/rad)'
    with pytest.raises(ValueError, match=r'knee_limit=nan out of range \[0.01, 2.6\] \(rad\)'):
        validate_parameter('knee_limit', math.nan)


@pytest.mark.parametrize('value', [True, 'abc', None, [1.0]])
def test_validate_rejects_non_numbers(value):
    with pytest.raises(ValueError, match='ankle_kp=.* is not a number'):
        validate_parameter('ankle_kp', value)


def test_validate_accepts_ints_and_bounds():
    assert validate_parameter('hip_kp', 5) == 5.0
    assert isinstance(validate_parameter('hip_kp', 5), float)
    assert validate_parameter('hip_kp', 0.0) == 0.0
    assert validate_parameter('hip_kp', 10000.0) == 10000.0


def test_validate_unknown_name():
    with pytest.raises(ValueError, match="unknown posture_controller parameter 'hip_gain'"):
        validate_parameter('hip_gain', 1.0)


def test_from_dict_overrides_and_names_unknown_keys():
    params = PostureControllerParams.from_dict({'hip_kp': 150.0})
    assert params.hip_kp == 150.0 and params.knee_kp == 20.0
    with pytest.raises(ValueError, match='ankle_gain, bogus'):
        PostureControllerParams.from_dict({'bogus': 1.0, 'ankle_gain': 2.0, 'hip_kp': 1.0})


def test_stance_threshold_cross_constraint():
    with pytest.raises(ValueError, match='stance_threshold_off=8.0'):
        PostureControllerParams(stance_threshold_on=5.0, stance_threshold_off=8.0)


def test_params_are_immutable_and_replace_validates():
    params = PostureControllerParams()
    with pytest.raises(dataclasses.FrozenInstanceError):
        params.hip_kp = 1.0
    assert params.replace(knee_kd=0.7).knee_kd == 0.7
    with pytest.raises(ValueError, match='knee_kd=-0.7'):
        params.replace(knee_kd=-0.7)
    assert params.to_dict()['ankle_roll_kd'] == 2.0


def test_set_parameter_changes_the_output_live():
    controller = PostureController()
    q, dq = [0.0] * 10, [0.0] * 10
    q[0] = 0.01  # l_hip_roll
    before = controller.compute(q, dq, [0.0, 0.0, 0.0, 0.0], 0.0, 0.0, 0.0, 0.0)[0]
    assert before == pytest.approx(-1.0)  # -100 * 0.01
    assert controller.set_parameter('hip_roll_kp', 50) == 50.0
    after = controller.compute(q, dq, [0.0, 0.0, 0.0, 0.0], 0.0, 0.0, 0.0, 0.0)[0]
    assert after == pytest.approx(-0.5)
    assert controller.params.hip_roll_kp == 50.0


def test_set_parameter_rejects_and_keeps_old_value():
    controller = PostureController()
    with pytest.raises(ValueError, match='hip_roll_kp=-5.0'):
        controller.set_parameter('hip_roll_kp', -5.0)
    with pytest.raises(ValueError, match='stance_threshold_off=50.0'):
        controller.set_parameter('stance_threshold_off', 50.0)
    with pytest.raises(ValueError, match='unknown'):
        controller.set_parameter('nope', 1.0)
    assert controller.params == PostureControllerParams()


def test_set_parameter_updates_torque_limits_and_stance_thresholds():
    controller = PostureController()
    controller.set_parameter('ankle_torque_limit', 2.0)
    assert controller.torque_limits[[3, 8]].tolist() == [2.0, 2.0]
    controller.set_parameter('stance_threshold_on', 30.0)
    controller.compute([0.0] * 10, [0.0] * 10, [0.0] * 4, 0.0, 0.0, 20.0, 40.0)
    assert (controller.left_in_stance, controller.right_in_stance) == (False, True)


def test_slope_term_ablations_turn_off_each_term_that_is_on_then_all_of_them():
    every = {n: 0.5 for names in SLOPE_TERMS.values() for n in names}
    cases = slope_term_ablations(every)
    assert [label for label, _ in cases] == (
        [f'without {term}' for term in SLOPE_TERMS] + ['without all of them'])
    assert set(cases[-1][1]) == set(every)
    # a term already off (0, or absent with its default 0) has no run of its own
    two = {'heading_gain': 0.3, 'slope_lean_gain': 0.1, 'uphill_knee_flexion_gain': 0.0}
    assert slope_term_ablations(two) == [
        ('without heading hold', ('heading_gain',)), ('without slope lean', ('slope_lean_gain',)),
        ('without all of them', ('heading_gain', 'slope_lean_gain'))]
    assert slope_term_ablations({'heading_gain': 0.3}) == [
        ('without heading hold', ('heading_gain',))]
    assert slope_term_ablations({}) == []
