<!--
  Seven-link, ten-joint biped of Feng Kai (NUS 2006), thesis section 5.4, Table 5.1.

  Links (mass, principal inertia Ixx Iyy Izz, length), Table 5.1 verbatim:
    trunk  1.000 kg  0.500  0.050  0.500     kg m^2  0.120 m
    thigh  0.400 kg  0.005  0.005  0.0001    kg m^2  0.080 m
    shank  0.400 kg  0.005  0.005  0.0001    kg m^2  0.080 m
    foot   0.100 kg  0.001  0.001  0.000075  kg m^2  0.075 m (sole length)
  Total mass 1 + 2 (0.4 + 0.4 + 0.1) = 2.8 kg. Every <inertial> is explicit, so geoms carry no
  mass (inertiafromgeom is not used); there are exactly seven bodies with mass.

  Geometry the table leaves open (chosen here):
    - trunk centre of mass at the trunk body origin, hip joints 0.06 m below it (half the
      trunk length) and 0.04 m to each side (hip spacing 0.08 m);
    - thigh and shank centre of mass at mid-length;
    - foot: sole 0.075 m long, 0.05 m wide, ankle axes 0.02 m above the sole, straight above the
      sole centre; foot centre of mass 0.01 m above the sole. The foot body origin is the sole
      centre, so a foot wrench expressed in the foot frame gives the centre of pressure directly.
    - Two hinges of one physical link share its body (MuJoCo applies a body's joints in order,
      the first nearest the parent): hip roll then hip pitch on the thigh, ankle pitch then
      ankle roll on the foot. No massless connector bodies are needed.

  Axes (REP 103, x forward, y left, z up; right-handed positive rotation): roll joints about +x,
  pitch joints about +y. So hip pitch > 0 swings the thigh backward, knee > 0 is flexion, ankle
  pitch > 0 turns the toe down; the sole is level when trunk pitch + hip + knee + ankle = 0.

  Joint ranges (rad; degrees in brackets), hard stops of the mechanism:
    hip roll     -0.3491 .. 0.3491   [+-20]  lateral sway of the thesis' gait is a few degrees
    hip pitch    -0.5236 .. 0.5236   [+-30]  section 5.5.5
    knee          0      .. 0.8727   [0 .. 50] section 5.5.5, flexion only
    ankle pitch  -0.7854 .. 0.7854   [+-45]  keeps the sole level over the whole hip/knee range
    ankle roll   -0.3491 .. 0.3491   [+-20]
  Torque limits of the motors (N m): hip roll 10, hip pitch 10, knee 10, ankle pitch 5,
  ankle roll 5. The ankles need less: the largest useful ankle torque before the 0.075 m x
  0.05 m sole tips is about m g * 0.0375 m = 1 N m.

  Ground contact of the feet: the thesis' spring-damper ground (40000 N/m, 100 N s/m) is NOT
  MuJoCo's native contact; biped_sim.BipedSim computes it explicitly at the four sole corner
  sites of each foot (l_foot_contact_*, r_foot_contact_*) and disables the native contact of
  the foot geoms. The native foot contact defined here (class "foot") only serves users who
  open scene.xml in a plain viewer: its solref/solimp were calibrated (measured, standing
  under a holding PD) to the same static sinkage, 0.69 mm, but as a soft constraint it then
  bounces at about 24 rad/s instead of the thesis' sqrt(k / m) = 119.5 rad/s; see
  biped_sim/ground_contact.py for why the core does not use it.
  The trunk, thigh and knee geoms keep a native contact so that a fallen robot lies on the
  floor instead of sinking through it; they never touch the ground while the robot walks.
-->
<mujoco model="biped">
  <compiler angle="radian" autolimits="true"/>

  <!-- Physics step of the thesis (section 5.6, T_s = 0.5 ms). -->
  <option timestep="0.0005" integrator="Euler"/>

  <default>
    <default class="biped">
      <joint type="hinge" damping="0" armature="0" limited="true"/>
      <motor ctrllimited="true"/>
      <site group="4"/>
      <default class="hip_roll">
        <joint axis="1 0 0" range="-0.3491 0.3491"/>
        <motor ctrlrange="-10 10"/>
      </default>
      <default class="hip_pitch">
        <joint axis="0 1 0" range="-0.5236 0.5236"/>
        <motor ctrlrange="-10 10"/>
      </default>
      <default class="knee">
        <joint axis="0 1 0" range="0 0.8727"/>
        <motor ctrlrange="-10 10"/>
      </default>
      <default class="ankle_pitch">
        <joint axis="0 1 0" range="-0.7854 0.7854" pos="0 0 0.02"/>
        <motor ctrlrange="-5 5"/>
      </default>
      <default class="ankle_roll">
        <joint axis="1 0 0" range="-0.3491 0.3491" pos="0 0 0.02"/>
        <motor ctrlrange="-5 5"/>
      </default>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
      </default>
      <!-- Fall cushion: collides with the floor only (contype 0, conaffinity 1: no
           self-collision, as in the thesis' Yobotics model). -->
      <default class="collision">
        <geom contype="0" conaffinity="1" group="3" density="0" rgba="0.5 0.5 0.5 0.3"
              friction="0.8 0.005 0.0001"/>
      </default>
      <!-- Native sole contact, for the plain viewer only (BipedSim disables it). -->
      <default class="foot">
        <geom type="box" size="0.0375 0.025 0.005" pos="0 0 0.005" contype="0" conaffinity="1"
              group="3" density="0" friction="0.8 0.005 0.0001" solimp="0.9 0.9 0.001"
              solref="-450 -7" rgba="0.2 0.2 0.2 1"/>
      </default>
      <default class="contact_point">
        <site type="sphere" size="0.003" rgba="1 0.3 0.3 1" group="4"/>
      </default>
    </default>
  </default>

  <asset>
    <material name="body" rgba="0.75 0.75 0.8 1"/>
    <material name="limb" rgba="0.3 0.45 0.7 1"/>
    <material name="sole" rgba="0.15 0.15 0.15 1"/>
  </asset>

  <worldbody>
    <body name="trunk" pos="0 0 0.2387" childclass="biped">
      <freejoint name="root"/>
      <inertial pos="0 0 0" mass="1.0" diaginertia="0.5 0.05 0.5"/>
      <geom class="visual" type="box" size="0.03 0.05 0.06" material="body"/>
      <geom class="collision" type="box" size="0.03 0.05 0.06"/>
      <site name="imu" pos="0 0 0" size="0.01" type="box"/>

      <body name="l_thigh" pos="0 0.04 -0.06">
        <joint name="l_hip_roll" class="hip_roll"/>
        <joint name="l_hip_pitch" class="hip_pitch"/>
        <inertial pos="0 0 -0.04" mass="0.4" diaginertia="0.005 0.005 0.0001"/>
        <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.08" size="0.012"
              material="limb"/>
        <geom class="collision" type="capsule" fromto="0 0 -0.01 0 0 -0.07" size="0.012"/>
        <body name="l_shank" pos="0 0 -0.08">
          <joint name="l_knee" class="knee"/>
          <inertial pos="0 0 -0.04" mass="0.4" diaginertia="0.005 0.005 0.0001"/>
          <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.08" size="0.01"
                material="limb"/>
          <geom class="collision" type="sphere" size="0.014"/>
          <body name="l_foot" pos="0 0 -0.1">
            <joint name="l_ankle_pitch" class="ankle_pitch"/>
            <joint name="l_ankle_roll" class="ankle_roll"/>
            <inertial pos="0 0 0.01" mass="0.1" diaginertia="0.001 0.001 0.000075"/>
            <geom class="visual" type="box" size="0.0375 0.025 0.005" pos="0 0 0.005"
                  material="sole"/>
            <geom class="visual" type="box" size="0.006 0.012 0.008" pos="0 0 0.013"
                  material="limb"/>
            <geom name="l_sole" class="foot"/>
            <site name="l_foot" pos="0 0 0" size="0.0375 0.025 0.004" type="box"/>
            <site name="l_foot_contact_fl" class="contact_point" pos="0.0375 0.025 0"/>
            <site name="l_foot_contact_fr" class="contact_point" pos="0.0375 -0.025 0"/>
            <site name="l_foot_contact_bl" class="contact_point" pos="-0.0375 0.025 0"/>
            <site name="l_foot_contact_br" class="contact_point" pos="-0.0375 -0.025 0"/>
          </body>
        </body>
      </body>

      <body name="r_thigh" pos="0 -0.04 -0.06">
        <joint name="r_hip_roll" class="hip_roll"/>
        <joint name="r_hip_pitch" class="hip_pitch"/>
        <inertial pos="0 0 -0.04" mass="0.4" diaginertia="0.005 0.005 0.0001"/>
        <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.08" size="0.012"
              material="limb"/>
        <geom class="collision" type="capsule" fromto="0 0 -0.01 0 0 -0.07" size="0.012"/>
        <body name="r_shank" pos="0 0 -0.08">
          <joint name="r_knee" class="knee"/>
          <inertial pos="0 0 -0.04" mass="0.4" diaginertia="0.005 0.005 0.0001"/>
          <geom class="visual" type="capsule" fromto="0 0 0 0 0 -0.08" size="0.01"
                material="limb"/>
          <geom class="collision" type="sphere" size="0.014"/>
          <body name="r_foot" pos="0 0 -0.1">
            <joint name="r_ankle_pitch" class="ankle_pitch"/>
            <joint name="r_ankle_roll" class="ankle_roll"/>
            <inertial pos="0 0 0.01" mass="0.1" diaginertia="0.001 0.001 0.000075"/>
            <geom class="visual" type="box" size="0.0375 0.025 0.005" pos="0 0 0.005"
                  material="sole"/>
            <geom class="visual" type="box" size="0.006 0.012 0.008" pos="0 0 0.013"
                  material="limb"/>
            <geom name="r_sole" class="foot"/>
            <!-- Corner sites before the touch site here and after it in the left foot, so the
                 eight corners are consecutive site ids, read by the ground model as one block. -->
            <site name="r_foot_contact_fl" class="contact_point" pos="0.0375 0.025 0"/>
            <site name="r_foot_contact_fr" class="contact_point" pos="0.0375 -0.025 0"/>
            <site name="r_foot_contact_bl" class="contact_point" pos="-0.0375 0.025 0"/>
            <site name="r_foot_contact_br" class="contact_point" pos="-0.0375 -0.025 0"/>
            <site name="r_foot" pos="0 0 0" size="0.0375 0.025 0.004" type="box"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="l_hip_roll" joint="l_hip_roll" class="hip_roll"/>
    <motor name="l_hip_pitch" joint="l_hip_pitch" class="hip_pitch"/>
    <motor name="l_knee" joint="l_knee" class="knee"/>
    <motor name="l_ankle_pitch" joint="l_ankle_pitch" class="ankle_pitch"/>
    <motor name="l_ankle_roll" joint="l_ankle_roll" class="ankle_roll"/>
    <motor name="r_hip_roll" joint="r_hip_roll" class="hip_roll"/>
    <motor name="r_hip_pitch" joint="r_hip_pitch" class="hip_pitch"/>
    <motor name="r_knee" joint="r_knee" class="knee"/>
    <motor name="r_ankle_pitch" joint="r_ankle_pitch" class="ankle_pitch"/>
    <motor name="r_ankle_roll" joint="r_ankle_roll" class="ankle_roll"/>
  </actuator>

  <sensor>
    <!-- Trunk IMU (site "imu" at the trunk centre of mass, axes of the trunk). -->
    <framequat name="imu_orientation" objtype="site" objname="imu"/>
    <gyro name="imu_gyro" site="imu"/>
    <accelerometer name="imu_accelerometer" site="imu"/>
    <!-- Native sole contact force (plain viewer only; BipedSim reports the explicit
         spring-damper wrench instead). -->
    <touch name="l_foot_touch" site="l_foot"/>
    <touch name="r_foot_touch" site="r_foot"/>
  </sensor>

  <keyframe>
    <!-- Standing upright: knee flexed 0.1745 rad (10 deg) to stay off its stop, hip pitch and
         ankle pitch -0.0873 rad (-5 deg) each so the trunk is upright and the soles level
         (hip + knee + ankle = 0) with the ankles straight below the hips. Trunk height
         0.2387 m = 0.06 + 2 * 0.08 cos(5 deg) + 0.02 - 0.00069 (static sinkage m g / k). -->
    <key name="home"
         qpos="0 0 0.2387 1 0 0 0
               0 -0.0873 0.1745 -0.0873 0
               0 -0.0873 0.1745 -0.0873 0"/>
  </keyframe>
</mujoco>
