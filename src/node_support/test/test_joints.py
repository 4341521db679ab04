"""One joint-name contract: the simulator, the CPG and the controller use node_support.joints'
tuples themselves, so they cannot drift apart."""
import biped_sim.model
import cpg_generator.params
import posture_controller.joints
from node_support.joints import CPG_JOINT_NAMES, JOINT_NAMES


def test_the_contract_names():
    assert JOINT_NAMES == (
        'l_hip_roll', 'l_hip_pitch', 'l_knee', 'l_ankle_pitch', 'l_ankle_roll',
        'r_hip_roll', 'r_hip_pitch', 'r_knee', 'r_ankle_pitch', 'r_ankle_roll')
    assert CPG_JOINT_NAMES == ('l_hip_pitch', 'l_knee', 'r_hip_pitch', 'r_knee')
    assert set(CPG_JOINT_NAMES) <= set(JOINT_NAMES)


def test_every_package_uses_the_one_contract():
    assert biped_sim.model.JOINT_NAMES is JOINT_NAMES
    assert posture_controller.joints.JOINT_NAMES is JOINT_NAMES
    assert posture_controller.joints.CPG_JOINT_NAMES is CPG_JOINT_NAMES
    assert cpg_generator.params.CPG_JOINT_NAMES is CPG_JOINT_NAMES
