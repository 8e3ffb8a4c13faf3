# Test copy of vision_msgs' ROS 1 (noetic) layout.
Header header
ObjectHypothesisWithPose[] results
BoundingBox3D bbox
sensor_msgs/PointCloud2 source_cloud
