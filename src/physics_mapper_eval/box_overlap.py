"""Penetration depth of two boxes by the separating axis theorem, independent of ODE.

Fig. 3 asks which peg hypotheses overlap the walls of the hole. To count how many of those the
simulator rejects we need to know which overlap without asking the simulator: for two convex
boxes the smallest overlap of their projections over the 15 candidate axes (3 + 3 face normals,
9 edge cross products) is zero when they are apart and otherwise the depth by which one must
move to separate them.
"""

import numpy as np

from physics_mapper_demo.geometry import rotation_matrix


def box_axes(orientation):
    """Columns: the box's axes in the world."""
    return rotation_matrix(orientation)


def penetration_depth(centre_a, orientation_a, size_a, centre_b, orientation_b, size_b):
    """Overlap depth (m, >= 0) of two boxes given centres, quaternions [x, y, z, w], full sizes."""
    ra, rb = box_axes(orientation_a), box_axes(orientation_b)
    ha, hb = 0.5 * np.asarray(size_a, dtype=float), 0.5 * np.asarray(size_b, dtype=float)
    d = np.asarray(centre_b, dtype=float) - np.asarray(centre_a, dtype=float)
    axes = [ra[:, k] for k in range(3)] + [rb[:, k] for k in range(3)]
    for i in range(3):
        for j in range(3):
            c = np.cross(ra[:, i], rb[:, j])
            n = np.linalg.norm(c)
            if n > 1e-9:
                axes.append(c / n)
    depth = np.inf
    for axis in axes:
        extent_a = np.sum(ha * np.abs(ra.T.dot(axis)))
        extent_b = np.sum(hb * np.abs(rb.T.dot(axis)))
        overlap = extent_a + extent_b - abs(d.dot(axis))
        if overlap <= 0.0:
            return 0.0
        depth = min(depth, overlap)
    return float(depth)


def below_plane_depth(centre, orientation, size, height=0.0):
    """How far (m, >= 0) a box's lowest corner is below the plane z = height."""
    r = box_axes(orientation)
    half_extent_z = np.sum(0.5 * np.asarray(size, dtype=float) * np.abs(r[2, :]))
    return float(max(0.0, height - (centre[2] - half_extent_z)))
