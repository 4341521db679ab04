"""BipedSim: stepping contract, standing, falling, ground model, push, sensors, errors."""

import math

import mujoco
import numpy as np
import pytest

from biped_sim import (JOINT_NAMES, BipedSim, GroundContactParams, SimulationDiverged,
                       TerrainSpec)

HOLD_KP = np.array([50.0, 50.0, 50.0, 20.0, 20.0] * 2)
HOLD_KD = np.array([1.0, 1.0, 1.0, 0.5, 0.5] * 2)
MASS = 2.8
GRAVITY = 9.81
STIFFNESS = 40000.0
DAMPING = 100.0


def hold(sim, seconds, target=None):
    """Run a holding PD to ``target`` (home pose by default) for ``seconds``."""
    if target is None:
        target = sim.joint_positions.copy()
    torques = np.zeros(len(JOINT_NAMES))
    for _ in range(int(round(seconds / sim.control_period))):
        np.subtract(target, sim.joint_positions, out=torques)
        torques *= HOLD_KP
        torques -= HOLD_KD * sim.joint_velocities
        sim.step(torques)
    return target


def all_warnings(sim):
    return [w.number for w in sim.data.warning]


def test_home_pose_stands_for_two_seconds_under_holding_pd_without_warnings():
    sim = BipedSim()
    start = sim.trunk_position.copy()
    hold(sim, 2.0)
    assert sim.fall_status() == (False, '')
    assert all_warnings(sim) == [0] * len(sim.data.warning)
    assert np.abs(sim.trunk_position - start).max() < 1e-3
    tilt = 2 * math.asin(min(1.0, np.linalg.norm(sim.imu_orientation[:3])))
    assert tilt < math.radians(1.0)


def test_zero_torque_falls_and_fall_status_reports_it():
    sim = BipedSim()
    assert sim.fall_status()[0] is False
    zero = np.zeros(10)
    fallen, reason = False, ''
    for _ in range(3000):
        sim.step(zero)
        fallen, reason = sim.fall_status()
        if fallen:
            break
    assert fallen
    assert 'trunk' in reason
    assert sim.time_ns < 3_000_000_000


@pytest.mark.parametrize('ground_model, points_sharing', [('total', 8), ('per_point', 1)])
def test_static_sinkage_matches_m_g_over_k(ground_model, points_sharing):
    """'total': the thesis' k under both soles (0.69 mm); 'per_point': k at each of the 8
    sole corners, eight times stiffer (0.086 mm)."""
    sim = BipedSim(ground=GroundContactParams(model=ground_model))
    assert sim.ground.point_stiffness == STIFFNESS / points_sharing
    hold(sim, 1.0)
    depths = sim.ground.depths(0) + sim.ground.depths(1)
    expected = MASS * GRAVITY / (STIFFNESS * 8 / points_sharing)
    assert np.mean(depths) == pytest.approx(expected, rel=0.10)
    assert all(sim.ground.touching(0) + sim.ground.touching(1))
    # The feet carry the weight, each about half.
    total = sim.left_foot_wrench[2] + sim.right_foot_wrench[2]
    assert total == pytest.approx(MASS * GRAVITY, rel=0.01)
    assert sim.left_foot_wrench[2] == pytest.approx(sim.right_foot_wrench[2], rel=0.01)


def test_vertical_bounce_frequency_and_damping_match_the_spring_damper():
    """Perturb the standing robot vertically: it rings at sqrt(k/m), damping b/(2 sqrt(k m))."""
    sim = BipedSim(control_period=0.0005)
    target = hold(sim, 1.0)
    rest = sim.trunk_position[2]
    sim.data.qvel[2] = -0.02  # whole robot moving down at 2 cm/s
    heights, times = [], []
    torques = np.zeros(10)
    for _ in range(300):
        np.subtract(target, sim.joint_positions, out=torques)
        torques *= HOLD_KP
        torques -= HOLD_KD * sim.joint_velocities
        sim.step(torques)
        heights.append(sim.trunk_position[2] - rest)
        times.append(sim.time_ns * 1e-9)
    heights = np.array(heights)
    times = np.array(times)
    upward = [times[i] - heights[i] * (times[i + 1] - times[i]) / (heights[i + 1] - heights[i])
              for i in range(len(heights) - 1) if heights[i] < 0.0 <= heights[i + 1]]
    assert len(upward) >= 3
    omega = 2 * math.pi / np.diff(upward).mean()
    natural = math.sqrt(STIFFNESS / MASS)  # 119.5 rad/s
    zeta = DAMPING / (2 * math.sqrt(STIFFNESS * MASS))
    assert omega == pytest.approx(natural * math.sqrt(1 - zeta ** 2), rel=0.05)
    peaks = [heights[i] for i in range(1, len(heights) - 1)
             if heights[i - 1] < heights[i] >= heights[i + 1] and heights[i] > 0]
    decrement = math.log(peaks[0] / peaks[1])
    measured_zeta = decrement / math.sqrt(4 * math.pi ** 2 + decrement ** 2)
    assert measured_zeta == pytest.approx(zeta, rel=0.15)


def _ground_level_push(friction, load_ratio):
    """Horizontal load on the robot equivalent to a force at ground level (no tipping)."""
    sim = BipedSim(ground=GroundContactParams(friction=friction))
    target = hold(sim, 0.3)
    foot = sim.model.body('l_foot').id
    start = sim.data.xpos[foot].copy()
    force = load_ratio * friction * MASS * GRAVITY
    height = sim.trunk_position[2]
    sim.set_trunk_wrench((force, 0.0, 0.0), (0.0, -force * height, 0.0),
                         sim.time_ns + 500_000_000)
    hold(sim, 0.5, target)
    return sim.data.xpos[foot][0] - start[0], force


def test_feet_stick_under_walking_like_tangential_load():
    # Tangential load 0.24 of the weight (walking: about 0.1 to 0.3): only elastic stretch.
    slide, force = _ground_level_push(friction=0.8, load_ratio=0.3)
    stretch = force / 40000.0  # tangential stiffness under both feet
    assert abs(slide) < 3 * stretch < 0.6e-3


def test_feet_slide_past_the_friction_limit():
    slide, _ = _ground_level_push(friction=0.8, load_ratio=1.2)
    assert slide > 0.01


def test_step_rejects_nan_inf_and_wrong_length_without_advancing():
    sim = BipedSim()
    state = sim.data.qpos.copy()
    for bad in ([0.0] * 9, [0.0] * 11, [0.0] * 9 + [math.nan], [math.inf] + [0.0] * 9,
                np.full(10, -math.inf)):
        with pytest.raises(ValueError):
            sim.step(bad)
    assert sim.time_ns == 0
    np.testing.assert_array_equal(sim.data.qpos, state)


@pytest.mark.parametrize('control_period', [0.0005, 0.001, 0.002])
def test_time_ns_advances_by_exactly_the_control_period(control_period):
    sim = BipedSim(control_period=control_period)
    period_ns = round(control_period * 1e9)
    for tick in range(1, 6):
        sim.step(np.zeros(10))
        assert isinstance(sim.time_ns, int)
        assert sim.time_ns == tick * period_ns
    assert sim.data.time == pytest.approx(5 * control_period, abs=1e-12)


def test_bad_construction_parameters_raise_value_error_naming_them():
    cases = [({'control_period': 0.0007}, 'control_period'),
             ({'physics_timestep': 0.0}, 'physics_timestep'),
             ({'torque_limits': [1.0] * 9}, 'torque_limits'),
             ({'torque_limits': [1.0] * 9 + [-1.0]}, 'torque_limits'),
             ({'fall_height': -0.1}, 'fall_height'),
             ({'initial_pose': [0.0, 0.0, -0.2] + [0.0] * 7}, 'initial_pose'),
             ({'terrain': 'level'}, 'terrain')]
    for kwargs, name in cases:
        with pytest.raises(ValueError, match=name):
            BipedSim(**kwargs)


def test_torques_are_clamped_to_the_limits():
    sim = BipedSim(torque_limits=[3.0] * 5 + [4.0] * 5)
    command = np.array([100.0, -100.0, 2.0, 100.0, -100.0] * 2)
    sim.step(command)
    np.testing.assert_allclose(sim.joint_efforts, [3.0, -3.0, 2.0, 3.0, -3.0,
                                                   4.0, -4.0, 2.0, 4.0, -4.0])
    np.testing.assert_allclose(sim.model.actuator_ctrlrange[:, 1], [3.0] * 5 + [4.0] * 5)


def test_imu_at_rest_reads_gravity_reaction_and_agrees_with_ground_truth():
    sim = BipedSim()
    hold(sim, 0.5)
    np.testing.assert_allclose(sim.imu_linear_acceleration, [0, 0, GRAVITY], atol=0.05)
    np.testing.assert_allclose(np.linalg.norm(sim.imu_orientation), 1.0)
    np.testing.assert_allclose(sim.imu_orientation, sim.trunk_orientation, atol=1e-12)
    assert sim.imu_orientation[3] > 0.999  # x, y, z, w: w last
    # Rotate the robot and compare the gyro (trunk frame) with the world angular velocity.
    sim.data.qvel[3:6] = (0.3, -0.2, 0.5)
    sim.step(np.zeros(10))
    x, y, z, w = sim.trunk_orientation
    rotation = np.empty(9)
    mujoco.mju_quat2Mat(rotation, np.array([w, x, y, z]))
    world = rotation.reshape(3, 3) @ sim.imu_angular_velocity
    np.testing.assert_allclose(world, sim.trunk_angular_velocity, atol=1e-9)


def test_foot_wrench_is_in_the_foot_frame_and_zero_in_flight():
    sim = BipedSim()
    hold(sim, 0.5)
    for wrench in (sim.left_foot_wrench, sim.right_foot_wrench):
        assert wrench[2] == pytest.approx(MASS * GRAVITY / 2, rel=0.02)
        # Centre of pressure (about the sole centre) inside the 0.075 x 0.05 m sole.
        assert abs(-wrench[4] / wrench[2]) < 0.0375
        assert abs(wrench[3] / wrench[2]) < 0.025
    sim.data.qpos[2] += 0.5  # lift the robot into the air
    sim.step(np.zeros(10))
    np.testing.assert_array_equal(sim.left_foot_wrench, np.zeros(6))
    np.testing.assert_array_equal(sim.right_foot_wrench, np.zeros(6))


def test_push_delivers_force_times_duration():
    """In flight the only other force is gravity: momentum change = (F + m g) T."""
    sim = BipedSim()
    sim.data.qpos[2] += 1.0
    sim.step(np.zeros(10))
    model, data = sim.model, sim.data
    trunk = model.body('trunk').id

    def momentum():
        mujoco.mj_subtreeVel(model, data)
        return MASS * data.subtree_linvel[trunk].copy()

    before = momentum()
    force = np.array([6.0, -3.0, 2.0])
    sim.apply_push(force, 0.05)
    for _ in range(80):
        sim.step(np.zeros(10))
    after = momentum()
    expected = force * 0.05 + MASS * np.array(model.opt.gravity) * 0.080
    # Tolerance far below one physics step of push (6 N * 0.5 ms = 3e-3 N s); the residue
    # is the O(dt) momentum drift of the Euler integrator while the limbs move.
    np.testing.assert_allclose(after - before, expected, atol=3e-4)
    np.testing.assert_array_equal(data.qfrc_applied, np.zeros(model.nv))


def test_trunk_torque_delivers_angular_impulse():
    """In flight gravity has no moment about the CoM: angular momentum change = tau T."""
    sim = BipedSim()
    sim.data.qpos[2] += 1.0
    sim.step(np.zeros(10))
    model, data = sim.model, sim.data
    trunk = model.body('trunk').id

    def angular_momentum():
        mujoco.mj_subtreeVel(model, data)
        return data.subtree_angmom[trunk].copy()

    before = angular_momentum()
    torque = np.array([0.5, 0.2, -0.3])
    sim.set_trunk_wrench((0.0, 0.0, 0.0), torque, sim.time_ns + 40_000_000)
    for _ in range(60):
        sim.step(np.zeros(10))
    np.testing.assert_allclose(angular_momentum() - before, torque * 0.040, atol=3e-4)


def test_clearing_xfrc_applied_between_steps_changes_nothing():
    """MuJoCo's passive viewer zeroes xfrc_applied at every sync(); the sim must not care."""
    plain = BipedSim()
    synced = BipedSim()
    for sim in (plain, synced):
        sim.apply_push((3.0, 1.0, 0.0), 0.1)
    torques = np.array([0.0, 0.3, -0.2, 0.1, 0.0] * 2)
    for _ in range(300):
        plain.step(torques)
        synced.step(torques)
        synced.data.xfrc_applied[:] = 0.0
    np.testing.assert_array_equal(synced.data.qpos, plain.data.qpos)


def test_reset_restores_keyframe_and_replays_bit_for_bit():
    sim = BipedSim()
    rng = np.random.default_rng(5)
    commands = rng.uniform(-2.0, 2.0, size=(300, 10))
    for command in commands:
        sim.step(command)
    first = sim.data.qpos.copy()
    sim.reset()
    assert sim.time_ns == 0
    np.testing.assert_array_equal(sim.data.qpos, sim.model.key('home').qpos)
    for command in commands:
        sim.step(command)
    np.testing.assert_array_equal(sim.data.qpos, first)


def test_divergence_raises_instead_of_returning_nan(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # MuJoCo appends its warnings to ./MUJOCO_LOG.TXT
    sim = BipedSim()
    sim.data.qvel[8] = 1e12
    with pytest.raises(SimulationDiverged):
        for _ in range(5):
            sim.step(np.zeros(10))
    sim.reset()
    assert sim.state_is_finite()
    sim.step(np.zeros(10))


def test_initial_pose_rests_on_the_ground():
    pose = np.array([0.0, -0.3, 0.6, -0.3, 0.0] * 2)
    sim = BipedSim(initial_pose=pose)
    np.testing.assert_allclose(sim.joint_positions, pose)
    depths = sim.ground.depths(0) + sim.ground.depths(1)
    assert np.mean(depths) == pytest.approx(MASS * GRAVITY / STIFFNESS, rel=0.01)
    hold(sim, 0.5)
    assert sim.fall_status()[0] is False


@pytest.mark.parametrize('terrain', [TerrainSpec('slope', slope_deg=10.0),
                                     TerrainSpec('slope_down_up', slope_deg=10.0),
                                     TerrainSpec('uneven', roughness_m=0.02, seed=3)])
def test_robot_stands_on_every_terrain_start(terrain):
    sim = BipedSim(terrain=terrain)
    hold(sim, 0.5)
    assert sim.fall_status() == (False, '')
    assert all_warnings(sim) == [0] * len(sim.data.warning)


def test_general_terrain_path_equals_level_fast_path():
    """A 0 deg slope goes through terrain.height_normal; it must give the level trajectory."""
    level = BipedSim()
    flat_slope = BipedSim(terrain=TerrainSpec('slope', slope_deg=0.0))
    assert flat_slope.ground._level is False and level.ground._level is True
    for sim in (level, flat_slope):
        sim.data.qvel[0] = 0.3  # slide and tip: exercises slip and lift-off
        for _ in range(600):
            sim.step(np.zeros(10))
    np.testing.assert_allclose(flat_slope.data.qpos, level.data.qpos, atol=1e-9)


def test_fall_status_uses_the_ground_below_the_trunk():
    sim = BipedSim(terrain=TerrainSpec('slope', slope_deg=-20.0), fall_height=0.2)
    sim.data.qpos[0] = 1.0  # over the downhill part: ground 0.29 m lower
    sim.data.qpos[2] = 0.25 - 0.8 * math.tan(math.radians(20.0))
    assert sim.fall_status()[0] is False
    sim.data.qpos[2] -= 0.1
    fallen, reason = sim.fall_status()
    assert fallen and 'height' in reason


def test_fall_status_reports_tilt():
    sim = BipedSim(fall_tilt_deg=30.0)
    angle = math.radians(35.0)
    sim.data.qpos[3:7] = (math.cos(angle / 2), 0.0, math.sin(angle / 2), 0.0)
    fallen, reason = sim.fall_status()
    assert fallen and 'tilt' in reason


def test_state_arrays_are_read_only_views_updated_in_place():
    sim = BipedSim()
    positions = sim.joint_positions
    for name in ('joint_positions', 'joint_velocities', 'joint_efforts', 'imu_orientation',
                 'imu_angular_velocity', 'imu_linear_acceleration', 'left_foot_wrench',
                 'right_foot_wrench', 'trunk_position', 'trunk_orientation',
                 'trunk_linear_velocity', 'trunk_angular_velocity'):
        with pytest.raises(ValueError):
            getattr(sim, name)[0] = 1.0
    sim.step(np.ones(10))
    assert sim.joint_positions is positions
    np.testing.assert_array_equal(positions, sim.data.qpos[7:17])


def test_write_mjcf_loads_in_plain_mujoco(tmp_path):
    sim = BipedSim(terrain=TerrainSpec('uneven', roughness_m=0.01, seed=2))
    path = tmp_path / 'scene_uneven.xml'
    sim.write_mjcf(path)
    model = mujoco.MjModel.from_xml_path(str(path))
    np.testing.assert_allclose(model.hfield_data, sim.model.hfield_data, atol=1e-5)
    assert mujoco.mj_getTotalmass(model) == pytest.approx(MASS)


def test_the_trunk_twist_is_in_the_trunk_frame():
    """nav_msgs/Odometry's twist is in the child frame: a trunk yawed +90 deg moving along world
    +x moves along its own -y; one pitched +90 deg about y sees world +x as its +z."""
    sim = BipedSim()
    s = math.sqrt(0.5)
    for quat_wxyz, expected in (([s, 0.0, 0.0, s], [0.0, -1.0, 0.0]),
                                ([s, 0.0, s, 0.0], [0.0, 0.0, 1.0]),
                                ([1.0, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0])):
        sim.data.qpos[3:7] = quat_wxyz
        sim.data.qvel[0:3] = [1.0, 0.0, 0.0]
        linear, _ = sim.trunk_twist()
        assert np.allclose(linear, expected)


def test_an_unknown_ground_model_is_refused():
    with pytest.raises(ValueError, match="'soft' is not one of"):
        GroundContactParams(model='soft')
