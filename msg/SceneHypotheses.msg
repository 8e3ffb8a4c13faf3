# All hypotheses of a scene at once.
# header.frame_id: frame of the static objects' poses (and of each object's hypotheses whose
# own header.frame_id is empty); header.stamp: perception time, copied to the result.
Header header
ObjectHypotheses[] objects
# Static objects in addition to the node's static_world parameter.
StaticObject[] static_objects
