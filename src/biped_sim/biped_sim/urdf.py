"""The robot as a URDF and a frame tree, generated from the MJCF the simulator loads.

One source of truth: links, masses, inertias, joint axes, limits and geometry are read from the
compiled biped.xml (``kinematic_tree``), so the URDF (``urdf_text``), the transforms
biped_sim_node publishes on /tf (``joint_transforms``) and the simulator cannot disagree.

MJCF to URDF. A URDF link has one joint to its parent; an MJCF body may hold several hinges
(hip roll then hip pitch on a thigh, ankle pitch then ankle roll on a foot), each rotating about
an axis through its own anchor in the body, applied in order from the parent. Each hinge becomes
a revolute joint of the same name; between two hinges of one body the chain gets a massless link
named for the first joint (``l_hip_roll_link``), whose frame is the body's frame rotated by the
joints so far, moved to the joint's anchor. When the last hinge's anchor is not the body origin
(the ankles sit 0.02 m above the sole centre, the foot's origin), a fixed joint ``<body>_origin``
moves from the anchor to the body origin, so the frame named like a body is that body's MJCF
frame (the foot wrenches' frame_id ``l_foot`` is the sole centre, as their values assume). Named
sites the messages use as frame_id (``imu``) become links on fixed joints. The free joint of
the trunk is not in the URDF: ``trunk`` is its root, placed in ``world`` by /tf.

Geometry: each visual (group 2) and collision (group 3) geom of a body as a URDF primitive (box,
sphere, cylinder; a capsule as a cylinder and its two end spheres), so a viewer draws the robot
from the URDF alone, without meshes.
"""
from __future__ import annotations

import dataclasses
import math
import xml.etree.ElementTree as ET

import mujoco
import numpy as np

from biped_sim.model import IMU_SITE, TRUNK_BODY, models_dir

ROBOT_NAME = 'biped'
WORLD_FRAME = 'world'
"""The fixed frame of /tf and /ground_truth/odom."""
FRAME_SITES = (IMU_SITE,)
"""Sites that are a message's frame_id (biped_sim_node), given a link each."""
VISUAL_GROUP, COLLISION_GROUP = 2, 3
"""The geom groups biped.xml uses for visuals and for the collision (fall cushion) shapes."""


@dataclasses.dataclass(frozen=True)
class Shape:
    """A URDF primitive in its link's frame: kind 'box' (size: full extents [m]), 'sphere'
    (radius) or 'cylinder' (radius, length, along its z axis)."""

    kind: str
    xyz: tuple[float, float, float]
    quat: tuple[float, float, float, float]   # w x y z
    size: tuple[float, ...]
    rgba: tuple[float, float, float, float]
    material: str     # the MJCF material's name, or '' for a geom's own colour


@dataclasses.dataclass(frozen=True)
class Link:
    name: str
    mass: float = 0.0
    com: tuple[float, float, float] = (0.0, 0.0, 0.0)
    inertia_quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)
    inertia: tuple[float, float, float] = (0.0, 0.0, 0.0)   # principal, about com
    visuals: tuple[Shape, ...] = ()
    collisions: tuple[Shape, ...] = ()


@dataclasses.dataclass(frozen=True)
class Joint:
    """A URDF joint: the child's frame is at xyz, rotated by quat (w x y z), in the parent's
    frame at angle 0; a revolute joint then rotates it by its angle about axis (child frame)."""

    name: str
    kind: str               # 'revolute' or 'fixed'
    parent: str
    child: str
    xyz: tuple[float, float, float]
    quat: tuple[float, float, float, float]
    axis: tuple[float, float, float] = (0.0, 0.0, 1.0)
    lower: float = 0.0      # rad
    upper: float = 0.0      # rad
    effort: float = 0.0     # N m


@dataclasses.dataclass(frozen=True)
class KinematicTree:
    links: tuple[Link, ...]
    joints: tuple[Joint, ...]    # parents before children

    @property
    def root(self) -> str:
        return self.links[0].name

    @property
    def moving(self) -> tuple[Joint, ...]:
        return tuple(j for j in self.joints if j.kind != 'fixed')

    @property
    def fixed(self) -> tuple[Joint, ...]:
        return tuple(j for j in self.joints if j.kind == 'fixed')


def robot_model() -> mujoco.MjModel:
    """The compiled biped.xml alone (no terrain, no floor)."""
    return mujoco.MjModel.from_xml_path(str(models_dir() / 'biped.xml'))


def _t(values) -> tuple[float, ...]:
    return tuple(float(v) for v in values)


def _name(model: mujoco.MjModel, obj: mujoco.mjtObj, index: int) -> str:
    return mujoco.mj_id2name(model, obj, index)


def _shapes(model: mujoco.MjModel, body: int, group: int) -> tuple[Shape, ...]:
    shapes = []
    for g in range(model.ngeom):
        if model.geom_bodyid[g] != body or model.geom_group[g] != group:
            continue
        kind, size = mujoco.mjtGeom(int(model.geom_type[g])), model.geom_size[g]
        xyz, quat = _t(model.geom_pos[g]), _t(model.geom_quat[g])
        matid = int(model.geom_matid[g])
        # colours are float32 in MuJoCo: 4 digits say them
        rgba = tuple(round(float(v), 4) for v in (model.mat_rgba[matid] if matid >= 0
                                                  else model.geom_rgba[g]))
        look = (rgba, _name(model, mujoco.mjtObj.mjOBJ_MATERIAL, matid) if matid >= 0 else '')
        if kind == mujoco.mjtGeom.mjGEOM_BOX:
            shapes.append(Shape('box', xyz, quat, _t(2.0 * size), *look))
        elif kind == mujoco.mjtGeom.mjGEOM_SPHERE:
            shapes.append(Shape('sphere', xyz, quat, (float(size[0]),), *look))
        elif kind in (mujoco.mjtGeom.mjGEOM_CYLINDER, mujoco.mjtGeom.mjGEOM_CAPSULE):
            radius, half = float(size[0]), float(size[1])
            shapes.append(Shape('cylinder', xyz, quat, (radius, 2.0 * half), *look))
            if kind == mujoco.mjtGeom.mjGEOM_CAPSULE:
                axis = _rotate(model.geom_quat[g], np.array([0.0, 0.0, half]))
                for sign in (1.0, -1.0):
                    shapes.append(Shape('sphere', _t(model.geom_pos[g] + sign * axis), quat,
                                        (radius,), *look))
        else:
            raise ValueError(f'geom {_name(model, mujoco.mjtObj.mjOBJ_GEOM, g)!r} of body '
                             f'{_name(model, mujoco.mjtObj.mjOBJ_BODY, body)!r} has a type '
                             'without a URDF primitive')
    return tuple(shapes)


def _rotate(quat, vector: np.ndarray) -> np.ndarray:
    out = np.zeros(3)
    mujoco.mju_rotVecQuat(out, np.asarray(vector, dtype=float), np.asarray(quat, dtype=float))
    return out


def kinematic_tree(model: mujoco.MjModel | None = None) -> KinematicTree:
    """The URDF's links and joints from the compiled MJCF `model` (default: robot_model())."""
    model = robot_model() if model is None else model
    root = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, TRUNK_BODY)
    effort = {int(model.actuator_trnid[a, 0]): float(np.max(np.abs(model.actuator_ctrlrange[a])))
              for a in range(model.nu)
              if int(model.actuator_trntype[a]) == int(mujoco.mjtTrn.mjTRN_JOINT)}
    links: list[Link] = []
    joints: list[Joint] = []
    identity = (1.0, 0.0, 0.0, 0.0)
    for body in range(root, model.nbody):
        name = _name(model, mujoco.mjtObj.mjOBJ_BODY, body)
        links.append(Link(name, float(model.body_mass[body]), _t(model.body_ipos[body]),
                          _t(model.body_iquat[body]), _t(model.body_inertia[body]),
                          _shapes(model, body, VISUAL_GROUP),
                          _shapes(model, body, COLLISION_GROUP)))
        first = model.body_jntadr[body]
        hinges = [j for j in range(first, first + model.body_jntnum[body])
                  if int(model.jnt_type[j]) == int(mujoco.mjtJoint.mjJNT_HINGE)]
        if body != root:
            parent = _name(model, mujoco.mjtObj.mjOBJ_BODY, model.body_parentid[body])
            xyz = np.array(model.body_pos[body], dtype=float)
            quat = _t(model.body_quat[body])
            anchor = np.zeros(3)   # where the chain's frame is, in the body's frame
            for k, j in enumerate(hinges):
                joint = _name(model, mujoco.mjtObj.mjOBJ_JOINT, j)
                last = k == len(hinges) - 1
                at = np.array(model.jnt_pos[j], dtype=float)
                child = name if last and not at.any() else f'{joint}_link'
                offset = at - anchor
                origin = xyz + _rotate(quat, offset) if k == 0 else offset
                lower, upper = (_t(model.jnt_range[j]) if model.jnt_limited[j]
                                else (-math.pi, math.pi))
                joints.append(Joint(joint, 'revolute', parent, child, _t(origin),
                                    quat if k == 0 else identity, _t(model.jnt_axis[j]),
                                    lower, upper, effort.get(j, 0.0)))
                if child != name:
                    links.append(Link(child))
                parent, anchor = child, at
            if not hinges:
                joints.append(Joint(f'{name}_origin', 'fixed', parent, name, _t(xyz), quat))
            elif parent != name:
                joints.append(Joint(f'{name}_origin', 'fixed', parent, name, _t(-anchor),
                                    identity))
    for site_name in FRAME_SITES:
        site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, site_name)
        links.append(Link(site_name))
        joints.append(Joint(f'{site_name}_site', 'fixed',
                            _name(model, mujoco.mjtObj.mjOBJ_BODY, model.site_bodyid[site]),
                            site_name, _t(model.site_pos[site]), _t(model.site_quat[site])))
    # MuJoCo numbers a body after its parent, so the joints come parents first
    return KinematicTree(tuple(links), tuple(joints))


# ---------------------------------------------------------------------------- the URDF text
def _rpy(quat) -> tuple[float, float, float]:
    """URDF roll, pitch, yaw (fixed axes x, y, z: R = Rz(yaw) Ry(pitch) Rx(roll)) of a w x y z
    quaternion."""
    m = np.zeros(9)
    mujoco.mju_quat2Mat(m, np.asarray(quat, dtype=float))
    r = m.reshape(3, 3)
    return (math.atan2(r[2, 1], r[2, 2]), math.asin(max(-1.0, min(1.0, -r[2, 0]))),
            math.atan2(r[1, 0], r[0, 0]))


def _num(values) -> str:
    return ' '.join(f'{v + 0.0:.9g}' for v in values)


def _origin(parent: ET.Element, xyz, quat) -> None:
    ET.SubElement(parent, 'origin', xyz=_num(xyz), rpy=_num(_rpy(quat)))


def _geometry(parent: ET.Element, shape: Shape) -> None:
    _origin(parent, shape.xyz, shape.quat)
    geometry = ET.SubElement(parent, 'geometry')
    if shape.kind == 'box':
        ET.SubElement(geometry, 'box', size=_num(shape.size))
    elif shape.kind == 'sphere':
        ET.SubElement(geometry, 'sphere', radius=_num(shape.size))
    else:
        ET.SubElement(geometry, 'cylinder', radius=_num(shape.size[:1]),
                      length=_num(shape.size[1:]))


def urdf_text(tree: KinematicTree | None = None) -> str:
    """The URDF of the robot (default: of kinematic_tree()), as robot_state_publisher and a
    viewer read it."""
    tree = kinematic_tree() if tree is None else tree
    robot = ET.Element('robot', name=ROBOT_NAME)
    robot.append(ET.Comment(' generated from biped_sim/models/biped.xml by biped_sim.urdf '
                            '(`biped_sim urdf`); thesis Table 5.1 '))
    materials: dict[tuple, str] = {}
    for link in tree.links:
        for shape in link.visuals:
            materials.setdefault((shape.rgba, shape.material),
                                 shape.material or f'rgba_{len(materials)}')
    for (rgba, _), name in materials.items():
        ET.SubElement(ET.SubElement(robot, 'material', name=name), 'color', rgba=_num(rgba))
    for link in tree.links:
        element = ET.SubElement(robot, 'link', name=link.name)
        if link.mass > 0.0:
            inertial = ET.SubElement(element, 'inertial')
            _origin(inertial, link.com, link.inertia_quat)
            ET.SubElement(inertial, 'mass', value=_num([link.mass]))
            ixx, iyy, izz = link.inertia
            ET.SubElement(inertial, 'inertia', ixx=_num([ixx]), ixy='0', ixz='0', iyy=_num([iyy]),
                          iyz='0', izz=_num([izz]))
        for shape in link.visuals:
            visual = ET.SubElement(element, 'visual')
            _geometry(visual, shape)
            ET.SubElement(visual, 'material', name=materials[shape.rgba, shape.material])
        for shape in link.collisions:
            _geometry(ET.SubElement(element, 'collision'), shape)
    for joint in tree.joints:
        element = ET.SubElement(robot, 'joint', name=joint.name, type=joint.kind)
        ET.SubElement(element, 'parent', link=joint.parent)
        ET.SubElement(element, 'child', link=joint.child)
        _origin(element, joint.xyz, joint.quat)
        if joint.kind == 'revolute':
            ET.SubElement(element, 'axis', xyz=_num(joint.axis))
            ET.SubElement(element, 'limit', lower=_num([joint.lower]), upper=_num([joint.upper]),
                          effort=_num([joint.effort]), velocity='0')
    ET.indent(robot)
    return '<?xml version="1.0"?>\n' + ET.tostring(robot, encoding='unicode') + '\n'


# ------------------------------------------------------------------------------ transforms
def _quat_products(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise Hamilton products a b of (n, 4) w x y z quaternions."""
    aw, ax, ay, az = a.T
    bw, bx, by, bz = b.T
    return np.stack((aw * bw - ax * bx - ay * by - az * bz,
                     aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw), axis=1)


class JointFrames:
    """The moving joints' transforms, parent to child, at a vector of joint angles: what
    robot_state_publisher computes from the URDF and /joint_states, for biped_sim_node's /tf.

    Args:
        tree: the KinematicTree.
        joint_names: the order of the angle vectors given to `rotations` (a joint_states
            order); every moving joint of the tree must be in it.
    """

    def __init__(self, tree: KinematicTree, joint_names) -> None:
        moving = tree.moving
        names = list(joint_names)
        self.parents = tuple(j.parent for j in moving)
        self.children = tuple(j.child for j in moving)
        self.translations = np.array([j.xyz for j in moving])
        self._origins = np.array([j.quat for j in moving])
        self._axes = np.array([j.axis for j in moving])
        self._index = np.array([names.index(j.name) for j in moving])

    def rotations(self, angles) -> np.ndarray:
        """(n, 4) w x y z: each moving joint's child frame in its parent's frame at `angles`
        [rad] (the translations do not move: revolute joints)."""
        half = 0.5 * np.asarray(angles, dtype=float)[self._index]
        turns = np.concatenate((np.cos(half)[:, None], np.sin(half)[:, None] * self._axes),
                               axis=1)
        return _quat_products(self._origins, turns)


def main(argv=None) -> int:
    """`biped_sim urdf`: print the robot's URDF (e.g. for robot_state_publisher)."""
    import argparse
    parser = argparse.ArgumentParser(prog='urdf', description='print the URDF of the biped, '
                                     'generated from the MJCF biped_sim loads')
    parser.parse_args(argv)
    print(urdf_text(), end='')
    return 0
