"""The node's checks of a pose and a covariance (core::InputCheck), made before sending.

The node refuses a whole SceneHypotheses message for one bad value in it (README, "Subscribed
Topics"), so the adapters drop or correct the bad value themselves and the rest goes through.
"""

import math

import numpy as np

from . import problems
from .problems import Problem

#: Largest |coordinate| (m), | |q| - 1 | and |covariance entry| the node accepts.
MAX_COORDINATE_M = 1000.0
QUATERNION_TOLERANCE = 0.01
MAX_COVARIANCE = 1e6


def pose_problem(position, quaternion, field):
    """A BAD_POSE Problem for a pose the node would refuse (a coordinate not finite or beyond
    MAX_COORDINATE_M, a quaternion component not finite, a norm off 1 by more than
    QUATERNION_TOLERANCE), else None.

    @param position (x, y, z); @param quaternion (x, y, z, w); @param field the pose's path
    """
    for axis, value in zip("xyz", position):
        if not (math.isfinite(value) and abs(value) <= MAX_COORDINATE_M):
            return Problem(problems.BAD_POSE, "%s.position.%s" % (field, axis),
                           "is %s, must be finite and within %g m" % (value, MAX_COORDINATE_M))
    for axis, value in zip("xyzw", quaternion):
        if not math.isfinite(value):
            return Problem(problems.BAD_POSE, "%s.orientation.%s" % (field, axis), "is %s, must be finite" % value)
    norm = math.sqrt(sum(v * v for v in quaternion))
    if abs(norm - 1.0) > QUATERNION_TOLERANCE:
        return Problem(problems.BAD_POSE, "%s.orientation" % field,
                       "has norm %.6g, must be within %g of 1" % (norm, QUATERNION_TOLERANCE))
    return None


def check_covariance(covariance):
    """The covariance as a symmetric 6x6 array, after the node's own checks (finite, symmetric
    and positive semi-definite within 1e-9 of its largest entry).

    @param covariance 36 values, row-major, or a 6x6 array
    @raise ValueError naming the entry or the property that fails
    """
    c = np.asarray(covariance, dtype=float).reshape(6, 6)
    for index, value in enumerate(c.reshape(36)):
        if not math.isfinite(value):
            raise ValueError("covariance[%d] is not finite (%s)" % (index, value))
    tolerance = 1e-9 * max(1.0, float(np.max(np.abs(c))))
    asymmetry = np.abs(c - c.T)
    if np.max(asymmetry) > tolerance:
        r, k = np.unravel_index(int(np.argmax(asymmetry)), (6, 6))
        raise ValueError("covariance is not symmetric (entries %d and %d: %s and %s)" %
                         (6 * r + k, 6 * k + r, c[r, k], c[k, r]))
    c = 0.5 * (c + c.T)
    smallest = float(np.linalg.eigvalsh(c)[0])
    if smallest < -tolerance:
        raise ValueError("covariance is not positive semi-definite (smallest eigenvalue %s)" % smallest)
    return c



def covariance_problem(values, field):
    """(symmetric 6x6 covariance or None, BAD_COVARIANCE Problem or None) of 36 row-major
    values; all zero means "not set": (None, None)."""
    values = np.asarray(values, dtype=float).reshape(-1)
    if values.size != 36:
        return None, Problem(problems.BAD_COVARIANCE, field, "has %d entries, must have 36" % values.size)
    if not np.any(values):
        return None, None
    big = np.flatnonzero(~(np.abs(values) <= MAX_COVARIANCE))
    if big.size:
        return None, Problem(problems.BAD_COVARIANCE, "%s[%d]" % (field, big[0]),
                             "is %s, must be finite and within %g" % (values[big[0]], MAX_COVARIANCE))
    try:
        return check_covariance(values), None
    except ValueError as e:
        return None, Problem(problems.BAD_COVARIANCE, field, str(e).replace("covariance ", "", 1))
