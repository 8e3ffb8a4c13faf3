# Test copy of vision_msgs' ROS 1 (noetic) layout: what a detector with vision_msgs installed
# sends. Kept apart from the package's own copy (physics_mapper_adapters.message_classes).
Header header
Detection3D[] detections
