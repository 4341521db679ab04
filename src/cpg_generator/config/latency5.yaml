# latency5.yaml: found by gait_search, trial 66 of study 'v15pdslope' (score +2.798; 109 complete
#     trials, seed 9, matsuoka search space v15). Written by:
#   gait_search --trials 0 --storage sqlite:////tmp/s44/study.db --study v15pdslope --trial 66
#       --out src/cpg_generator/config/latency5.yaml --quiet --note 'a gait for a loop whose
#       commands arrive up to 5-6 ms late, on level ground: the default'"'"'s CPG and gait table
#       with its joint PDs and slope terms searched again (two CMA-ES studies, v15pd for the PDs,
#       then v15pdslope for the PDs and slope terms together, warm-started from v15pd'"'"'s trial
#       56), scored on 5 ms latency corners at jitter seeds 2 and 3 and stiff ground with IMU
#       noise, none of them the envelope'"'"'s runs. Chosen over trials 26 and 38 on held-out runs
#       (bench/walking_envelope.py, docs/robot_timing.md): 25 of the 26 robot cases without a
#       fall, walking 0.15-0.17 m/s with 5 ms of latency on a 1 or 2 ms period and on ground
#       stiffness x8; it does not keep the default'"'"'s 10 deg V (it steps in place at one end of
#       it in most runs).'
# A ROS 2 params file for cpg_node and posture_controller_node (--ros-args --params-file
#     latency5.yaml) and gait_eval (--params latency5.yaml).
# Base preset: the default (as of this search) with the joint PDs of trial 56 of study v15pd (the
#     first study; a scratch file then), its cpg_node section held as it is: values marked
#     searched, derived or fixed were set by the search, the others are the default's. The
#     "base" of the PD lines is trial 56's; of every other line, the default's. Floats rounded to
#     4 significant digits, units in brackets.
# Isolated CPG (no feedback): 2.650 Hz, hip target +-0.447 rad, knee +-0.201 rad (before the joint
#     limits).
# The rollouts it was scored on and the search runs behind it: latency5.history.txt.
# Note: a gait for a loop whose commands arrive up to 5-6 ms late, on level ground: the default's
#     CPG and gait table with its joint PDs and slope terms searched again (two CMA-ES studies,
#     v15pd for the PDs, then v15pdslope for the PDs and slope terms together, warm-started from
#     v15pd's trial 56), scored on 5 ms latency corners at jitter seeds 2 and 3 and stiff ground
#     with IMU noise, none of them the envelope's runs. Chosen over trials 26 and 38 on held-out
#     runs (bench/walking_envelope.py, docs/robot_timing.md): 25 of the 26 robot cases without a
#     fall, walking 0.15-0.17 m/s with 5 ms of latency on a 1 or 2 ms period and on ground
#     stiffness x8; it does not keep the default's 10 deg V (it steps in place at one end of it in
#     most runs).

cpg_node:
  ros__parameters:
    model: matsuoka                      # base matsuoka
    tonic_input: 1.0                     # [rad] base 1.0
    adaptation_gain: 5.108               # base 5.108
    w_extensor_flexor: 2.665             # base 2.665
    w_hip_knee: 2.077                    # base 2.077
    w_left_right: 2.151                  # base 2.151
    w_knee_left_right: 0.0               # base 0.0
    adaptation_source: output            # base output
    feedback_hip_velocity_gain: 0.1276   # [s] base 0.1276
    feedback_knee_position_gain: 0.4372  # base 0.4372
    feedback_knee_velocity_gain: 0.2501  # [s] base 0.2501
    integration_max_step: 0.002          # [s] base 0.002
    speed: 0.149                         # base 0.149
    max_acceleration: 0.2                # base 0.2
    gait_table.speed: [0.0, 0.05, 0.1, 0.149, 0.2, 0.25, 0.3] # base [0.0, 0.05, 0.1, 0.149, 0.2, 0.25, 0.3]
    gait_table.tau_membrane: [0.05812, 0.06751, 0.05812, 0.05812, 0.05679, 0.0555, 0.05423] # base [0.05812, 0.06751, 0.05812, 0.05812, 0.05679, 0.0555, 0.05423]
    gait_table.tau_adaptation: [0.0654, 0.07597, 0.0654, 0.0654, 0.0639, 0.06245, 0.06102] # base [0.0654, 0.07597, 0.0654, 0.0654, 0.0639, 0.06245, 0.06102]
    gait_table.output_gain_hip: [0.0, 0.5717, 0.8904, 1.272, 1.404, 1.55, 1.711] # base [0.0, 0.5717, 0.8904, 1.272, 1.404, 1.55, 1.711]
    gait_table.output_gain_knee: [0.0, 0.647, 0.6778, 0.6778, 0.625, 0.5763, 0.5313] # base [0.0, 0.647, 0.6778, 0.6778, 0.625, 0.5763, 0.5313]
    gait_table.output_offset_hip: [-0.1896, -0.2139, -0.1896, -0.1896, -0.1852, -0.1808, -0.1764] # base [-0.1896, -0.2139, -0.1896, -0.1896, -0.1852, -0.1808, -0.1764]
    gait_table.output_offset_knee: [0.3186, 0.3186, 0.3186, 0.3186, 0.3283, 0.338, 0.3477] # base [0.3186, 0.3186, 0.3186, 0.3186, 0.3283, 0.338, 0.3477]
    gait_table.standing_hip_angle: [-0.1896, -0.2139, -0.1896, -0.1896, -0.1852, -0.1808, -0.1764] # base [-0.1896, -0.2139, -0.1896, -0.1896, -0.1852, -0.1808, -0.1764]
    gait_table.standing_knee_angle: [0.3186, 0.3186, 0.3186, 0.3186, 0.3283, 0.338, 0.3477] # base [0.3186, 0.3186, 0.3186, 0.3186, 0.3283, 0.338, 0.3477]
    gait_table.feedback_hip_position_gain: [2.834, 2.418, 2.834, 2.834, 2.597, 2.379, 2.18] # base [2.834, 2.418, 2.834, 2.834, 2.597, 2.379, 2.18]

posture_controller_node:
  ros__parameters:
    hip_kp: 6.216                        # [N m/rad] derived: I w^2, w = hip_bandwidth (pd_gains); base 6.376
    hip_kd: 0.5025                       # [N m s/rad] derived: 2 zeta I w, zeta = hip_damping_ratio; base 0.4721
    knee_kp: 4.873                       # [N m/rad] derived: I w^2, w = knee_bandwidth (pd_gains); base 4.314
    knee_kd: 0.1541                      # [N m s/rad] derived: 2 zeta I w, zeta = knee_damping_ratio; base 0.1425
    ankle_kp: 3.21                       # [N m/rad] derived: I w^2, w = ankle_bandwidth (pd_gains); base 3.483
    ankle_kd: 0.04078                    # [N m s/rad] derived: 2 zeta I w, zeta = ankle_damping_ratio; base 0.03965
    ankle_trunk_kp: 8.927                # [N m/rad] searched [0, 60]; base 9.947
    ankle_trunk_kd: 0.4622               # [N m s/rad] searched [0, 5]; base 0.3808
    hip_roll_kp: 4.257                   # [N m/rad] derived: I w^2, w = hip_roll_bandwidth (pd_gains); base 4.257
    hip_roll_kd: 0.4794                  # [N m s/rad] derived: 2 zeta I w, zeta = hip_roll_damping_ratio; base 0.4794
    ankle_roll_kp: 6.877                 # [N m/rad] derived: I w^2, w = ankle_roll_bandwidth (pd_gains); base 6.877
    ankle_roll_kd: 0.0538                # [N m s/rad] derived: 2 zeta I w, zeta = ankle_roll_damping_ratio; base 0.0538
    ground_pitch_adaptation: 0.2336      # [1 (per step)] searched [0, 1]; base 0.1509
    slope_lean_gain: 0.2041              # [rad/rad] searched [0, 1.5]; base 0.08575
    uphill_hip_flexion_gain: 2.401       # [rad/rad] searched [0, 3]; base 2.399
    uphill_knee_flexion_gain: 1.398      # [rad/rad] searched [0, 3]; base 1.225
    downhill_knee_flexion_gain: 1.398    # [rad/rad] searched [0, 2]; base 1.144
    heading_gain: 0.3613                 # [rad/rad] searched [0, 0.5]; base 0.3613
