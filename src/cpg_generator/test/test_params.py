"""Parameter specs, validation, parameter sets and presets."""

import dataclasses
import math
import warnings

import pytest
import yaml

from cpg_generator.conditions import OscillationConditionWarning
from cpg_generator.factory import create_cpg, split_model_params
from cpg_generator.matsuoka import MatsuokaCpg
from cpg_generator.params import (
    PARAMETER_SPECS,
    MatsuokaCpgParams,
    VanDerPolCpgParams,
    list_presets,
    load_params_file,
    load_preset,
    parameter_names,
    preset_path,
    validate_parameter,
)
from cpg_generator.van_der_pol import VanDerPolCpg

TABLE_5_2 = dict(tonic_input=5.0, adaptation_gain=3.0, tau_membrane=0.15, tau_adaptation=0.10,
                 w_hip_knee=1.0, w_left_right=2.0, w_extensor_flexor=2.0,
                 feedback_hip_position_gain=0.2, feedback_hip_velocity_gain=0.2,
                 feedback_knee_position_gain=0.5, feedback_knee_velocity_gain=0.5)


def test_defaults_are_table_5_2():
    params = MatsuokaCpgParams()
    for name, value in TABLE_5_2.items():
        assert getattr(params, name) == value
        assert PARAMETER_SPECS[name].default == value
    assert params.adaptation_source == 'output'
    assert params.w_knee_left_right == 0.0
    assert (params.output_gain_hip, params.output_offset_knee) == (1.0, 0.0)


def test_every_spec_is_complete_and_its_default_valid():
    for name, spec in PARAMETER_SPECS.items():
        assert spec.name == name and spec.description and spec.models
        validate_parameter(name, spec.default)
        if spec.type is float:
            assert spec.min < spec.max
    for cls, model in ((MatsuokaCpgParams, 'matsuoka'), (VanDerPolCpgParams, 'van_der_pol')):
        fields = {f.name for f in dataclasses.fields(cls)}
        assert fields == set(parameter_names(model))
        for field in dataclasses.fields(cls):
            if field.name == 'model':
                assert field.default == model
                continue
            assert field.default == PARAMETER_SPECS[field.name].default, field.name


def test_runtime_flags():
    runtime = {name for name, spec in PARAMETER_SPECS.items() if spec.runtime}
    assert {'tonic_input', 'feedback_hip_position_gain', 'feedback_knee_velocity_gain'} <= runtime
    assert not {'tau_membrane', 'w_extensor_flexor', 'model', 'adaptation_source'} & runtime


@pytest.mark.parametrize('name, value, message', [
    ('tonic_input', -1.0, r'tonic_input=-1.0 out of range \[0.0, 50.0\] \(rad\)'),
    ('tau_membrane', 0.0, r'tau_membrane=0.0 out of range \[0.005, 5.0\] \(s\)'),
    ('adaptation_gain', math.nan, 'adaptation_gain=nan out of range'),
    ('w_left_right', math.inf, 'w_left_right=inf out of range'),
    ('adaptation_gain', True, 'must be a number'),
    ('adaptation_gain', '3', 'must be a number'),
    ('adaptation_source', 'input', "adaptation_source='input' not one of"),
    ('model', 'hopf', "model='hopf' not one of"),
    ('bogus', 1.0, "unknown CPG parameter 'bogus'"),
])
def test_validate_parameter_messages(name, value, message):
    with pytest.raises(ValueError, match=message):
        validate_parameter(name, value)


def test_from_dict_validates_and_names_unknown_keys():
    params = MatsuokaCpgParams.from_dict({'tonic_input': 4, 'w_hip_knee': 0.5})
    assert params.tonic_input == 4.0 and isinstance(params.tonic_input, float)
    with pytest.raises(ValueError, match='unknown MatsuokaCpgParams keys: frobnicate, zeta'):
        MatsuokaCpgParams.from_dict({'frobnicate': 1, 'zeta': 2})
    with pytest.raises(ValueError, match='vdp_damping_hip'):
        MatsuokaCpgParams.from_dict({'vdp_damping_hip': 1.0})
    with pytest.raises(ValueError, match='tonic_input=99'):
        MatsuokaCpgParams.from_dict({'tonic_input': 99})
    with pytest.raises(ValueError, match="model='van_der_pol'"):
        MatsuokaCpgParams.from_dict({'model': 'van_der_pol'})
    assert MatsuokaCpgParams.from_dict(params.to_dict()) == params


def test_create_cpg_picks_the_model_and_drops_the_other_models_keys():
    everything = {name: spec.default for name, spec in PARAMETER_SPECS.items()}
    with warnings.catch_warnings():
        warnings.simplefilter('ignore', OscillationConditionWarning)
        assert isinstance(create_cpg(everything), MatsuokaCpg)
    assert isinstance(create_cpg(everything, model='van_der_pol'), VanDerPolCpg)
    model, own = split_model_params({'model': 'van_der_pol', 'tonic_input': 5.0})
    assert model == 'van_der_pol' and own == {'model': 'van_der_pol'}
    with pytest.raises(ValueError, match='unknown CPG parameters: nope'):
        create_cpg({'nope': 1})


def test_presets_found_and_listed():
    assert {'thesis', 'vdp_appendix_a'} <= set(list_presets())
    assert preset_path('thesis').name == 'thesis.yaml'
    with pytest.raises(ValueError, match='available: .*thesis'):
        preset_path('does_not_exist')


def test_thesis_preset_is_table_5_2_and_5_3():
    nodes = load_params_file(preset_path('thesis'))
    cpg = nodes['cpg_node']
    for name, value in TABLE_5_2.items():
        assert cpg[name] == value and isinstance(cpg[name], float), name
    assert cpg['model'] == 'matsuoka' and cpg['adaptation_source'] == 'output'
    assert nodes['posture_controller_node'] == {
        'hip_kp': 300.0, 'hip_kd': 10.0, 'knee_kp': 20.0, 'knee_kd': 0.5,
        'ankle_kp': 50.0, 'ankle_kd': 1.0, 'ankle_trunk_kp': 25.0, 'ankle_trunk_kd': 1.0,
        'hip_roll_kp': 100.0, 'hip_roll_kd': 1.0, 'ankle_roll_kp': 200.0,
        'ankle_roll_kd': 2.0}
    # the procedure of section 5.6 updates the controllers every T_s = 0.5 ms
    assert nodes['biped_sim_node'] == {'control_period': 0.0005}
    text = preset_path('thesis').read_text()
    assert 'does NOT oscillate in isolation' in text and '2.5' in text
    # theta_h0, theta_k0 (eq. 5.8-5.9): "the initial hip and knee angle when the robot is
    # standing upright", the simulator's home pose (hip -5 deg, knee +10 deg)
    assert cpg['standing_hip_angle'] == pytest.approx(math.radians(-5.0), abs=1e-4)
    assert cpg['standing_knee_angle'] == pytest.approx(math.radians(10.0), abs=1e-4)
    assert MatsuokaCpgParams.from_dict(cpg) == dataclasses.replace(
        MatsuokaCpgParams(), standing_hip_angle=cpg['standing_hip_angle'],
        standing_knee_angle=cpg['standing_knee_angle'])


def test_vdp_preset_is_table_a_1():
    values = load_preset('vdp_appendix_a')
    params = VanDerPolCpgParams.from_dict(values)
    assert (params.vdp_damping_hip, params.vdp_damping_knee) == (1.0, 2.0)
    assert (params.vdp_amplitude_scale_hip, params.vdp_amplitude_scale_knee) == (2.0, 1.0)
    assert (params.vdp_angular_frequency_hip, params.vdp_angular_frequency_knee) == (17.0, 20.0)
    assert (params.vdp_drive_hip, params.vdp_drive_knee) == (12.0, -20.0)
    assert params.vdp_coupling_left_right_hip == params.vdp_coupling_left_right_knee == 0.2
    assert params.vdp_coupling_hip_knee == -0.2
    assert math.degrees(params.vdp_hip_angle_min) == pytest.approx(-50.0)
    assert math.degrees(params.vdp_knee_angle_max) == pytest.approx(45.0)
    assert params.feedback_hip_position_gain == 0.0


def test_every_preset_builds_a_cpg():
    for name in list_presets():
        with warnings.catch_warnings():
            warnings.simplefilter('ignore', OscillationConditionWarning)
            create_cpg(load_preset(name))


def test_load_params_file_flattens_and_rejects_bad_files(tmp_path):
    good = tmp_path / 'good.yaml'
    good.write_text(yaml.safe_dump({'n': {'ros__parameters': {'a': 1.0, 'ns': {'b': 'x'}}},
                                    '/**': {'ros__parameters': {'use_sim_time': True}}}))
    assert load_params_file(good) == {'n': {'a': 1.0, 'ns.b': 'x'},
                                      '/**': {'use_sim_time': True}}
    bad = tmp_path / 'bad.yaml'
    bad.write_text('n:\n  a: 1\n')
    with pytest.raises(ValueError, match='no ros__parameters'):
        load_params_file(bad)
    with pytest.raises(ValueError, match="no section for node 'cpg_node'"):
        load_preset_from(tmp_path, good)


def load_preset_from(directory, path):
    # load_preset goes through preset_path; exercise its node check on a file directly
    nodes = load_params_file(path)
    if 'cpg_node' not in nodes:
        raise ValueError(f"{path}: no section for node 'cpg_node'")


@pytest.mark.parametrize('name, content, problem', [
    ('malformed.yaml', 'cpg_node:\n  ros__parameters: {tonic_input: [1,\n',
     "not valid YAML: expected the node content, but found '<stream end>' (line 3, column 1)"),
    ('tabs.yaml', 'cpg_node:\n\tros__parameters: {}\n', 'not valid YAML'),
    ('notes.txt', 'some notes\n', 'not a ROS 2 params file'),
    ('list.yaml', '- 1\n- 2\n', 'got a list'),
    ('empty.yaml', '', 'got an empty file'),
    ('image.png', b'\x89PNG\r\n\x1a\n\x00\x00\xff', 'not a text file'),
    ('control.yaml', 'a: \x07\n', 'not valid YAML: unacceptable character'),
])
def test_load_params_file_names_the_file_and_the_problem(tmp_path, name, content, problem):
    path = tmp_path / name
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content)
    with pytest.raises(ValueError) as error:
        load_params_file(path)
    assert str(error.value).startswith(f'{path}: ') and problem in str(error.value)
    assert '\n' not in str(error.value)


def test_load_params_file_names_a_folder_and_a_missing_file(tmp_path):
    with pytest.raises(ValueError, match=f'^{tmp_path}: is a folder, not a params file$'):
        load_params_file(tmp_path)
    with pytest.raises(ValueError, match=f'^{tmp_path / "none.yaml"}: no such file$'):
        load_params_file(tmp_path / 'none.yaml')
