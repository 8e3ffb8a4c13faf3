"""How often the selected map changes between consecutive cycles on a static scene.

A *flip* is what a user sees as the map jumping: between two consecutive valid maps, some
object's selected pose moves by more than ``threshold_m``, measured as the node's hysteresis
measures it (position distance plus 0.1 m per radian of rotation, the node's
``prefer_previous_distance_m`` with its default 5 cm). Cycles without a valid configuration have
no selection (the node shows a fallback) and are skipped, as the node's own "selection changes"
counter skips them; they are counted apart.
"""

import math

import numpy as np

#: The node's SelectionHysteresis::kMetresPerRadian.
METRES_PER_RADIAN = 0.1
#: The node's default prefer_previous_distance_m (m).
DEFAULT_THRESHOLD_M = 0.05


def pose_distance(position_a, orientation_a, position_b, orientation_b):
    """Position distance (m) plus METRES_PER_RADIAN times the rotation angle between the two."""
    dot = abs(float(np.dot(np.asarray(orientation_a, dtype=float), np.asarray(orientation_b, dtype=float))))
    angle = 2.0 * math.acos(min(1.0, dot))
    return float(np.linalg.norm(np.asarray(position_a, dtype=float) - np.asarray(position_b, dtype=float))) + \
        METRES_PER_RADIAN * angle


def count_flips(maps, threshold_m=DEFAULT_THRESHOLD_M):
    """Flips in a sequence of cycles.

    @param maps list of (valid, positions N x 3, orientations N x 4 [x, y, z, w]), one per cycle,
        objects in the same order in every cycle
    @return dict: ``cycles``, ``valid`` (cycles with a valid map), ``pairs`` (consecutive valid
        maps compared), ``flips`` (pairs where an object moved more than threshold_m),
        ``largest_move_m`` (over the pairs; 0 without any)
    """
    previous = None
    out = {"cycles": len(maps), "valid": 0, "pairs": 0, "flips": 0, "largest_move_m": 0.0}
    for valid, positions, orientations in maps:
        if not valid:
            continue
        out["valid"] += 1
        if previous is not None:
            move = max(pose_distance(pa, qa, pb, qb)
                       for pa, qa, pb, qb in zip(previous[0], previous[1], positions, orientations))
            out["pairs"] += 1
            out["flips"] += int(move > threshold_m)
            out["largest_move_m"] = max(out["largest_move_m"], move)
        previous = (positions, orientations)
    return out
