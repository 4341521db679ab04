# Preset found by gait_search (gait_tools.gait_search); written 2026-12-13 07:15 UTC by:
#   gait_search --trials 0 --storage sqlite:////tmp/gs/search.db --study main3 --out
#       src/cpg_generator/config/level_fast.yaml
# A ROS 2 params file for cpg_node and posture_controller_node (--ros-args --params-file
#     level_fast.yaml) and gait_eval (--params level_fast.yaml).
# Base preset: thesis. Keys commented "searched", "derived" or "fixed" were set by the search, the
#     others are the base's.
# Objective: mean of the rollout scores (gait_tools.gait_search.rollout_score) over level,
#     slope_down_up, uneven_s1, uneven_s2, push_forward, push_backward, 10 s each.
# Best trial 473 of study 'main3' (551 complete trials), score +1.9501; its rollouts:
#   level          no fall         +1.09 m +0.109 m/s cv 0.014 CPG 2.17 Hz score +2.89
#   slope_down_up  no fall         +0.18 m +0.018 m/s cv 1.102 CPG 2.14 Hz score +0.35
#   uneven_s1      no fall         +0.96 m +0.096 m/s cv 0.581 CPG 2.12 Hz score +1.92
#   uneven_s2      no fall         +1.02 m +0.102 m/s cv 0.050 CPG 2.14 Hz score +2.51
#   push_forward   no fall         +1.06 m +0.106 m/s cv 0.168 CPG 2.16 Hz score +2.02
#   push_backward  no fall         +1.04 m +0.104 m/s cv 0.234 CPG 2.15 Hz score +2.01
# Isolated CPG (no feedback): 2.208 Hz, hip target +-0.471 rad, knee +-0.361 rad (before the joint
#     limits).
# How it was found (search runs, oldest first; warm starts seed a new study with the previous
#     study's best points):
#   study 'main1' (search space v2, rollouts
#       level,slope_down_up,uneven_s1,uneven_s2,push_forward,push_backward of 10.0 s):
#     478 trials, 1118 s wall, seed 1, 2 jobs, tpe, finished 2026-12-13 06:08 UTC
#       gait_search --trials 5000 --timeout 2400 --jobs 2 --seed 1 --storage
#           sqlite:////tmp/gs/search.db --study main1 --out /tmp/gs/main1.yaml
#       note: stopped by hand after 1118 s (2 running trials failed) to widen K_hp, w_lr and
#           ankle_kd, whose best values sat at their range ends, and to weight speed x2 (v2
#           objective: weight 1); provenance recorded afterwards
#   study 'main3' (search space v3, rollouts
#       level,slope_down_up,uneven_s1,uneven_s2,push_forward,push_backward of 10.0 s):
#     551 trials, 1621 s wall, seed 2, 2 jobs, tpe, finished 2026-12-13 06:35 UTC, warm start from
#         'main1'
#       gait_search --trials 5000 --timeout 1620 --jobs 2 --seed 2 --storage
#           sqlite:////tmp/gs/search.db --study main3 --warm-start main1 --out /tmp/gs/main3.yaml
#       note: provenance recorded afterwards

cpg_node:
  ros__parameters:
    model: matsuoka                          # fixed by gait_search; base matsuoka
    tonic_input: 1.0                         # fixed by gait_search; base 5.0
    tau_membrane: 0.054591080995231384       # derived: from cpg_frequency_hz (probe); base 0.15
    tau_adaptation: 0.1570734071459793       # derived: adaptation_time_ratio * tau_membrane; base 0.1
    adaptation_gain: 4.867029313019304       # searched [1.5, 6]; base 3.0
    w_extensor_flexor: 1.4993199816910194    # derived: w_extensor_flexor_fraction between 1 + tau/tau' and 1 + beta; base 2.0
    w_hip_knee: 1.7554178638746107           # searched [0, 2.5]; base 1.0
    w_left_right: 2.7636103853694394         # searched [0.25, 4]; base 2.0
    w_knee_left_right: 0.0                   # fixed by gait_search; base 0.0
    adaptation_source: output                # fixed by gait_search; base output
    feedback_hip_position_gain: 1.66767396331875 # searched [0, 4]; base 0.2
    feedback_hip_velocity_gain: 0.03914243166391552 # searched [0, 0.3]; base 0.2
    feedback_knee_position_gain: 0.38085827792204313 # searched [0, 2]; base 0.5
    feedback_knee_velocity_gain: 0.21565614652706064 # searched [0, 0.3]; base 0.5
    standing_hip_angle: -0.027638511132749205 # derived: = output_offset_hip; base 0.0
    standing_knee_angle: 0.022326427262107686 # derived: = output_offset_knee; base 0.0
    output_gain_hip: 1.1242278468048577      # derived: from hip_amplitude_rad (probe); base 1.0
    output_gain_knee: 0.9541957070024829     # derived: from knee_amplitude_rad (probe); base 1.0
    output_offset_hip: -0.027638511132749205 # searched [-0.25, 0.15]; base 0.0
    output_offset_knee: 0.022326427262107686 # searched [0, 0.6]; base 0.0
    integration_max_step: 0.002              # base 0.002

posture_controller_node:
  ros__parameters:
    hip_kp: 45.917882342443455               # searched [20, 400]; base 300.0
    hip_kd: 7.902696643729786                # searched [0.3, 15]; base 10.0
    knee_kp: 96.30593813014619               # searched [5, 200]; base 20.0
    knee_kd: 0.974822840939352               # searched [0.1, 8]; base 0.5
    ankle_kp: 21.081698980865013             # searched [2, 100]; base 50.0
    ankle_kd: 0.048188252207348944           # searched [0.01, 5]; base 1.0
    ankle_trunk_kp: 30.810002609869063       # searched [0, 60]; base 25.0
    ankle_trunk_kd: 1.920234566879463        # searched [0, 5]; base 1.0
    hip_roll_kp: 100.0                       # base 100.0
    hip_roll_kd: 1.0                         # base 1.0
    ankle_roll_kp: 200.0                     # base 200.0
    ankle_roll_kd: 2.0                       # base 2.0
