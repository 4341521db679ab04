<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>tf2_msgs</name>
  <version>0.1.0</version>
  <description>tf2_msgs/msg/TFMessage, with ROS 2 Jazzy's definition, for a machine whose ROS 2
    has no tf2_msgs (the PyPI wheels); scripts/setup builds it only there, so /tf and
    /tf_static interoperate with a ROS install (same type name, definition and hash).</description>
  <maintainer email="maintainers@cpg-biped.invalid">CPG biped maintainers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>

  <depend>geometry_msgs</depend>

  <exec_depend>rosidl_default_runtime</exec_depend>

  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
