# lockstep.yaml: the default preset until gait_search v11, found for the graph's 1 ms lockstep
#     without latency (trial 6 of study 'main8': score +1.909, 207 complete trials, search space
#     v7), in which it walks the whole envelope and its CPG slows on the 10 deg upslope (thesis
#     Fig. 5.18); it falls with 2 ms of command latency or a 2 ms control period
#     (docs/robot_timing.md).
# A ROS 2 params file for cpg_node and posture_controller_node (--ros-args --params-file
#     lockstep.yaml) and gait_eval (--params lockstep.yaml).
# Base preset thesis: values marked searched, derived or fixed were set by the search, the others
#     are the base's. Floats rounded to 4 significant digits, units in brackets.
# Isolated CPG (no feedback): 2.650 Hz, hip target +-0.447 rad, knee +-0.201 rad (before the joint
#     limits).
# The command, the rollouts it was scored on and the search runs behind it: lockstep.history.txt.

cpg_node:
  ros__parameters:
    model: matsuoka                      # fixed by gait_search; base matsuoka
    tonic_input: 1.0                     # [rad] fixed by gait_search; base 5.0
    tau_membrane: 0.05812                # [s] derived: from cpg_frequency_hz (probe); base 0.15
    tau_adaptation: 0.0654               # [s] derived: adaptation_time_ratio * tau_membrane; base 0.1
    adaptation_gain: 5.108               # searched [1.5, 6]; base 3.0
    w_extensor_flexor: 2.665             # derived: w_extensor_flexor_fraction between 1 + tau/tau' and 1 + beta; base 2.0
    w_hip_knee: 2.077                    # searched [0, 2.5]; base 1.0
    w_left_right: 2.151                  # searched [0.25, 4]; base 2.0
    w_knee_left_right: 0.0               # fixed by gait_search; base 0.0
    adaptation_source: output            # fixed by gait_search; base output
    feedback_hip_position_gain: 3.077    # searched [0, 4]; base 0.2
    feedback_hip_velocity_gain: 0.09765  # [s] searched [0, 0.3]; base 0.2
    feedback_knee_position_gain: 0.1583  # searched [0, 2]; base 0.5
    feedback_knee_velocity_gain: 0.2937  # [s] searched [0, 0.3]; base 0.5
    standing_hip_angle: -0.1896          # [rad] derived: = output_offset_hip; base 0.0
    standing_knee_angle: 0.3186          # [rad] derived: = output_offset_knee; base 0.0
    output_gain_hip: 1.272               # derived: from hip_amplitude_rad (probe); base 1.0
    output_gain_knee: 0.6778             # derived: from knee_amplitude_rad (probe); base 1.0
    output_offset_hip: -0.1896           # [rad] searched [-0.25, 0.15]; base 0.0
    output_offset_knee: 0.3186           # [rad] searched [0, 0.6]; base 0.0
    integration_max_step: 0.002          # [s] base 0.002

posture_controller_node:
  ros__parameters:
    hip_kp: 31.74                        # [N m/rad] searched [20, 400]; base 300.0
    hip_kd: 6.423                        # [N m s/rad] searched [0.3, 15]; base 10.0
    knee_kp: 146.9                       # [N m/rad] searched [5, 200]; base 20.0
    knee_kd: 0.3549                      # [N m s/rad] searched [0.1, 8]; base 0.5
    ankle_kp: 13.88                      # [N m/rad] searched [2, 100]; base 50.0
    ankle_kd: 0.07356                    # [N m s/rad] searched [0.01, 5]; base 1.0
    ankle_trunk_kp: 33.5                 # [N m/rad] searched [0, 60]; base 25.0
    ankle_trunk_kd: 1.129                # [N m s/rad] searched [0, 5]; base 1.0
    hip_roll_kp: 100.0                   # [N m/rad] base 100.0
    hip_roll_kd: 1.0                     # [N m s/rad] base 1.0
    ankle_roll_kp: 200.0                 # [N m/rad] base 200.0
    ankle_roll_kd: 2.0                   # [N m s/rad] base 2.0
    ground_pitch_adaptation: 0.163       # [1 (per step)] searched [0, 1]; not in base
    slope_lean_gain: 0.1407              # [rad/rad] searched [0, 1.5]; not in base
    uphill_hip_flexion_gain: 1.952       # [rad/rad] searched [0, 2]; not in base
    uphill_knee_flexion_gain: 1.65       # [rad/rad] searched [0, 3]; not in base
    heading_gain: 0.3613                 # [rad/rad] searched [0, 0.5]; not in base
