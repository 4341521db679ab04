# The default preset until gait_search v11 (kept as 'lockstep'): found for the graph's 1 ms
# lockstep without latency, in which it walks the whole envelope and its CPG slows on the 10 deg
# upslope (thesis Fig. 5.18); it falls with 2 ms of command latency or a 2 ms control period
# (docs/robot_timing.md). Its header, as written when it was found:
#
# Preset found by gait_search (gait_tools.gait_search); written 2026-12-13 12:52 UTC by:
#   gait_search --trials 0 --storage sqlite:////tmp/gs/search.db --study main8 --trial 6 --out
#       src/cpg_generator/config/default.yaml --note 'trial 6 (a warm-start point from main7,
#       score +1.909; the best, trial 154, +1.970) was chosen with bench/walking_envelope.py on
#       held-out runs, 2026-12-13 12:35-12:47 UTC: of the six best trials screened (60 s level,
#       the 10 deg V with 1 m and 2 m downhill, +10 deg for 60 s, -10 and +5 deg, 5 mm uneven seed
#       4, three 0.6 N s pushes), trials 6 and 5 survived every run and trial 6 walked level
#       ground at 0.106 m/s (trial 5: 0.101, trial 154: 0.096, below the 0.10 target); the full
#       envelope of trial 6 then met every walking target.'
# A ROS 2 params file for cpg_node and posture_controller_node (--ros-args --params-file
#     default.yaml) and gait_eval (--params default.yaml).
# Base preset: thesis. Keys commented "searched", "derived" or "fixed" were set by the search, the
#     others are the base's.
# Objective: mean of the rollout scores (gait_tools.gait_search.scoring.rollout_score) over level,
#     slope_down10, slope_up10, slope_down_up, slope_down_up_long, uneven_s1, push_forward, 30 s
#     each.
# Trial 6 of study 'main8' (207 complete trials; the best scores +1.9704), score +1.9086; its
#     rollouts:
#   level          no fall         +3.15 m +0.105 m/s cv 0.002 CPG 2.16 Hz score +3.00
#   slope_down10   no fall         +1.85 m +0.062 m/s cv 0.076 CPG 2.08 Hz score +1.38
#   slope_up10     no fall         +1.45 m +0.048 m/s cv 0.122 CPG 1.97 Hz score +0.97
#   slope_down_up  no fall         +1.59 m +0.053 m/s cv 0.201 CPG 2.01 Hz score +1.06
#   slope_down_up_long no fall         +1.80 m +0.060 m/s cv 0.159 CPG 2.08 Hz score +1.20
#   uneven_s1      no fall         +3.10 m +0.103 m/s cv 0.024 CPG 2.15 Hz score +2.77
#   push_forward   no fall         +3.14 m +0.105 m/s cv 0.003 CPG 2.16 Hz score +2.98
# Isolated CPG (no feedback): 2.650 Hz, hip target +-0.447 rad, knee +-0.201 rad (before the joint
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
#   study 'main5' (search space v4, rollouts
#       level,slope_down10,slope_up10,slope_down_up,slope_down5,slope_up5,uneven_s1,push_forward
#       of 12.0 s):
#     283 trials, 1895 s wall, seed 4, 2 jobs, tpe, finished 2026-12-13 09:03 UTC, warm start from
#         'main4'
#       gait_search --trials 5000 --timeout 2700 --jobs 2 --seed 4 --storage
#           sqlite:////tmp/gs/search.db --study main5 --scenarios
#           level,slope_down10,slope_up10,slope_down_up,slope_down5,slope_up5,uneven_s1,push_forward
#           --duration 12 --warm-start main4 --warm-start-trials 10 --out /tmp/gs/main5.yaml
#       note: stopped by hand (Ctrl-C) after 1895 s to add slope_lean_gain (search space v5, study
#           main6); provenance recorded afterwards
#   study 'main7' (search space v6, rollouts
#       level,slope_down10,slope_up10,slope_down_up,slope_down5,slope_up5,uneven_s1,push_forward
#       of 20.0 s):
#     340 trials, 2713 s wall, seed 7, 2 jobs, tpe, finished 2026-12-13 12:05 UTC, warm start from
#         'main5'
#       gait_search --trials 5000 --timeout 2700 --jobs 2 --seed 7 --storage
#           sqlite:////tmp/gs/search.db --study main7 --scenarios
#           level,slope_down10,slope_up10,slope_down_up,slope_down5,slope_up5,uneven_s1,push_forward
#           --duration 20 --warm-start main5 --warm-start-trials 20 --startup-trials 20 --out
#           /tmp/gs/main7.yaml
#   study 'main8' (search space v7, rollouts
#       level,slope_down10,slope_up10,slope_down_up,slope_down_up_long,uneven_s1,push_forward of
#       30.0 s):
#     207 trials, 2719 s wall, seed 8, 2 jobs, tpe, finished 2026-12-13 12:51 UTC, warm start from
#         'main7'
#       gait_search --trials 5000 --timeout 2700 --jobs 2 --seed 8 --storage
#           sqlite:////tmp/gs/search.db --study main8 --scenarios
#           level,slope_down10,slope_up10,slope_down_up,slope_down_up_long,uneven_s1,push_forward
#           --duration 30 --warm-start main7 --warm-start-trials 20 --startup-trials 20 --out
#           /tmp/gs/main8.yaml
# Note: trial 6 (a warm-start point from main7, score +1.909; the best, trial 154, +1.970) was
#     chosen with bench/walking_envelope.py on held-out runs, 2026-12-13 12:35-12:47 UTC: of the
#     six best trials screened (60 s level, the 10 deg V with 1 m and 2 m downhill, +10 deg for 60
#     s, -10 and +5 deg, 5 mm uneven seed 4, three 0.6 N s pushes), trials 6 and 5 survived every
#     run and trial 6 walked level ground at 0.106 m/s (trial 5: 0.101, trial 154: 0.096, below
#     the 0.10 target); the full envelope of trial 6 then met every walking target.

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
    feedback_hip_position_gain: 3.0765928095252426 # searched [0, 4]; base 0.2
    feedback_hip_velocity_gain: 0.09764725032895785 # searched [0, 0.3]; base 0.2
    feedback_knee_position_gain: 0.15834117556190533 # searched [0, 2]; base 0.5
    feedback_knee_velocity_gain: 0.2936952265637361 # searched [0, 0.3]; base 0.5
    standing_hip_angle: -0.18958968805997917 # derived: = output_offset_hip; base 0.0
    standing_knee_angle: 0.31855046248369323 # derived: = output_offset_knee; base 0.0
    output_gain_hip: 1.2717298617500299      # derived: from hip_amplitude_rad (probe); base 1.0
    output_gain_knee: 0.6777856996317572     # derived: from knee_amplitude_rad (probe); base 1.0
    output_offset_hip: -0.18958968805997917  # searched [-0.25, 0.15]; base 0.0
    output_offset_knee: 0.31855046248369323  # searched [0, 0.6]; base 0.0
    integration_max_step: 0.002              # base 0.002

posture_controller_node:
  ros__parameters:
    hip_kp: 31.740287632717152               # searched [20, 400]; base 300.0
    hip_kd: 6.422689585470506                # searched [0.3, 15]; base 10.0
    knee_kp: 146.9248931408085               # searched [5, 200]; base 20.0
    knee_kd: 0.35487691187316267             # searched [0.1, 8]; base 0.5
    ankle_kp: 13.882174074646558             # searched [2, 100]; base 50.0
    ankle_kd: 0.07356258316760217            # searched [0.01, 5]; base 1.0
    ankle_trunk_kp: 33.49720911809053        # searched [0, 60]; base 25.0
    ankle_trunk_kd: 1.128918786923924        # searched [0, 5]; base 1.0
    hip_roll_kp: 100.0                       # base 100.0
    hip_roll_kd: 1.0                         # base 1.0
    ankle_roll_kp: 200.0                     # base 200.0
    ankle_roll_kd: 2.0                       # base 2.0
    ground_pitch_adaptation: 0.1630126150901297 # searched [0, 1]; not in base
    slope_lean_gain: 0.1407191572683136      # searched [0, 1.5]; not in base
    uphill_hip_flexion_gain: 1.9520203140836088 # searched [0, 2]; not in base
    uphill_knee_flexion_gain: 1.6500532435489919 # searched [0, 3]; not in base
    heading_gain: 0.3612873126545228         # searched [0, 0.5]; not in base
