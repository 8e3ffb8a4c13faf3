# Test copy of vision_msgs' ROS 1 (noetic) layout.
int64 id
float64 score
geometry_msgs/PoseWithCovariance pose
