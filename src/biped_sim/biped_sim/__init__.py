"""Pure core of the thesis biped simulator (MuJoCo model, terrains, explicit ground contact).

No ROS imports here: ``biped_sim_node`` and the in-process evaluation harness compose
``BipedSim``.
"""

from biped_sim.ground_contact import GroundContactParams, SpringDamperGround
from biped_sim.model import JOINT_COUNT, JOINT_NAMES, models_dir, scene_path
from biped_sim.simulator import (DEFAULT_FALL_HEIGHT_M, DEFAULT_FALL_TILT_DEG,
                                 DEFAULT_TORQUE_LIMITS, BipedSim, SimulationDiverged)
from biped_sim.terrain import TERRAIN_KINDS, Terrain, TerrainSpec

__all__ = [
    'BipedSim', 'DEFAULT_FALL_HEIGHT_M', 'DEFAULT_FALL_TILT_DEG', 'DEFAULT_TORQUE_LIMITS',
    'GroundContactParams', 'JOINT_COUNT', 'JOINT_NAMES', 'SimulationDiverged',
    'SpringDamperGround', 'TERRAIN_KINDS', 'Terrain', 'TerrainSpec', 'models_dir', 'scene_path',
]
