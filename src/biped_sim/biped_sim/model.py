"""Locating and assembling the MJCF of the thesis biped (Table 5.1) on a terrain."""

from __future__ import annotations

import os
import pathlib

import mujoco

from node_support.joints import JOINT_NAMES

from biped_sim.ground_contact import (FOOT_BODIES, contact_site_names,
                                      contact_velocity_sensor_name)

# JOINT_NAMES (re-exported) is the graph's joint-name contract; the MJCF's joints carry these
# names in this order (BipedSim checks it on load).
JOINT_COUNT = len(JOINT_NAMES)

TRUNK_BODY = 'trunk'
IMU_SITE = 'imu'
HOME_KEYFRAME = 'home'
SOLE_GEOMS = ('l_sole', 'r_sole')
FLOOR_GEOM = 'floor'
#: Name of the world-frame angular velocity sensor of the trunk added by ``build_spec``.
TRUNK_ANGULAR_VELOCITY_SENSOR = 'trunk_angular_velocity_world'

#: Environment variable that overrides where biped.xml and scene.xml are looked up.
MODELS_DIR_ENV = 'BIPED_SIM_MODELS_DIR'


def models_dir() -> pathlib.Path:
    """Directory holding biped.xml and scene.xml.

    Looked up in order: the ``BIPED_SIM_MODELS_DIR`` environment variable; ``models/`` next to
    the package in the source tree; ``share/biped_sim/models`` of the install prefix the package
    lives in (colcon layout ``<prefix>/lib/python3.X/site-packages/biped_sim``).
    """
    candidates = []
    if os.environ.get(MODELS_DIR_ENV):
        candidates.append(pathlib.Path(os.environ[MODELS_DIR_ENV]))
    here = pathlib.Path(__file__).resolve().parent
    candidates.append(here.parent / 'models')
    for parent in here.parents:
        candidates.append(parent / 'share' / 'biped_sim' / 'models')
    for candidate in candidates:
        if (candidate / 'scene.xml').is_file():
            return candidate
    raise FileNotFoundError(
        'biped_sim models (scene.xml) not found; looked in: '
        + ', '.join(str(c) for c in candidates[:4]) + f' ...; set {MODELS_DIR_ENV}')


def scene_path() -> pathlib.Path:
    """Path of the level-ground scene.xml (includes biped.xml)."""
    return models_dir() / 'scene.xml'


def build_spec(terrain) -> mujoco.MjSpec:
    """Scene spec with the terrain's geometry and the sensors the simulator core reads.

    Added to the scene: a world-frame linear velocity sensor at every sole corner (inputs of
    the explicit ground model) and a world-frame angular velocity sensor of the trunk (ground
    truth). The sole geoms keep their native contact here so that an exported file still
    stands in a plain viewer; ``BipedSim`` switches it off in its compiled model.
    """
    spec = mujoco.MjSpec.from_file(str(scene_path()))
    terrain.add_to_spec(spec, floor_name=FLOOR_GEOM)
    for foot in FOOT_BODIES:
        for site in contact_site_names(foot):
            spec.add_sensor(name=contact_velocity_sensor_name(site),
                            type=mujoco.mjtSensor.mjSENS_FRAMELINVEL,
                            objtype=mujoco.mjtObj.mjOBJ_SITE, objname=site)
    spec.add_sensor(name=TRUNK_ANGULAR_VELOCITY_SENSOR, type=mujoco.mjtSensor.mjSENS_FRAMEANGVEL,
                    objtype=mujoco.mjtObj.mjOBJ_BODY, objname=TRUNK_BODY)
    return spec
