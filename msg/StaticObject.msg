# A fixed compound of the environment (it never moves), in addition to the configured static
# world. Its geometry is either a model from the node's object_models or inline shapes.
string object_id
# Key into object_models; empty when `shapes` is given.
string model
shape_msgs/SolidPrimitive[] shapes
# One pose per shape, in the static object's frame.
geometry_msgs/Pose[] shape_poses
# Pose of the static object's frame in the frame of the enclosing SceneHypotheses header.
geometry_msgs/Pose pose
# Inline triangle meshes (used when `model` is empty, alone or with `shapes`): each connected
# component is one convex part.
shape_msgs/Mesh[] meshes
# One pose per mesh, in the static object's frame.
geometry_msgs/Pose[] mesh_poses
