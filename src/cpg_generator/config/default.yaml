# Preset found by gait_search (gait_tools.gait_search); written 2026-12-15 05:34 UTC by:
#   gait_search --trials 0 --storage sqlite:////tmp/gs15/search.db --study rt12 --trial 235 --out
#       src/cpg_generator/config/default.yaml --note 'trial 235 (score +1.398; the best, trial
#       193, +1.657) was chosen with bench/walking_envelope.py on held-out runs: of the four best
#       trials screened (193, 180, 235, 154; the quick envelope, then the full one), 180 and 154
#       fell at the bottom of the 10 deg V in 60 s runs, 193 and 235 crossed it, and 235 survived
#       more of the robot timings (22 of 26 for 60 s against 21), all 15 uneven runs (193: 14) and
#       more pushes, and walked level ground at 0.149 m/s. The study held 15 numbers at the point
#       of the previous default (kept as the preset lockstep): the rhythm, the output mapping and
#       the slope and heading terms. Its first point took the 12 PD gains from a random draw
#       (log-uniform around a swing leg'"'"'s delay-safe range) that had stood 2 ms of latency and
#       a 5 ms period with that rhythm; /tmp/exp/s7.yaml was the previous default with those
#       gains.'
# A ROS 2 params file for cpg_node and posture_controller_node (--ros-args --params-file
#     default.yaml) and gait_eval (--params default.yaml).
# Base preset: thesis. Keys commented "searched", "derived" or "fixed" were set by the search, the
#     others are the base's.
# Objective: gait_tools.gait_search.scoring.trial_score (search space v11) of the rollout scores
#     (rollout_score) over level, slope_down_up, slope_up10, slope_down10, level_2ms_latency2,
#     level_5ms_latency1, level_latency5_heavy_soft, level_2ms_light_stiff_slippery,
#     level_latency1_grippy, slope_down_up_latency2, uneven_s1_latency1_noisy,
#     push_forward_latency2, random_1, random_3, 20 s each.
# Trial 235 of study 'rt12' (239 complete trials; the best scores +1.6575), score +1.3978; its
#     rollouts:
#   level          no fall         +2.92 m +0.146 m/s cv 0.006 CPG 2.07 Hz score +3.77
#   slope_down_up  FELL at 16.01 s +0.92 m +0.057 m/s cv 0.281 CPG 2.06 Hz score -1.05
#   slope_up10     no fall         +2.07 m +0.104 m/s cv 0.073 CPG 2.27 Hz score +1.76
#   slope_down10   no fall         +1.08 m +0.054 m/s cv 0.109 CPG 1.96 Hz score +0.72
#   level_2ms_latency2 no fall         +3.06 m +0.153 m/s cv 0.006 CPG 2.07 Hz score +3.89
#   level_5ms_latency1 no fall         +2.90 m +0.145 m/s cv 0.004 CPG 2.11 Hz score +3.79
#   level_latency5_heavy_soft no fall         +0.65 m +0.032 m/s cv 0.499 CPG 2.88 Hz score +0.43
#   level_2ms_light_stiff_slippery no fall         +2.84 m +0.142 m/s cv 0.009 CPG 2.31 Hz score
#       +3.62
#   level_latency1_grippy no fall         +3.02 m +0.151 m/s cv 0.006 CPG 2.04 Hz score +3.89
#   slope_down_up_latency2 no fall         +1.18 m +0.059 m/s cv 0.255 CPG 2.06 Hz score +0.79
#   uneven_s1_latency1_noisy no fall         +2.84 m +0.142 m/s cv 0.018 CPG 2.10 Hz score +3.45
#   push_forward_latency2 no fall         +3.04 m +0.152 m/s cv 0.007 CPG 2.07 Hz score +3.88
#   random_1       no fall         +2.87 m +0.143 m/s cv 0.008 CPG 2.14 Hz score +3.67
#   random_3       no fall         +2.76 m +0.138 m/s cv 0.015 CPG 2.32 Hz score +3.41
# Isolated CPG (no feedback): 2.650 Hz, hip target +-0.447 rad, knee +-0.201 rad (before the joint
#     limits).
# How it was found (search runs, oldest first; warm starts seed a new study with the previous
#     study's best points):
#   study 'rt12' (search space v11, rollouts
#       level,slope_down_up,slope_up10,slope_down10,level_2ms_latency2,level_5ms_latency1,level_latency5_heavy_soft,level_2ms_light_stiff_slippery,level_latency1_grippy,slope_down_up_latency2,uneven_s1_latency1_noisy,push_forward_latency2,random_1,random_3
#       of 20.0 s):
#     241 trials, 1604 s wall, seed 32, 2 jobs, tpe, finished 2026-12-15 05:09 UTC, warm start
#         from preset '/tmp/exp/s7.yaml'
#       gait_search --trials 5000 --timeout 3000 --jobs 2 --seed 32 --storage
#           sqlite:////tmp/gs15/search.db --study rt12 --warm-start-preset /tmp/exp/s7.yaml
#           --search-only
#           hip_bandwidth,hip_damping_ratio,knee_bandwidth,knee_damping_ratio,ankle_bandwidth,ankle_damping_ratio,hip_roll_bandwidth,hip_roll_damping_ratio,ankle_roll_bandwidth,ankle_roll_damping_ratio,ankle_trunk_kp,ankle_trunk_kd,feedback_hip_position_gain,feedback_hip_velocity_gain,feedback_knee_position_gain,feedback_knee_velocity_gain
#           --scenarios
#           level,slope_down_up,slope_up10,slope_down10,level_2ms_latency2,level_5ms_latency1,level_latency5_heavy_soft,level_2ms_light_stiff_slippery,level_latency1_grippy,slope_down_up_latency2,uneven_s1_latency1_noisy,push_forward_latency2,random_1,random_3
#           --duration 20 --startup-trials 15
#       note: interrupted (SIGINT, Ctrl-C)
# Note: trial 235 (score +1.398; the best, trial 193, +1.657) was chosen with
#     bench/walking_envelope.py on held-out runs: of the four best trials screened (193, 180, 235,
#     154; the quick envelope, then the full one), 180 and 154 fell at the bottom of the 10 deg V
#     in 60 s runs, 193 and 235 crossed it, and 235 survived more of the robot timings (22 of 26
#     for 60 s against 21), all 15 uneven runs (193: 14) and more pushes, and walked level ground
#     at 0.149 m/s. The study held 15 numbers at the point of the previous default (kept as the
#     preset lockstep): the rhythm, the output mapping and the slope and heading terms. Its first
#     point took the 12 PD gains from a random draw (log-uniform around a swing leg's delay-safe
#     range) that had stood 2 ms of latency and a 5 ms period with that rhythm; /tmp/exp/s7.yaml
#     was the previous default with those gains.

cpg_node:
  ros__parameters:
    model: matsuoka                          # fixed by gait_search; base matsuoka
    tonic_input: 1.0                         # fixed by gait_search; base 5.0
    tau_membrane: 0.05812187777251009        # derived: from cpg_frequency_hz (probe); base 0.15
    tau_adaptation: 0.06540111703081336      # derived: adaptation_time_ratio * tau_membrane; base 0.1
    adaptation_gain: 5.108219820765622       # searched [1.5, 6]; base 3.0
    w_extensor_flexor: 2.6648375662404598    # derived: w_extensor_flexor_fraction between 1 + tau/tau' and 1 + beta; base 2.0
    w_hip_knee: 2.0773611147239395           # searched [0, 2.5]; base 1.0
    w_left_right: 2.1505963432175745         # searched [0.25, 4]; base 2.0
    w_knee_left_right: 0.0                   # fixed by gait_search; base 0.0
    adaptation_source: output                # fixed by gait_search; base output
    feedback_hip_position_gain: 2.8336130910773223 # searched [0, 4]; base 0.2
    feedback_hip_velocity_gain: 0.12759196275386678 # searched [0, 0.3]; base 0.2
    feedback_knee_position_gain: 0.43719181288946873 # searched [0, 2]; base 0.5
    feedback_knee_velocity_gain: 0.2500824058616628 # searched [0, 0.3]; base 0.5
    standing_hip_angle: -0.18958968805997917 # derived: = output_offset_hip; base 0.0
    standing_knee_angle: 0.31855046248369323 # derived: = output_offset_knee; base 0.0
    output_gain_hip: 1.2717298617500299      # derived: from hip_amplitude_rad (probe); base 1.0
    output_gain_knee: 0.6777856996317572     # derived: from knee_amplitude_rad (probe); base 1.0
    output_offset_hip: -0.18958968805997917  # searched [-0.25, 0.15]; base 0.0
    output_offset_knee: 0.31855046248369323  # searched [0, 0.6]; base 0.0
    integration_max_step: 0.002              # base 0.002

posture_controller_node:
  ros__parameters:
    hip_kp: 5.613172244716492                # derived: I w^2, w = hip_bandwidth (pd_gains); base 300.0
    hip_kd: 0.3012932665805894               # derived: 2 zeta I w, zeta = hip_damping_ratio; base 10.0
    knee_kp: 8.960926647275231               # derived: I w^2, w = knee_bandwidth (pd_gains); base 20.0
    knee_kd: 0.2120248478438876              # derived: 2 zeta I w, zeta = knee_damping_ratio; base 0.5
    ankle_kp: 3.7140311249775957             # derived: I w^2, w = ankle_bandwidth (pd_gains); base 50.0
    ankle_kd: 0.04337601424921572            # derived: 2 zeta I w, zeta = ankle_damping_ratio; base 1.0
    ankle_trunk_kp: 10.137166881247653       # searched [0, 60]; base 25.0
    ankle_trunk_kd: 0.6674863241957195       # searched [0, 5]; base 1.0
    hip_roll_kp: 4.256587145417182           # derived: I w^2, w = hip_roll_bandwidth (pd_gains); base 100.0
    hip_roll_kd: 0.47941432441421034         # derived: 2 zeta I w, zeta = hip_roll_damping_ratio; base 1.0
    ankle_roll_kp: 6.876799599453664         # derived: I w^2, w = ankle_roll_bandwidth (pd_gains); base 200.0
    ankle_roll_kd: 0.05380175643146818       # derived: 2 zeta I w, zeta = ankle_roll_damping_ratio; base 2.0
    ground_pitch_adaptation: 0.1630126150901297 # searched [0, 1]; not in base
    slope_lean_gain: 0.1407191572683136      # searched [0, 1.5]; not in base
    uphill_hip_flexion_gain: 1.9520203140836088 # searched [0, 2]; not in base
    uphill_knee_flexion_gain: 1.6500532435489919 # searched [0, 3]; not in base
    heading_gain: 0.3612873126545228         # searched [0, 0.5]; not in base
