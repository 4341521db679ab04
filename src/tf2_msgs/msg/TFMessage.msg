# A set of transforms, as on /tf and /tf_static: ROS 2's tf2_msgs/msg/TFMessage, the same
# definition field for field (so the same type hash), for machines whose ROS install has no
# tf2_msgs (the PyPI wheels). On a ROS install with tf2_msgs this package is not built.
geometry_msgs/TransformStamped[] transforms
