# van_der_pol.yaml: appendix A's four coupled Van der Pol oscillators with the default's
#     controller, found by gait_search --model van_der_pol (trial 1172 of study 'vdp4': score
#     +4.191, 1201 trials, seed 4, van_der_pol search space v1), chosen on held-out runs
#     (bench/walking_envelope.py --robot-only: 25 of 26 robot timings and model errors).
# A ROS 2 params file for cpg_node and posture_controller_node (--ros-args --params-file
#     van_der_pol.yaml) and gait_eval (--params van_der_pol.yaml).
# Base preset default: values marked searched, derived or fixed were set by the search, the others
#     (the whole controller) are the base's. Floats rounded to 4 significant digits, units in
#     brackets.
# Isolated CPG (no feedback): 2.267 Hz, hip target +-0.268 rad, knee +-0.059 rad (before the joint
#     limits). The feedback came out almost nil (K_hp 0.035): like appendix A's, this CPG runs
#     nearly open loop.
# The command, the rollouts it was scored on and the search runs behind it:
#     van_der_pol.history.txt.

cpg_node:
  ros__parameters:
    model: van_der_pol                   # fixed by gait_search; base matsuoka
    vdp_amplitude_scale_hip: 2.0         # fixed by gait_search; not in base
    vdp_amplitude_scale_knee: 1.0        # fixed by gait_search; not in base
    vdp_drive_hip: 0.0                   # [1/s^2] fixed by gait_search; not in base
    vdp_drive_knee: 0.0                  # [1/s^2] fixed by gait_search; not in base
    output_gain_hip: 1.0                 # fixed by gait_search; base 1.272
    output_gain_knee: 1.0                # fixed by gait_search; base 0.6778
    vdp_angular_frequency_hip: 12.51     # [rad/s] searched [8, 20]; not in base
    vdp_damping_hip: 0.4588              # [1/s] searched [0.1, 5]; not in base
    vdp_damping_knee: 1.609              # [1/s] searched [0.1, 5]; not in base
    vdp_coupling_left_right_hip: 0.2986  # searched [-0.8, 0.8]; not in base
    vdp_coupling_hip_knee: 0.002235      # searched [-0.8, 0.8]; not in base
    vdp_coupling_left_right_knee: 0.3167 # searched [-0.8, 0.8]; not in base
    output_offset_hip: -0.2204           # [rad] searched [-0.3, 0.15]; base -0.1896
    output_offset_knee: 0.3717           # [rad] searched [0, 0.6]; base 0.3186
    feedback_hip_position_gain: 0.03492  # searched [0, 2]; base 2.834
    feedback_hip_velocity_gain: 0.0008074 # [s] searched [0, 0.3]; base 0.1276
    feedback_knee_position_gain: 0.03575 # searched [0, 2]; base 0.4372
    feedback_knee_velocity_gain: 0.04249 # [s] searched [0, 0.3]; base 0.2501
    feedback_velocity_time_constant: 0.001474 # [s] searched [0, 0.04]; not in base
    vdp_angular_frequency_knee: 13.31    # [rad/s] derived: vdp_knee_frequency_ratio * vdp_angular_frequency_hip; not in base
    vdp_hip_angle_min: -0.3471           # [rad] derived: = -vdp_hip_half_range_rad; not in base
    vdp_hip_angle_max: 0.3471            # [rad] derived: = vdp_hip_half_range_rad; not in base
    vdp_knee_angle_min: -0.07723         # [rad] derived: = -vdp_knee_half_range_rad; not in base
    vdp_knee_angle_max: 0.07723          # [rad] derived: = vdp_knee_half_range_rad; not in base
    standing_hip_angle: -0.2204          # [rad] derived: = output_offset_hip; base -0.1896
    standing_knee_angle: 0.3717          # [rad] derived: = output_offset_knee; base 0.3186

posture_controller_node:
  ros__parameters:
    hip_kp: 5.613                        # [N m/rad] base 5.613
    hip_kd: 0.3013                       # [N m s/rad] base 0.3013
    knee_kp: 8.961                       # [N m/rad] base 8.961
    knee_kd: 0.212                       # [N m s/rad] base 0.212
    ankle_kp: 3.714                      # [N m/rad] base 3.714
    ankle_kd: 0.04338                    # [N m s/rad] base 0.04338
    ankle_trunk_kp: 10.14                # [N m/rad] base 10.14
    ankle_trunk_kd: 0.6675               # [N m s/rad] base 0.6675
    hip_roll_kp: 4.257                   # [N m/rad] base 4.257
    hip_roll_kd: 0.4794                  # [N m s/rad] base 0.4794
    ankle_roll_kp: 6.877                 # [N m/rad] base 6.877
    ankle_roll_kd: 0.0538                # [N m s/rad] base 0.0538
    ground_pitch_adaptation: 0.163       # [1 (per step)] base 0.163
    slope_lean_gain: 0.1407              # [rad/rad] base 0.1407
    uphill_hip_flexion_gain: 1.952       # [rad/rad] base 1.952
    uphill_knee_flexion_gain: 1.65       # [rad/rad] base 1.65
    heading_gain: 0.3613                 # [rad/rad] base 0.3613
