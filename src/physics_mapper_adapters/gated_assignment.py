"""Nearest-neighbour assignment within a gate (Hungarian method), for object identities."""

import math

import numpy as np
from scipy.optimize import linear_sum_assignment


def gated_assignment(previous, current, gate_m):
    """Match previous positions to current ones, each at most once.

    Among all matchings it takes the one with the most pairs closer than ``gate_m``, and among
    those the least total distance (scipy's ``linear_sum_assignment`` on the distances, with a
    pair beyond the gate costing more than any set of pairs within it). Deterministic: the same
    input gives the same pairs.

    @param previous (n, 3) positions (m)
    @param current (m, 3) positions (m), in the same frame
    @param gate_m largest distance of a pair (m), finite and > 0
    @return list of (i, j) with ``|previous[i] - current[j]| <= gate_m``, sorted by i
    @raise ValueError on a gate that is not finite and positive
    """
    if not (math.isfinite(gate_m) and gate_m > 0.0):
        raise ValueError("gate is %s m, must be finite and > 0" % gate_m)
    previous = np.asarray(previous, dtype=float).reshape(-1, 3)
    current = np.asarray(current, dtype=float).reshape(-1, 3)
    if len(previous) == 0 or len(current) == 0:
        return []
    distances = np.linalg.norm(previous[:, None, :] - current[None, :, :], axis=2)
    within = distances <= gate_m
    # Any matching has at most min(n, m) pairs within the gate, of total distance at most that
    # times the gate: one more pair within it always costs less.
    beyond = (min(distances.shape) + 1) * gate_m + 1.0
    rows, cols = linear_sum_assignment(np.where(within, distances, beyond))
    return sorted((int(i), int(j)) for i, j in zip(rows, cols) if within[i, j])
