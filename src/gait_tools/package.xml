<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>gait_tools</name>
  <version>0.1.0</version>
  <description>In-process walking harness (gait_eval), parameter search (gait_search), rosbag2 recorder, gait report and inspection tools for the CPG biped.</description>
  <maintainer email="maintainers@cpg-biped.invalid">CPG biped maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>cpg_msgs</exec_depend>
  <exec_depend>node_support</exec_depend>
  <exec_depend>cpg_generator</exec_depend>
  <exec_depend>biped_sim</exec_depend>
  <exec_depend>posture_controller</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
