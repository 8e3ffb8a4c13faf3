"""From one tracker's pose and covariance to one object's hypotheses: what ``pose_adapter`` decides.

Each tracked object has its own topic of ``geometry_msgs/PoseWithCovarianceStamped`` (a Kalman
tracker per object, say) and its own identity, given in the ``~objects`` parameter. Every
message becomes one ``ObjectHypotheses``: the M sigma points of its covariance
(:mod:`.sigma_points`), the covariance itself as the estimate. A covariance not set (all zero)
or not usable (not finite, symmetric and positive semi-definite, as the node requires) gives
the pose alone, with probability 1, and no estimate; a pose the node would refuse drops the
message.
"""

import numpy as np

from . import problems
from .input_checks import covariance_problem, pose_problem
from .sigma_points import DEFAULT_MEAN_WEIGHT, DEFAULT_NUM_POINTS, check_settings, sigma_points


class TrackedObject(object):
    """One entry of ``~objects``: input topic, object id, model and output topic."""

    def __init__(self, topic, object_id, model, output):
        self.topic = topic
        self.object_id = object_id
        self.model = model
        self.output = output


def parse_tracked_objects(entries):
    """The ``~objects`` parameter: a non-empty list of {topic, id, model[, output]}, output
    defaulting to ``hypotheses/<id>``; ids and topics unique, ids non-empty without a leading '/'.

    @return [TrackedObject]
    @raise ValueError naming the entry (``objects[k].id``) and what is wrong
    """
    if not isinstance(entries, list) or not entries:
        raise ValueError("objects must be a non-empty list of {topic, id, model}, got %r" % (entries,))
    parsed = []
    for k, entry in enumerate(entries):
        where = "objects[%d]" % k
        if not isinstance(entry, dict):
            raise ValueError("%s must be a dictionary {topic, id, model}, got %r" % (where, entry))
        for key in ("topic", "id", "model"):
            if not isinstance(entry.get(key), str) or not entry.get(key):
                raise ValueError("%s.%s must be a non-empty string, got %r" % (where, key, entry.get(key)))
        if entry["id"].startswith("/"):
            raise ValueError("%s.id is '%s': an object id is a tf frame, without a leading '/'" % (where, entry["id"]))
        output = entry.get("output", "hypotheses/" + entry["id"])
        parsed.append(TrackedObject(entry["topic"], entry["id"], entry["model"], str(output)))
    for name in ("topic", "object_id"):
        values = [getattr(o, name) for o in parsed]
        duplicates = sorted(set(v for v in values if values.count(v) > 1))
        if duplicates:
            raise ValueError("objects: %s %s given more than once" % (name.replace("object_", ""), duplicates))
    return parsed


class PoseAdapter(object):
    """Sigma-point hypotheses of tracked poses, with the problems counted."""

    def __init__(self, num_points=DEFAULT_NUM_POINTS, mean_weight=DEFAULT_MEAN_WEIGHT):
        """@raise ValueError on a num_points or mean_weight sigma_points refuses"""
        check_settings(num_points, mean_weight)
        self.num_points = num_points
        self.mean_weight = mean_weight
        self.counter = problems.ProblemCounter()
        self.received = 0
        self.published = 0

    def adapt(self, position, quaternion, covariance, field="pose"):
        """Hypotheses of one tracked pose.

        @param position (x, y, z); @param quaternion (x, y, z, w); @param covariance 36 values
        @param field the path of the PoseWithCovariance in the message, for the problems
        @return (hypotheses [(position, quaternion, probability)], or None when the pose is bad
            and the message dropped; estimate (position, quaternion, 6x6) or None;
            [(Problem, new)])
        """
        self.received += 1
        bad = pose_problem(position, quaternion, field + ".pose")
        if bad is not None:
            return None, None, self.count([bad])
        c, bad = covariance_problem(covariance, field + ".covariance")
        found = self.count([bad] if bad is not None else [])
        self.published += 1
        quaternion = np.asarray(quaternion, dtype=float) / np.linalg.norm(quaternion)
        if c is None:
            return [(position, quaternion, 1.0)], None, found
        positions, orientations, weights = sigma_points(position, quaternion, c, self.num_points, self.mean_weight)
        return list(zip(positions, orientations, weights)), (positions[0], orientations[0], c), []

    def count(self, found):
        return [(p, self.counter.add(p)) for p in found]

    def status(self):
        """(name, value) pairs of the diagnostics."""
        return [("messages received", self.received), ("messages published", self.published),
                (problems.BAD_POSE, self.counter.counts[problems.BAD_POSE]),
                (problems.BAD_COVARIANCE, self.counter.counts[problems.BAD_COVARIANCE])]

