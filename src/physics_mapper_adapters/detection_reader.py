"""Object instances of one ``vision_msgs/Detection3DArray``, checked (docs/connect_your_detector.md).

Works on any object with the message's attributes (a generated class, one built at run time
from a publisher's definition, or a test double); imports no ROS. Two layouts of a result are
read: the ROS 1 one (``ObjectHypothesisWithPose { int64 id; float64 score; PoseWithCovariance
pose }``) and the later one (``{ ObjectHypothesis hypothesis { string class_id; float64 score };
PoseWithCovariance pose }``). Class ids are compared as strings (``7`` and ``'7'`` alike).

Each ``Detection3D`` is one object instance and its results are its hypotheses. The instance's
class is that of its highest-scoring result of a known class; its probabilities come from the
scores by :mod:`.score_rule`; its estimate is the pose and covariance of its most probable
result with a covariance set (not all zero).
"""

import collections
import math

import numpy as np

from . import problems
from .input_checks import covariance_problem, pose_problem
from .problems import Problem
from .score_rule import probabilities

#: One readable result: its index j in results[], class id (string), score, pose and 6x6
#: covariance (None when not set or not usable).
Result = collections.namedtuple("Result", "index class_id score position quaternion covariance")


class Instance(object):
    """One detected object: its model and hypotheses, the fields of ObjectHypotheses."""

    def __init__(self, index, class_id, model, hypotheses, estimate):
        self.index = index  #: k of detections[k]
        self.class_id = class_id
        self.model = model
        #: list of (position (3,), quaternion (4,), probability), in the order of the results kept
        self.hypotheses = hypotheses
        #: (position, quaternion, 6x6 covariance) or None
        self.estimate = estimate

    @property
    def position(self):
        """Position of the most probable hypothesis: where the object is, for its identity."""
        return max(self.hypotheses, key=lambda h: h[2])[0]


def class_and_score(result):
    """(class id as a string, score) of one result, in either layout.
    @raise AttributeError for a result of neither layout"""
    if hasattr(result, "hypothesis"):
        return str(result.hypothesis.class_id), result.hypothesis.score
    return str(result.id), result.score


def read_result(result, j, field):
    """(Result or None when it cannot be a hypothesis, [Problem]) of ``results[j]`` at ``field``."""
    class_id, score = class_and_score(result)
    if not math.isfinite(score):
        return None, [Problem(problems.BAD_SCORE, field + ".score", "is %s" % score)]
    p, q = result.pose.pose.position, result.pose.pose.orientation
    position, quaternion = np.array([p.x, p.y, p.z]), np.array([q.x, q.y, q.z, q.w])
    bad = pose_problem(position, quaternion, field + ".pose.pose")
    if bad is not None:
        return None, [bad]
    covariance, bad = covariance_problem(result.pose.covariance, field + ".pose.covariance")
    read = Result(j, class_id, float(score), position, quaternion / np.linalg.norm(quaternion), covariance)
    return read, [bad] if bad else []


def choose_class(results, class_models, field, unavailable=None):
    """The instance's class id among its readable results (highest score of a known class),
    with a Problem per result of an unknown or a second class.

    @param results [(j, class id, score)]
    @param unavailable dict class id -> model of classes whose model the node does not have
    @return (class id or None, [Problem])
    """
    found = []
    known = [r for r in results if r[1] in class_models]
    chosen = max(known, key=lambda r: r[2])[1] if known else None
    for j, class_id, _ in results:
        where = "%s.results[%d]" % (field, j)
        if class_id in (unavailable or {}):
            found.append(Problem(problems.UNKNOWN_CLASS, where, "has class id %s, mapped to '%s', which is not one of "
                                 "the node's object_models" % (class_id, unavailable[class_id]), key=class_id))
        elif class_id not in class_models:
            found.append(Problem(problems.UNKNOWN_CLASS, where,
                                 "has class id %s, which ~class_models does not map" % class_id, key=class_id))
        elif class_id != chosen:
            found.append(Problem(problems.OTHER_CLASS, where, "has class id %s, the detection is a %s (class id %s)" %
                                 (class_id, class_models[chosen], chosen)))
    return chosen, found


def read_detection(detection, k, array_frame, class_models, floor, unavailable=None):
    """(Instance or None, [Problem]) of ``detections[k]``."""
    field = "detections[%d]" % k
    frame = detection.header.frame_id
    if frame and frame != array_frame:
        return None, [Problem(problems.DETECTION_FRAME, field + ".header.frame_id",
                              "is '%s', the array's is '%s'" % (frame, array_frame))]
    if not detection.results:
        return None, [Problem(problems.NO_RESULTS, field + ".results", "is empty")]
    found, read = [], []
    for j, result in enumerate(detection.results):
        r, bad = read_result(result, j, "%s.results[%d]" % (field, j))
        found += bad
        if r is not None:
            read.append(r)
    chosen, bad = choose_class([(r.index, r.class_id, r.score) for r in read], class_models, field, unavailable)
    found += bad
    kept = [r for r in read if r.class_id == chosen]
    if not kept:
        return None, found
    p = probabilities([r.score for r in kept], floor)
    hypotheses = [(r.position, r.quaternion, pk) for r, pk in zip(kept, p)]
    with_covariance = [(pk, r) for r, pk in zip(kept, p) if r.covariance is not None]
    estimate = None
    if with_covariance:
        best = max(with_covariance, key=lambda e: e[0])[1]
        estimate = (best.position, best.quaternion, best.covariance)
    return Instance(k, chosen, class_models[chosen], hypotheses, estimate), found


def read_detections(array, class_models, floor, unavailable=None):
    """Instances of one array and the problems found in it.

    @param array a Detection3DArray (either layout)
    @param class_models dict from class id (string) to model name
    @param floor the score rule's floor
    @param unavailable dict class id -> model of classes not to use (the node lacks the model)
    @return ([Instance] in the order of ``array.detections``, [Problem])
    """
    instances, found = [], []
    for k, detection in enumerate(array.detections):
        instance, bad = read_detection(detection, k, array.header.frame_id, class_models, floor, unavailable)
        found += bad
        if instance is not None:
            instances.append(instance)
    return instances, found
