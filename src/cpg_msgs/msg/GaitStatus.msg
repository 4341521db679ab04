# Gait status of the walking biped from the simulator's ground truth, published by
# biped_sim_node once per control period. For metrics and monitoring: no controller reads it.
#
# header.stamp is sim time; header.frame_id is the world frame ("world").

std_msgs/Header header

# Which feet carry load: a foot becomes loaded above 5 N and unloaded below 2 N of normal force
# (hysteresis, biped_sim.gait_monitor).
uint8 STANCE_NONE=0
uint8 STANCE_LEFT=1
uint8 STANCE_RIGHT=2
uint8 STANCE_DOUBLE=3
uint8 stance

# Number of touchdowns (a foot going from unloaded to loaded) since the last reset.
uint32 touchdowns

# Trunk travel along the walking direction (world +x) since the last reset [m].
float64 distance

# Mean forward speed since the last reset: distance / sim time [m/s].
float64 speed

# Trunk height above the ground below it [m].
float64 trunk_height

# True once the robot has fallen (trunk too low or tilted too far); stays true until reset.
bool fallen

# Why it fell, e.g. "trunk height 0.142 m above the ground is below fall_height 0.150 m" or
# "trunk tilt 47.3 deg exceeds fall_tilt_deg 45.0"; empty if not fallen.
string fall_reason
