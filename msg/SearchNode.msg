# One configuration taken from the search queue (a node of the report's Fig. 4), in order.
uint8 VALID=1
uint8 COLLISION=2
uint8 UNSTABLE=3
# Valid, but its depth fit is below min_depth_fit: contradicted by the depth image.
uint8 MISMATCH=4
# Its settle was stopped at the jitter bound: its jitter already exceeded that of a valid
# configuration found before, so it cannot be selected; whether it is valid is not known.
uint8 BOUNDED=5
# 0-based rank of each object's hypothesis by decreasing probability (the report's code ijk
# minus one per digit), in the order of ConfigurationResult.object_ids. With the `fast`
# strategy the scene is split into independent clusters and each node is a configuration of
# one cluster only (see `cluster`): the ranks of objects outside that cluster are -1, and
# `probability` is that of the cluster's objects.
int32[] ranks
# p(C): product of the hypotheses' probabilities.
float64 probability
# Natural log of p(C), finite where p(C) over- or underflows a double.
float64 log_probability
uint8 outcome
# Total jitter (m) when the stability test ran, else 0.
float64 jitter
# p(C) >= T: its children were queued.
bool expanded
# The stability simulation actually ran for it (false when answered by a cache or rejected
# by the collision test).
bool simulated
# Human-readable reason, for example the colliding pair and its depth.
string detail
# Index of the independent cluster this configuration belongs to (0 when the scene is one
# cluster, always with the `paper` strategy).
int32 cluster
# Depth fit in [0, 1] against the depth image (docs/design.md, "Depth fit") for configurations
# found valid or mismatching; -1 when not scored (no depth image).
float64 depth_fit
