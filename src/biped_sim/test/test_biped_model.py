"""The MJCF robot: Table 5.1 read back from the compiled model, axes, ranges, keyframe."""

import math

import mujoco
import numpy as np
import pytest

from biped_sim import JOINT_NAMES, BipedSim, models_dir, scene_path

# Table 5.1 of the thesis: mass (kg), (Ixx, Iyy, Izz) (kg m^2).
TABLE_5_1 = {
    'trunk': (1.000, (0.500, 0.050, 0.500)),
    'thigh': (0.400, (0.005, 0.005, 0.0001)),
    'shank': (0.400, (0.005, 0.005, 0.0001)),
    'foot': (0.100, (0.001, 0.001, 0.000075)),
}
HOLD_KP = np.array([50.0, 50.0, 50.0, 20.0, 20.0] * 2)
HOLD_KD = np.array([1.0, 1.0, 1.0, 0.5, 0.5] * 2)


@pytest.fixture(scope='module')
def sim():
    return BipedSim()


def test_scene_holds_home_in_plain_mujoco_without_warnings():
    """scene.xml as a user opens it (native sole contact): 2 s under a holding PD."""
    model = mujoco.MjModel.from_xml_path(str(scene_path()))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key('home').id)
    home = data.qpos[7:].copy()
    start = data.qpos[:3].copy()
    for _ in range(int(2.0 / model.opt.timestep)):
        data.ctrl[:] = HOLD_KP * (home - data.qpos[7:]) - HOLD_KD * data.qvel[6:]
        mujoco.mj_step(model, data)
    assert [w.number for w in data.warning] == [0] * len(data.warning)
    assert np.abs(data.qpos[:3] - start).max() < 2e-3
    assert data.sensor('l_foot_touch').data[0] > 5.0
    assert data.sensor('r_foot_touch').data[0] > 5.0


def test_total_mass_and_each_link_equal_table_5_1(sim):
    model = sim.model
    assert mujoco.mj_getTotalmass(model) == pytest.approx(2.8, abs=1e-12)
    assert model.nbody == 8  # world + seven links: no connector bodies
    for body in range(1, model.nbody):
        name = model.body(body).name
        link = name if name == 'trunk' else name[2:]
        mass, inertia = TABLE_5_1[link]
        assert model.body_mass[body] == pytest.approx(mass, rel=1e-12), name
        np.testing.assert_allclose(model.body_inertia[body], inertia, rtol=1e-9, err_msg=name)
        # Principal axes along the link frame: Ixx is about the link's x axis.
        np.testing.assert_allclose(np.abs(model.body_iquat[body]), [1, 0, 0, 0], atol=1e-12)


def test_link_lengths_follow_table_5_1(sim):
    model = sim.model
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)  # qpos0: straight legs
    for side in 'lr':
        hip = data.xanchor[model.joint(f'{side}_hip_pitch').id]
        knee = data.xanchor[model.joint(f'{side}_knee').id]
        ankle = data.xanchor[model.joint(f'{side}_ankle_pitch').id]
        assert np.linalg.norm(knee - hip) == pytest.approx(0.08)
        assert np.linalg.norm(ankle - knee) == pytest.approx(0.08)
        corners = [data.site(f'{side}_foot_contact_{c}').xpos for c in ('fl', 'fr', 'bl', 'br')]
        assert corners[0][0] - corners[2][0] == pytest.approx(0.075)
    # Trunk 0.12 m: its box spans 0.06 m either side of the CoM, hips at its lower end.
    trunk_geom = model.body_geomadr[model.body('trunk').id]
    assert 2 * model.geom_size[trunk_geom][2] == pytest.approx(0.12)
    assert model.body_pos[model.body('l_thigh').id][2] == pytest.approx(-0.06)
    assert model.geom_size[model.geom('l_sole').id][0] * 2 == pytest.approx(0.075)


def test_joint_names_axes_ranges_and_torque_limits(sim):
    model = sim.model
    ranges = {'hip_roll': 20.0, 'hip_pitch': 30.0, 'ankle_pitch': 45.0, 'ankle_roll': 20.0}
    for index, name in enumerate(JOINT_NAMES):
        joint = model.joint(name)
        kind = name[2:]
        axis = [1, 0, 0] if kind.endswith('roll') else [0, 1, 0]
        np.testing.assert_allclose(joint.axis, axis, err_msg=name)
        assert model.jnt_limited[joint.id]
        if kind == 'knee':
            np.testing.assert_allclose(joint.range, [0.0, math.radians(50)], atol=1e-4)
        else:
            limit = math.radians(ranges[kind])
            np.testing.assert_allclose(joint.range, [-limit, limit], atol=1e-4, err_msg=name)
        assert model.actuator(index).name == name
        assert model.actuator_trnid[index, 0] == joint.id
        expected_limit = 5.0 if 'ankle' in name else 10.0
        np.testing.assert_allclose(model.actuator_ctrlrange[index],
                                   [-expected_limit, expected_limit])


def _pose(model, **angles):
    data = mujoco.MjData(model)
    for name, value in angles.items():
        data.qpos[model.joint(name).qposadr[0]] = value
    mujoco.mj_kinematics(model, data)
    return data


def test_joint_signs_follow_rep_103(sim):
    """Positive hip pitch swings the thigh back, knee > 0 flexes, ankle > 0 is toe down."""
    model = sim.model
    hip = _pose(model, l_hip_pitch=0.3)
    knee_x = hip.xpos[model.body('l_shank').id][0]
    assert knee_x < -0.02  # thigh swung backward
    knee = _pose(model, l_knee=0.5)
    assert knee.xpos[model.body('l_foot').id][0] < -0.03  # shank rotates backward
    ankle = _pose(model, l_ankle_pitch=0.3)
    toe = ankle.site('l_foot_contact_fl').xpos[2]
    heel = ankle.site('l_foot_contact_bl').xpos[2]
    assert toe < heel  # toe down
    roll = _pose(model, l_hip_roll=0.2)
    assert roll.xpos[model.body('l_foot').id][1] > 0.04 + 0.02  # right-handed about +x


def test_sole_is_level_when_pitch_angles_sum_to_zero(sim):
    data = _pose(sim.model, l_hip_pitch=-0.3, l_knee=0.7, l_ankle_pitch=-0.4)
    heights = [data.site(f'l_foot_contact_{c}').xpos[2] for c in ('fl', 'fr', 'bl', 'br')]
    assert max(heights) - min(heights) < 1e-12


def test_home_keyframe_stands_upright_feet_level_knee_off_limit(sim):
    model = sim.model
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key('home').id)
    mujoco.mj_kinematics(model, data)
    np.testing.assert_allclose(data.qpos[3:7], [1, 0, 0, 0])
    knee = data.qpos[model.joint('l_knee').qposadr[0]]
    assert 0.05 < knee < math.radians(50) - 0.05
    corners = np.array([data.site(f'{s}_foot_contact_{c}').xpos for s in 'lr'
                        for c in ('fl', 'fr', 'bl', 'br')])
    # Soles level, at the static sinkage m g / k of the thesis' ground.
    assert np.ptp(corners[:, 2]) < 1e-4
    assert corners[:, 2].mean() == pytest.approx(-2.8 * 9.81 / 40000, abs=5e-5)
    # Ankles straight below the hips.
    hip = data.xanchor[model.joint('l_hip_pitch').id]
    ankle = data.xanchor[model.joint('l_ankle_pitch').id]
    assert abs(hip[0] - ankle[0]) < 1e-4


def test_imu_sensors_on_the_trunk_site(sim):
    model = sim.model
    site = model.site('imu').id
    assert model.site_bodyid[site] == model.body('trunk').id
    kinds = {int(model.sensor(name).type[0]) for name in
             ('imu_orientation', 'imu_gyro', 'imu_accelerometer')}
    assert kinds == {int(mujoco.mjtSensor.mjSENS_FRAMEQUAT), int(mujoco.mjtSensor.mjSENS_GYRO),
                     int(mujoco.mjtSensor.mjSENS_ACCELEROMETER)}
    assert (models_dir() / 'biped.xml').is_file()
