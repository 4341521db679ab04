# Appendix A preset: four coupled Van der Pol oscillators, Table A.1 verbatim.
# ROS 2 params file: ros2 run cpg_generator cpg_node --ros-args --params-file vdp_appendix_a.yaml
#
# Oscillators NO1..NO4 = l_hip_pitch, l_knee, r_hip_pitch, r_knee. Outputs are mapped linearly
# to the appendix A ranges: x = -2 rho -> min, x = +2 rho -> max (hip -50..50 deg, knee
# 25..45 deg). Appendix A has no sensory feedback: the gains are 0 here.
# Measured in isolation: about 2.8 Hz, hips in antiphase, hip about -46..48 deg,
# knee about 24..46 deg.
cpg_node:
  ros__parameters:
    model: van_der_pol
    vdp_damping_hip: 1.0                 # mu_1 = mu_3, 1/s
    vdp_damping_knee: 2.0                # mu_2 = mu_4, 1/s
    vdp_amplitude_scale_hip: 2.0         # rho_1 = rho_3
    vdp_amplitude_scale_knee: 1.0        # rho_2 = rho_4
    vdp_angular_frequency_hip: 17.0      # g_1 = g_3, rad/s
    vdp_angular_frequency_knee: 20.0     # g_2 = g_4, rad/s
    vdp_drive_hip: 12.0                  # q_1 = q_3, 1/s^2
    vdp_drive_knee: -20.0                # q_2 = q_4, 1/s^2
    vdp_coupling_left_right_hip: 0.2     # lambda_13 = lambda_31
    vdp_coupling_hip_knee: -0.2          # lambda_12 = lambda_21 = lambda_34 = lambda_43
    vdp_coupling_left_right_knee: 0.2    # lambda_24 = lambda_42
    vdp_hip_angle_min: -0.8726646259971648   # rad (-50 deg)
    vdp_hip_angle_max: 0.8726646259971648    # rad (+50 deg)
    vdp_knee_angle_min: 0.4363323129985824   # rad (25 deg)
    vdp_knee_angle_max: 0.7853981633974483   # rad (45 deg)
    feedback_hip_position_gain: 0.0      # appendix A: no feedback
    feedback_hip_velocity_gain: 0.0
    feedback_knee_position_gain: 0.0
    feedback_knee_velocity_gain: 0.0
    standing_hip_angle: 0.0              # rad
    standing_knee_angle: 0.0             # rad
    output_gain_hip: 1.0                 # beyond the thesis
    output_gain_knee: 1.0
    output_offset_hip: 0.0               # rad
    output_offset_knee: 0.0              # rad
    integration_max_step: 0.002          # s
