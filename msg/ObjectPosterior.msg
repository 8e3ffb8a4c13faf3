# The physics posterior of one object (ConfigurationResult.posteriors, docs/design.md).
string object_id
# p(h | the configuration is physically valid) per hypothesis, indexed like the object's
# hypotheses as sent: the sum of p(C) over the valid configurations tested that contain it,
# divided by the sum over all valid configurations tested. Sums to 1; empty when no valid
# configuration (of the object's independent cluster) was tested. With propose_hypotheses the
# node's own proposals follow the hypotheses as sent.
float64[] probabilities
# Posterior-weighted mean pose (the prior-weighted mean when `probabilities` is empty).
geometry_msgs/Pose mean
