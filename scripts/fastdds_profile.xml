<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS participant profile of this workspace, exported by scripts/env.sh as
  FASTRTPS_DEFAULT_PROFILES_FILE (the variable Fast DDS 2.14, ROS 2 Jazzy's, reads) unless
  you set your own. It changes two things:
  - each participant re-announces itself every 0.25 s instead of every 3 s, so a participant
    that was running before the others (the recorder, a test's node) meets them within about
    0.25 s rather than up to 3.5 s;
  - each reliable writer sends a heartbeat every 0.1 s instead of every 3 s, so a sample a
    reader missed (a busy recorder's shared-memory queue overflowed) is repaired within about
    0.1 s rather than 3 s: the recorder, draining its queues after SIGINT, still gets it.
  No locator, peer or
  transport is set here: ROS_AUTOMATIC_DISCOVERY_RANGE (LOCALHOST in every script here) and
  ROS_STATIC_PEERS still decide where discovery goes; rmw_fastrtps applies them on top of this
  profile.
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name="cpg_biped_participant" is_default_profile="true">
    <rtps>
      <builtin>
        <discovery_config>
          <leaseAnnouncement>
            <sec>0</sec>
            <nanosec>250000000</nanosec>
          </leaseAnnouncement>
        </discovery_config>
      </builtin>
    </rtps>
  </participant>
  <data_writer profile_name="cpg_biped_writer" is_default_profile="true">
    <times>
      <heartbeatPeriod>
        <sec>0</sec>
        <nanosec>100000000</nanosec>
      </heartbeatPeriod>
    </times>
  </data_writer>
</profiles>
