<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>spec_parameters</name>
  <version>0.1.0</version>
  <description>Declares a node's ROS 2 parameters from a pure core's table of parameter specs
    (description, unit, range, run-time changeable) and validates every change with the
    core's own validator, so bad values are rejected with the name, value and range.</description>
  <maintainer email="maintainers@cpg-biped.invalid">CPG biped maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
