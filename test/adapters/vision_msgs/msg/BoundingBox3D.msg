# Test copy of vision_msgs' ROS 1 (noetic) layout.
geometry_msgs/Pose center
geometry_msgs/Vector3 size
