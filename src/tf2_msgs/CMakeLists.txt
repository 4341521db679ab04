cmake_minimum_required(VERSION 3.8)
project(tf2_msgs)

# Only TFMessage, with ROS 2's definition: built by scripts/setup where no other tf2_msgs
# exists (the PyPI wheels hold none); a ROS install's own tf2_msgs is used where it does.
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(geometry_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/TFMessage.msg"
  DEPENDENCIES geometry_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
