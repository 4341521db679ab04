<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>node_support</name>
  <version>0.1.0</version>
  <description>What the nodes of the CPG biped share: ROS 2 parameters declared from a pure core's spec table
    and validated by the core, and pairing of input messages by stamp for sync mode.</description>
  <maintainer email="maintainers@cpg-biped.invalid">CPG biped maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
