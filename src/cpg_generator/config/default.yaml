# default.yaml: found by gait_search, trial 235 of study 'rt12' (score +1.398; 239 complete
#     trials, seed 32, search space v11), chosen over the best trial on held-out runs
#     (bench/walking_envelope.py: docs/robot_timing.md, "How the default was found").
# A ROS 2 params file for cpg_node and posture_controller_node (--ros-args --params-file
#     default.yaml) and gait_eval (--params default.yaml).
# Base preset thesis: values marked searched, derived or fixed were set by the search, the others
#     are the base's. Floats rounded to 4 significant digits, units in brackets.
# Isolated CPG (no feedback): 2.650 Hz, hip target +-0.447 rad, knee +-0.201 rad (before the joint
#     limits).
# Its speed table (gait_table below): gait_search --model gait_table; its row at 0.149 m/s is the
#     gait above.
# Its slope terms (posture_controller_node, below): searched again later, so that on the 10 deg V
#     the CPG and the walk slow on the upslope (thesis Fig. 5.17/5.18).
# Its CPG feedback gains at the nominal row, hip_kd, knee_kd and slope terms: searched again
#     later, scored on late commands and stiff ground as well as the V.
# The command, the rollouts it was scored on and the search runs behind it: default.history.txt.

cpg_node:
  ros__parameters:
    model: matsuoka                      # fixed by gait_search; base matsuoka
    tonic_input: 1.0                     # [rad] fixed by gait_search; base 5.0
    adaptation_gain: 5.108               # searched [1.5, 6]; base 3.0
    w_extensor_flexor: 2.665             # derived: w_extensor_flexor_fraction between 1 + tau/tau' and 1 + beta; base 2.0
    w_hip_knee: 2.077                    # searched [0, 2.5]; base 1.0
    w_left_right: 2.151                  # searched [0.25, 4]; base 2.0
    w_knee_left_right: 0.0               # fixed by gait_search; base 0.0
    adaptation_source: output            # fixed by gait_search; base output
    integration_max_step: 0.002          # [s] base 0.002
    speed: 0.149                         # [m/s] nominal: the gait above, the table's row at 0.149
    max_acceleration: 0.2                # [m/s^2] the commanded speed is ramped at this
    # The gait table (cpg_generator.speed): rows by commanded speed, linear in between; 0 is
    # standing. Found by gait_search --model gait_table (default.history.txt, second part); the
    # row at 0.149 is study rt12's gait: tau_membrane from cpg_frequency_hz (probe), tau_adaptation
    # = adaptation_time_ratio * tau_membrane, the output gains from the probe's amplitudes, the
    # output offsets and feedback_hip_position_gain searched, the standing angles = the offsets
    # (thesis base: tau 0.15, tau' 0.1, gains 1, offsets 0, standing angles 0, K_hp 0.2).
    # K_hd, K_kp, K_kd (feedback_*_velocity/knee_position_gain): rt12's in every row but the
    # nominal one, searched again there (default.history.txt, fourth part; eq. 5.8-5.9).
    # The rows 0.20-0.30: searched again with the hip damping of now (fifth part).
    gait_table:
      speed:                      [     0.0,     0.05,      0.1,    0.149,      0.2,     0.25,      0.3]  # [m/s]
      tau_membrane:               [ 0.05812,  0.06751,  0.05812,  0.05812,  0.05499,  0.05648,  0.04936]  # [s]
      tau_adaptation:             [  0.0654,  0.07597,   0.0654,   0.0654,  0.06187,  0.06355,  0.05554]  # [s]
      output_gain_hip:            [     0.0,   0.5717,   0.8904,    1.272,    1.658,     1.75,     2.04]
      output_gain_knee:           [     0.0,    0.647,   0.6778,   0.6778,   0.6334,   0.4994,   0.4056]
      output_offset_hip:          [ -0.1896,  -0.2139,  -0.1896,  -0.1896,  -0.1781,  -0.1744,  -0.1767]  # [rad]
      output_offset_knee:         [  0.3186,   0.3186,   0.3186,   0.3186,   0.3309,   0.3263,   0.3456]  # [rad]
      standing_hip_angle:         [ -0.1896,  -0.2139,  -0.1896,  -0.1896,  -0.1781,  -0.1744,  -0.1767]  # [rad]
      standing_knee_angle:        [  0.3186,   0.3186,   0.3186,   0.3186,   0.3309,   0.3263,   0.3456]  # [rad]
      feedback_hip_position_gain: [   2.834,    2.418,    2.834,    2.834,    2.606,    2.504,    2.306]
      feedback_hip_velocity_gain: [  0.1276,   0.1276,   0.1276,   0.1393,   0.1276,   0.1276,   0.1276]  # [s]
      feedback_knee_position_gain: [  0.4372,   0.4372,   0.4372,   0.2728,   0.4372,   0.4372,   0.4372]
      feedback_knee_velocity_gain: [  0.2501,   0.2501,   0.2501,   0.1606,   0.2501,   0.2501,   0.2501]  # [s]

posture_controller_node:
  ros__parameters:
    hip_kp: 5.613                        # [N m/rad] derived: I w^2, w = hip_bandwidth (pd_gains); base 300.0
    hip_kd: 0.4505                       # [N m s/rad] derived: 2 zeta I w, zeta = hip_damping_ratio; base 10.0
    knee_kp: 8.961                       # [N m/rad] derived: I w^2, w = knee_bandwidth (pd_gains); base 20.0
    knee_kd: 0.2174                      # [N m s/rad] derived: 2 zeta I w, zeta = knee_damping_ratio; base 0.5
    ankle_kp: 3.714                      # [N m/rad] derived: I w^2, w = ankle_bandwidth (pd_gains); base 50.0
    ankle_kd: 0.04338                    # [N m s/rad] derived: 2 zeta I w, zeta = ankle_damping_ratio; base 1.0
    ankle_trunk_kp: 10.14                # [N m/rad] searched [0, 60]; base 25.0
    ankle_trunk_kd: 0.6675               # [N m s/rad] searched [0, 5]; base 1.0
    hip_roll_kp: 4.257                   # [N m/rad] derived: I w^2, w = hip_roll_bandwidth (pd_gains); base 100.0
    hip_roll_kd: 0.4794                  # [N m s/rad] derived: 2 zeta I w, zeta = hip_roll_damping_ratio; base 1.0
    ankle_roll_kp: 6.877                 # [N m/rad] derived: I w^2, w = ankle_roll_bandwidth (pd_gains); base 200.0
    ankle_roll_kd: 0.0538                # [N m s/rad] derived: 2 zeta I w, zeta = ankle_roll_damping_ratio; base 2.0
    # The slope terms: searched again (study v15slope, search space v15; default.history.txt,
    # third part), the rest held: rt12's values were 0.163, 0.1407, 1.952, 1.65 and no
    # downhill term.
    ground_pitch_adaptation: 0.2289      # [1 (per step)] searched [0, 1]; not in base
    slope_lean_gain: 0.02671             # [rad/rad] searched [0, 1.5]; not in base
    uphill_hip_flexion_gain: 2.119       # [rad/rad] searched [0, 3]; not in base
    uphill_knee_flexion_gain: 1.505      # [rad/rad] searched [0, 3]; not in base
    downhill_knee_flexion_gain: 1.061    # [rad/rad] searched [0, 2]; not in base
    heading_gain: 0.3613                 # [rad/rad] searched [0, 0.5]; not in base
