# Thesis preset: Table 5.2 (CPG) and Table 5.3 (local controllers), verbatim.
# ROS 2 params file: ros2 run cpg_generator cpg_node --ros-args --params-file thesis.yaml
#
# This set does NOT oscillate in isolation (no feedback) with the standard Matsuoka neuron
# (adaptation driven by the output y, eq. 4.4):
#   - eq. 4.21 / Matsuoka 2011 need w_ef > 1 + tau/tau' = 1 + 0.15/0.10 = 2.5 for an
#     extensor/flexor oscillator to oscillate, but w_ef = 2.0 (margin -0.5);
#   - simulated, the coupled four-oscillator network settles within a few seconds to a fixed
#     posture (hip targets +-1.136 rad, knees -+0.568 rad, left/right mirrored).
# MatsuokaCpg warns about it at construction (OscillationConditionWarning).
# With adaptation_source: membrane (eq. 5.2 as printed, v driven by u) the same numbers give a
# bounded oscillation of about 1.6 Hz and +-2.25 rad at the hips, far beyond the joints' range.
# Whether the robot's feedback (eq. 5.8-5.9) rescues the standard variant is for the walking
# harness to measure.
cpg_node:
  ros__parameters:
    model: matsuoka
    tonic_input: 5.0                  # u0, rad (Table 5.2)
    tau_membrane: 0.15                # tau_i, s
    tau_adaptation: 0.10              # tau'_i, s
    adaptation_gain: 3.0              # beta
    w_extensor_flexor: 2.0            # w_ef
    w_hip_knee: 1.0                   # w_hk = w_kh
    w_left_right: 2.0                 # w_rl = w_lr (hips)
    w_knee_left_right: 0.0            # not in the thesis: no knee left/right coupling
    adaptation_source: output         # standard Matsuoka (eq. 4.4); 'membrane' = eq. 5.2 literal
    feedback_hip_position_gain: 0.2   # K_hp, rad/rad
    feedback_hip_velocity_gain: 0.2   # K_hd, rad/(rad/s)
    feedback_knee_position_gain: 0.5  # K_kp, rad/rad
    feedback_knee_velocity_gain: 0.5  # K_kd, rad/(rad/s)
    standing_hip_angle: -0.0873       # theta_h0, rad: the hip of the standing robot (home pose, -5 deg)
    standing_knee_angle: 0.1745       # theta_k0, rad: its knee (+10 deg); section 5.5.2
    output_gain_hip: 1.0              # beyond the thesis; 1 = eq. 5.6
    output_gain_knee: 1.0             # beyond the thesis; 1 = eq. 5.7
    output_offset_hip: 0.0            # rad, beyond the thesis
    output_offset_knee: 0.0           # rad, beyond the thesis
    integration_max_step: 0.002       # s, longest RK4 substep

posture_controller_node:
  ros__parameters:
    hip_kp: 300.0          # k_ph, N m/rad (eq. 5.4)
    hip_kd: 10.0           # k_dh, N m s/rad
    knee_kp: 20.0          # k_pk, N m/rad (eq. 5.5)
    knee_kd: 0.5           # k_dk, N m s/rad
    ankle_kp: 50.0         # k_p1, N m/rad (eq. 5.10)
    ankle_kd: 1.0          # k_d1, N m s/rad
    ankle_trunk_kp: 25.0   # k_p2, N m/rad (trunk pitch term of eq. 5.10)
    ankle_trunk_kd: 1.0    # k_d2, N m s/rad (Table 5.3 prints it as a second k_d1)
    hip_roll_kp: 100.0     # k_phr, N m/rad (eq. 5.14)
    hip_roll_kd: 1.0       # k_dhr, N m s/rad
    ankle_roll_kp: 200.0   # k_par, N m/rad (eq. 5.13)
    ankle_roll_kd: 2.0     # k_dar, N m s/rad

biped_sim_node:
  ros__parameters:
    control_period: 0.0005 # s: the thesis updates its controllers every T_s = 0.5 ms (section 5.6)
