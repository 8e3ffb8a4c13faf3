# One pose hypothesis of an object with its posterior probability (report Sec. III-A).
# The pose is in the frame of the enclosing ObjectHypotheses header.
geometry_msgs/Pose pose
# Posterior probability or particle weight, finite and >= 0. Used as given (it need not sum
# to one over an object's hypotheses) unless the node normalises.
float64 probability
