# Full neural state of the four-oscillator central pattern generator (CPG) that drives the
# hip and knee pitch joints (thesis eq. 5.1-5.9), published by cpg_node once per update.
#
# header.stamp is the stamp of the /joint_states message this update answers (sim time in
# sync mode), so a CpgState can be paired with the state and the targets it produced.
# header.frame_id is empty: nothing here is spatial.
#
# Every per-oscillator array has the length of oscillator_names, in that order. With the
# thesis CPG that is 4: the oscillators driving l_hip_pitch, l_knee, r_hip_pitch, r_knee.
#
# Neural quantities are in rad, as the parameters' tonic input u0 is: eq. 5.6-5.7 read
# y_e - y_f as a joint angle; `output` is the joint target after the output gain and offset.
# For model "matsuoka" the fields are the Matsuoka neuron variables of eq. 5.1-5.3.
# For model "van_der_pol" (thesis appendix A) there is one oscillator state x per joint:
# u_extensor = x, v_extensor = dx/dt [1/s], y_extensor = x (before mapping to the joint
# range); the *_flexor and feedback_* arrays are zero.

std_msgs/Header header

# CPG model: "matsuoka" or "van_der_pol".
string model

# The joint each oscillator drives, e.g. "l_hip_pitch".
string[] oscillator_names

# Membrane potential u of the extensor / flexor neuron (eq. 5.1).
float64[] u_extensor
float64[] u_flexor

# Self-adaptation state v of the extensor / flexor neuron (eq. 5.2).
float64[] v_extensor
float64[] v_flexor

# Firing rate y = max(0, u) of the extensor / flexor neuron (eq. 5.3).
float64[] y_extensor
float64[] y_flexor

# Sensory feedback feed_e, feed_f entering eq. 5.1 (eq. 5.8-5.9); zero in swing.
float64[] feedback_extensor
float64[] feedback_flexor

# True where the oscillator's leg is in stance, so its feedback is active (section 5.5.2).
bool[] feedback_active

# Joint target theta_hat = y_e - y_f (eq. 5.6-5.7) after output gain and offset [rad].
float64[] output

# Tonic (external excitatory) input u0 of eq. 5.1.
float64 tonic_input

# Oscillation frequency estimated from the hip output's zero up-crossings [Hz];
# 0 until two crossings have been seen.
float64 frequency

# Whether the speed is commanded: false when the preset has no gait table (cpg_generator.speed);
# both speeds are then 0.
bool speed_commanded

# Forward speed commanded (/cmd_vel, the speed parameter or its speed_schedule) and the ramped
# speed the gait table is read at [m/s].
float64 commanded_speed
float64 speed
