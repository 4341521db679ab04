"""The URDF and the frame tree generated from the MJCF (biped_sim.urdf): the same robot as the
one MuJoCo simulates, checked against MuJoCo's own kinematics and the MJCF's numbers."""
import xml.etree.ElementTree as ET

import mujoco
import numpy as np
import pytest

from biped_sim.model import JOINT_NAMES
from biped_sim.urdf import JointFrames, kinematic_tree, main, robot_model, urdf_text


def _compose(a, b):
    """(p, q) of frame b given in frame a, both w x y z quaternions."""
    (pa, qa), (pb, qb) = a, b
    rotated = np.zeros(3)
    mujoco.mju_rotVecQuat(rotated, np.asarray(pb, float), np.asarray(qa, float))
    q = np.zeros(4)
    mujoco.mju_mulQuat(q, np.asarray(qa, float), np.asarray(qb, float))
    return np.asarray(pa, float) + rotated, q


def _same_rotation(q1, q2):
    return min(np.abs(q1 - q2).max(), np.abs(q1 + q2).max())


@pytest.mark.parametrize('seed', range(4))
def test_the_frame_tree_puts_every_body_where_mujoco_does(seed):
    model = robot_model()
    data = mujoco.MjData(model)
    rng = np.random.default_rng(seed)
    data.qpos[:3] = rng.uniform(-1, 1, 3)
    data.qpos[3:7] = rng.normal(size=4)
    data.qpos[3:7] /= np.linalg.norm(data.qpos[3:7])
    angles = np.array([rng.uniform(*model.joint(name).range) for name in JOINT_NAMES])
    for name, angle in zip(JOINT_NAMES, angles):
        data.qpos[model.joint(name).qposadr[0]] = angle
    mujoco.mj_kinematics(model, data)
    tree = kinematic_tree(model)
    joints = JointFrames(tree, JOINT_NAMES[::-1])    # any joint order: here reversed
    frames = {tree.root: (data.body('trunk').xpos.copy(), data.body('trunk').xquat.copy())}
    for parent, child, xyz, quat in zip(joints.parents, joints.children, joints.translations,
                                        joints.rotations(angles[::-1])):
        frames[child] = _compose(frames[parent], (xyz, quat))
    for joint in tree.fixed:
        frames[joint.child] = _compose(frames[joint.parent], (joint.xyz, joint.quat))
    assert set(frames) == {link.name for link in tree.links}
    for body in range(1, model.nbody):
        name = model.body(body).name
        position, rotation = frames[name]
        assert np.abs(position - data.xpos[body]).max() < 1e-12, name
        assert _same_rotation(rotation, data.xquat[body]) < 1e-12, name
    imu = data.site('imu')
    assert np.abs(frames['imu'][0] - imu.xpos).max() < 1e-12


def test_the_urdf_has_the_mjcf_links_joints_masses_and_limits():
    model = robot_model()
    robot = ET.fromstring(urdf_text())
    links = {link.get('name'): link for link in robot.iter('link')}
    joints = {joint.get('name'): joint for joint in robot.iter('joint')}
    # every MJCF body is a link of the same name, with its mass and principal inertia
    for body in range(1, model.nbody):
        link = links[model.body(body).name]
        assert float(link.find('inertial/mass').get('value')) == pytest.approx(
            model.body_mass[body], abs=1e-9)
        inertia = link.find('inertial/inertia')
        assert [float(inertia.get(k)) for k in ('ixx', 'iyy', 'izz')] == pytest.approx(
            model.body_inertia[body], abs=1e-12)
    assert sum(float(m.get('value')) for m in robot.iter('mass')) == pytest.approx(2.8)
    # every actuated joint is a revolute joint of the same name, with its range and torque
    moving = {name for name, j in joints.items() if j.get('type') != 'fixed'}
    assert moving == set(JOINT_NAMES)
    for name in JOINT_NAMES:
        limit = joints[name].find('limit')
        assert [float(limit.get('lower')), float(limit.get('upper'))] == pytest.approx(
            model.joint(name).range, abs=1e-12)
        # each joint's motor is named for it (biped.xml)
        assert model.actuator(name).trnid[0] == model.joint(name).id
        assert float(limit.get('effort')) == abs(model.actuator(name).ctrlrange).max()
    # a tree: every link but the root is the child of exactly one joint
    children = [j.find('child').get('link') for j in joints.values()]
    assert sorted(children) == sorted(set(links) - {'trunk'})
    # primitives only: a viewer draws it from the URDF alone
    assert not list(robot.iter('mesh'))
    assert len(list(robot.iter('visual'))) >= 7


def test_biped_sim_urdf_prints_it(capsys):
    assert main([]) == 0
    assert capsys.readouterr().out == urdf_text()
