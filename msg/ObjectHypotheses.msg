# The pose hypotheses of one dynamic object, as one per-object estimator (for example a
# particle filter's best particles) would publish them.
# header.frame_id: frame of the hypothesis poses; header.stamp: perception time.
Header header
# Unique instance name; also the tf frame published for its selected pose.
string object_id
# Key into the node's object_models parameter. Empty when `shapes` is given.
string model
# Inline geometry in the object frame (used when `model` is empty): BOX, SPHERE, CYLINDER
# (dimensions as in shape_msgs/SolidPrimitive) and CONE is not supported.
shape_msgs/SolidPrimitive[] shapes
# One pose per shape, in the object frame (same length as `shapes`).
geometry_msgs/Pose[] shape_poses
# Mass (kg). 0: the model's mass (1 kg for inline geometry).
float64 mass
# At least one hypothesis.
PoseHypothesis[] hypotheses
# Inline triangle meshes in the object frame (used when `model` is empty, alone or with
# `shapes`): each connected component of a mesh is one convex part (its convex hull).
shape_msgs/Mesh[] meshes
# One pose per mesh, in the object frame (same length as `meshes`).
geometry_msgs/Pose[] mesh_poses
# Optional (length 0 or 1): the estimator's own distribution of the pose, for example a particle
# filter's weighted mean and covariance over all its particles (not only the hypotheses sent),
# in header.frame_id; covariance in REP-103 order (x, y, z, rotation about the fixed x, y, z
# axes). When given it is the refinement's target (refine_use_estimate) instead of the
# hypotheses' weighted mean and covariance.
geometry_msgs/PoseWithCovariance[] estimate
