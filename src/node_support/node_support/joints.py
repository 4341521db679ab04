"""The joint-name contract of the graph: the one place the names are written.

Every length-10 array, JointState and command of the graph is in ``JOINT_NAMES`` order (left
leg from hip to ankle, then the right leg); every length-4 CPG array and target in
``CPG_JOINT_NAMES`` order (eq. 5.6-5.7). Pure Python (no rclpy): the cores import it
(biped_sim.model, cpg_generator.params, posture_controller.joints re-export the names), so
the simulator, the CPG and the controller cannot disagree on them.
"""

JOINT_NAMES: tuple[str, ...] = (
    'l_hip_roll', 'l_hip_pitch', 'l_knee', 'l_ankle_pitch', 'l_ankle_roll',
    'r_hip_roll', 'r_hip_pitch', 'r_knee', 'r_ankle_pitch', 'r_ankle_roll',
)
"""Canonical order of the ten joints (left leg from hip to ankle, then right leg)."""

CPG_JOINT_NAMES: tuple[str, ...] = ('l_hip_pitch', 'l_knee', 'r_hip_pitch', 'r_knee')
"""Order of the four CPG oscillators, their outputs and targets (eq. 5.6-5.7)."""
