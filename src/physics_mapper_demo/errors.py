"""Errors of a configuration against the ground truth, as the report measures them (Sec. IV-B).

The report plots "the average per-object and the total configuration error" in cm of the
objects' centres: per object the Euclidean distance between the mapped and the true centre,
the total being their sum over the scene's objects.
"""

import numpy as np

from .geometry import rotation_angle


class ConfigurationError(object):
    """Per-object and total errors of one configuration (m and rad)."""

    def __init__(self, position_errors, rotation_errors):
        self.position_errors = np.asarray(position_errors, dtype=float)
        self.rotation_errors = np.asarray(rotation_errors, dtype=float)

    @property
    def total(self):
        """Sum of the per-object centre errors (m): the report's total configuration error."""
        return float(np.sum(self.position_errors))

    @property
    def mean(self):
        """Mean per-object centre error (m): the report's average object error."""
        return float(np.mean(self.position_errors)) if self.position_errors.size else 0.0


def configuration_error(positions, orientations, true_positions, true_orientations):
    """Errors of N poses against N true poses (same order).

    @param positions N x 3 (m); orientations N x 4 quaternions [x, y, z, w]
    @return ConfigurationError
    """
    positions = np.asarray(positions, dtype=float).reshape(-1, 3)
    true_positions = np.asarray(true_positions, dtype=float).reshape(-1, 3)
    if positions.shape != true_positions.shape:
        raise ValueError("configuration has %d poses, the ground truth %d" % (len(positions), len(true_positions)))
    position_errors = np.linalg.norm(positions - true_positions, axis=1)
    rotation_errors = rotation_angle(np.asarray(orientations, dtype=float).reshape(-1, 4),
                                     np.asarray(true_orientations, dtype=float).reshape(-1, 4))
    return ConfigurationError(position_errors, rotation_errors)
