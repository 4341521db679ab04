# Preset found by gait_search (gait_tools.gait_search); written 2026-12-13 07:15 UTC by:
#   gait_search --trials 0 --storage sqlite:////tmp/gs/search.db --study main4 --out
#       src/cpg_generator/config/default.yaml
# A ROS 2 params file for cpg_node and posture_controller_node (--ros-args --params-file
#     default.yaml) and gait_eval (--params default.yaml).
# Base preset: thesis. Keys commented "searched", "derived" or "fixed" were set by the search, the
#     others are the base's.
# Objective: mean of the rollout scores (gait_tools.gait_search.rollout_score) over level,
#     slope_down5, slope_up5, slope_down_up, uneven_s1, push_forward, push_backward, 12 s each.
# Best trial 9 of study 'main4' (249 complete trials), score +1.6605; its rollouts:
#   level          no fall         +1.13 m +0.094 m/s cv 0.006 CPG 2.20 Hz score +2.76
#   slope_down5    no fall         +0.92 m +0.077 m/s cv 2.336 CPG 2.10 Hz score +1.54
#   slope_up5      no fall         +0.91 m +0.075 m/s cv 1.739 CPG 2.12 Hz score +1.51
#   slope_down_up  no fall         +0.15 m +0.012 m/s cv 1.337 CPG 2.15 Hz score +0.25
#   uneven_s1      no fall         +1.08 m +0.090 m/s cv 0.477 CPG 2.19 Hz score +1.80
#   push_forward   no fall         +1.13 m +0.094 m/s cv 0.144 CPG 2.19 Hz score +1.88
#   push_backward  no fall         +1.13 m +0.094 m/s cv 0.131 CPG 2.19 Hz score +1.88
# Isolated CPG (no feedback): 2.199 Hz, hip target +-0.480 rad, knee +-0.353 rad (before the joint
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
#   study 'main4' (search space v3, rollouts
#       level,slope_down5,slope_up5,slope_down_up,uneven_s1,push_forward,push_backward of 12.0 s):
#     249 trials, 923 s wall, seed 3, 2 jobs, tpe, finished 2026-12-13 06:53 UTC, warm start from
#         'main3'
#       gait_search --trials 5000 --timeout 900 --jobs 2 --seed 3 --storage
#           sqlite:////tmp/gs/search.db --study main4 --scenarios
#           level,slope_down5,slope_up5,slope_down_up,uneven_s1,push_forward,push_backward
#           --duration 12 --warm-start main3 --warm-start-trials 10 --out /tmp/gs/main4.yaml

cpg_node:
  ros__parameters:
    model: matsuoka                          # fixed by gait_search; base matsuoka
    tonic_input: 1.0                         # fixed by gait_search; base 5.0
    tau_membrane: 0.054255686580069164       # derived: from cpg_frequency_hz (probe); base 0.15
    tau_adaptation: 0.14795799194334872      # derived: adaptation_time_ratio * tau_membrane; base 0.1
    adaptation_gain: 4.932901741916449       # searched [1.5, 6]; base 3.0
    w_extensor_flexor: 1.8054653709556672    # derived: w_extensor_flexor_fraction between 1 + tau/tau' and 1 + beta; base 2.0
    w_hip_knee: 1.8519749532307694           # searched [0, 2.5]; base 1.0
    w_left_right: 2.6540282182882238         # searched [0.25, 4]; base 2.0
    w_knee_left_right: 0.0                   # fixed by gait_search; base 0.0
    adaptation_source: output                # fixed by gait_search; base output
    feedback_hip_position_gain: 1.9075446239052398 # searched [0, 4]; base 0.2
    feedback_hip_velocity_gain: 0.0416435990155196 # searched [0, 0.3]; base 0.2
    feedback_knee_position_gain: 0.41121425631757297 # searched [0, 2]; base 0.5
    feedback_knee_velocity_gain: 0.17931387292877699 # searched [0, 0.3]; base 0.5
    standing_hip_angle: -0.0244030355224634  # derived: = output_offset_hip; base 0.0
    standing_knee_angle: 0.05255739458797193 # derived: = output_offset_knee; base 0.0
    output_gain_hip: 1.1501847290353342      # derived: from hip_amplitude_rad (probe); base 1.0
    output_gain_knee: 0.9288096911130767     # derived: from knee_amplitude_rad (probe); base 1.0
    output_offset_hip: -0.0244030355224634   # searched [-0.25, 0.15]; base 0.0
    output_offset_knee: 0.05255739458797193  # searched [0, 0.6]; base 0.0
    integration_max_step: 0.002              # base 0.002

posture_controller_node:
  ros__parameters:
    hip_kp: 37.80037169397797                # searched [20, 400]; base 300.0
    hip_kd: 6.8594675194298755               # searched [0.3, 15]; base 10.0
    knee_kp: 88.38256789084454               # searched [5, 200]; base 20.0
    knee_kd: 0.36953821407777465             # searched [0.1, 8]; base 0.5
    ankle_kp: 19.179369437831618             # searched [2, 100]; base 50.0
    ankle_kd: 0.10291177952491823            # searched [0.01, 5]; base 1.0
    ankle_trunk_kp: 36.95751861850313        # searched [0, 60]; base 25.0
    ankle_trunk_kd: 1.4458731896331938       # searched [0, 5]; base 1.0
    hip_roll_kp: 100.0                       # base 100.0
    hip_roll_kd: 1.0                         # base 1.0
    ankle_roll_kp: 200.0                     # base 200.0
    ankle_roll_kd: 2.0                       # base 2.0
