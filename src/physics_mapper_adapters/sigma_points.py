"""Deterministic sigma points of a 6-DOF pose distribution (docs/connect_your_detector.md,
"Trackers").

A tracker gives one pose and its 6x6 covariance, in REP-103 order as
``geometry_msgs/PoseWithCovariance`` carries it: x, y, z (m), then a rotation vector about the
fixed axes of the frame (rad), i.e. a pose of offset (dp, dr) is ``(p + dp, exp(dr) * q)``.
The search needs several hypotheses per object (report Sec. III-A), so the distribution is
replaced by M = 2k + 1 poses (the symmetric sigma-point set of Julier and Uhlmann, with a free
centre weight W0):

    the mean, with probability W0;
    mean +- s sqrt(lambda_i) e_i for the k principal axes of largest variance (eigenvalues
    lambda_i, unit eigenvectors e_i of the covariance), each with probability (1 - W0) / (2k),
    where s = sqrt(k / (1 - W0)).

Their offsets (dp, dr) have weighted mean zero and weighted covariance the covariance restricted
to those k axes (all of it for M = 13). The probabilities sum to 1 and the mean is the most
probable hypothesis when W0 > (1 - W0) / (2k).
"""

import math

import numpy as np

from physics_mapper_demo.geometry import normalise_quaternion, quaternion_from_rotation_vector, quaternion_multiply

from .input_checks import check_covariance

#: Default number of hypotheses per pose (every axis of the 6x6 covariance).
DEFAULT_NUM_POINTS = 13
#: Default probability of the mean.
DEFAULT_MEAN_WEIGHT = 0.25


def check_settings(num_points, mean_weight):
    """@raise ValueError unless num_points is an odd integer in [1, 13] and mean_weight in (0, 1)"""
    if not (isinstance(num_points, int) and 1 <= num_points <= 13 and num_points % 2 == 1):
        raise ValueError("num_hypotheses is %r: must be an odd integer in [1, 13]" % (num_points,))
    if not (0.0 < mean_weight < 1.0):
        raise ValueError("mean_weight is %s: must be in (0, 1)" % mean_weight)


def principal_axes(covariance, count):
    """The ``count`` largest eigenvalues (clipped at 0) and their unit eigenvectors (columns),
    largest first, each vector's largest component made positive (a deterministic sign)."""
    values, vectors = np.linalg.eigh(covariance)
    order = np.argsort(-values, kind="stable")[:count]
    values, vectors = np.maximum(values[order], 0.0), vectors[:, order]
    signs = np.where(vectors[np.argmax(np.abs(vectors), axis=0), np.arange(count)] < 0.0, -1.0, 1.0)
    return values, vectors * signs


def sigma_points(position, orientation, covariance, num_points=DEFAULT_NUM_POINTS, mean_weight=DEFAULT_MEAN_WEIGHT):
    """The M = ``num_points`` hypotheses of one pose distribution, by the rule above.

    @param position (3,) mean position (m)
    @param orientation (4,) mean quaternion [x, y, z, w], unit
    @param covariance 36 values (row-major) or 6x6, REP-103 order, checked by check_covariance
    @param num_points M, odd, in [1, 13]
    @param mean_weight W0, in (0, 1); with M = 1 the mean has probability 1
    @return (positions (M, 3), orientations (M, 4), probabilities (M,)), the mean first, then
        the pairs +, - of each axis, largest variance first
    @raise ValueError on bad arguments
    """
    check_settings(num_points, mean_weight)
    c = check_covariance(covariance)
    position = np.asarray(position, dtype=float)
    orientation = normalise_quaternion(orientation)
    k = (num_points - 1) // 2
    offsets = np.zeros((1, 6))
    weights = [1.0]
    if k > 0:
        values, vectors = principal_axes(c, k)
        steps = math.sqrt(k / (1.0 - mean_weight)) * vectors * np.sqrt(values)
        offsets = np.vstack([offsets] + [np.stack([steps[:, i], -steps[:, i]]) for i in range(k)])
        weights = [mean_weight] + [(1.0 - mean_weight) / (2 * k)] * (2 * k)
    positions = position + offsets[:, :3]
    orientations = normalise_quaternion(quaternion_multiply(quaternion_from_rotation_vector(offsets[:, 3:]),
                                                            orientation))
    return positions, orientations, np.asarray(weights)
