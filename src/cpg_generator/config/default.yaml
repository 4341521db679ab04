# Preset found by gait_search (gait_tools.gait_search); written 2026-12-13 10:05 UTC by:
#   gait_search --trials 0 --storage sqlite:////tmp/gs/search.db --study main5 --trial 261 --out
#       src/cpg_generator/config/default.yaml --note 'trial 261 (not the best score) was chosen
#       with bench/walking_envelope.py --quick on held-out seeds and push times, 2026-12-13 10:00
#       UTC: level 20 s 0.120 m/s (best trial 193: 0.089; main6'"'"'s best: 0.089; the previous
#       default, main4'"'"'s best: 0.095), no fall on +-5 and +-10 deg (193 falls on -10 deg),
#       pushes 34/40 survived (193: 37/40, previous default 30/40).'
# A ROS 2 params file for cpg_node and posture_controller_node (--ros-args --params-file
#     default.yaml) and gait_eval (--params default.yaml).
# Base preset: thesis. Keys commented "searched", "derived" or "fixed" were set by the search, the
#     others are the base's.
# Objective: mean of the rollout scores (gait_tools.gait_search.rollout_score) over level,
#     slope_down10, slope_up10, slope_down_up, slope_down5, slope_up5, uneven_s1, push_forward, 12
#     s each.
# Trial 261 of study 'main5' (283 complete trials; the best scores +1.7497), score +1.6469; its
#     rollouts:
#   level          no fall         +1.49 m +0.124 m/s cv 0.598 CPG 2.45 Hz score +2.08
#   slope_down10   no fall         +1.19 m +0.099 m/s cv 0.819 CPG 2.46 Hz score +1.98
#   slope_up10     no fall         +0.24 m +0.020 m/s cv 0.650 CPG 2.47 Hz score +0.40
#   slope_down_up  no fall         +0.86 m +0.071 m/s cv 1.048 CPG 2.67 Hz score +1.43
#   slope_down5    no fall         +1.33 m +0.111 m/s cv 0.483 CPG 2.32 Hz score +2.04
#   slope_up5      no fall         +0.98 m +0.082 m/s cv 0.287 CPG 2.66 Hz score +1.64
#   uneven_s1      no fall         +0.92 m +0.076 m/s cv 0.791 CPG 2.71 Hz score +1.53
#   push_forward   no fall         +1.49 m +0.124 m/s cv 0.639 CPG 2.45 Hz score +2.08
# Isolated CPG (no feedback): 2.660 Hz, hip target +-0.470 rad, knee +-0.298 rad (before the joint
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
# Note: trial 261 (not the best score) was chosen with bench/walking_envelope.py --quick on
#     held-out seeds and push times, 2026-12-13 10:00 UTC: level 20 s 0.120 m/s (best trial 193:
#     0.089; main6's best: 0.089; the previous default, main4's best: 0.095), no fall on +-5 and
#     +-10 deg (193 falls on -10 deg), pushes 34/40 survived (193: 37/40, previous default 30/40).

cpg_node:
  ros__parameters:
    model: matsuoka                          # fixed by gait_search; base matsuoka
    tonic_input: 1.0                         # fixed by gait_search; base 5.0
    tau_membrane: 0.04560116110671666        # derived: from cpg_frequency_hz (probe); base 0.15
    tau_adaptation: 0.05748064701692364      # derived: adaptation_time_ratio * tau_membrane; base 0.1
    adaptation_gain: 4.34242097549166        # searched [1.5, 6]; base 3.0
    w_extensor_flexor: 2.355825672229741     # derived: w_extensor_flexor_fraction between 1 + tau/tau' and 1 + beta; base 2.0
    w_hip_knee: 2.13491526232478             # searched [0, 2.5]; base 1.0
    w_left_right: 2.2370569905616073         # searched [0.25, 4]; base 2.0
    w_knee_left_right: 0.0                   # fixed by gait_search; base 0.0
    adaptation_source: output                # fixed by gait_search; base output
    feedback_hip_position_gain: 2.4126778894608023 # searched [0, 4]; base 0.2
    feedback_hip_velocity_gain: 0.07417602046680494 # searched [0, 0.3]; base 0.2
    feedback_knee_position_gain: 0.6586058949510335 # searched [0, 2]; base 0.5
    feedback_knee_velocity_gain: 0.17242615281518694 # searched [0, 0.3]; base 0.5
    standing_hip_angle: -0.10581343395994336 # derived: = output_offset_hip; base 0.0
    standing_knee_angle: 0.23218383012277588 # derived: = output_offset_knee; base 0.0
    output_gain_hip: 1.2061888580059843      # derived: from hip_amplitude_rad (probe); base 1.0
    output_gain_knee: 0.9324200052869847     # derived: from knee_amplitude_rad (probe); base 1.0
    output_offset_hip: -0.10581343395994336  # searched [-0.25, 0.15]; base 0.0
    output_offset_knee: 0.23218383012277588  # searched [0, 0.6]; base 0.0
    integration_max_step: 0.002              # base 0.002

posture_controller_node:
  ros__parameters:
    hip_kp: 31.074367362273254               # searched [20, 400]; base 300.0
    hip_kd: 3.9258475827477466               # searched [0.3, 15]; base 10.0
    knee_kp: 111.72608536755533              # searched [5, 200]; base 20.0
    knee_kd: 0.3847672867831432              # searched [0.1, 8]; base 0.5
    ankle_kp: 21.08475044388474              # searched [2, 100]; base 50.0
    ankle_kd: 0.054442696324736195           # searched [0.01, 5]; base 1.0
    ankle_trunk_kp: 32.016237939088576       # searched [0, 60]; base 25.0
    ankle_trunk_kd: 0.8949586122370408       # searched [0, 5]; base 1.0
    hip_roll_kp: 100.0                       # base 100.0
    hip_roll_kd: 1.0                         # base 1.0
    ankle_roll_kp: 200.0                     # base 200.0
    ankle_roll_kd: 2.0                       # base 2.0
    ground_pitch_adaptation: 0.24740895064546933 # searched [0, 1]; not in base
