"""From detection arrays to the node's objects: what the ``detection_adapter`` node decides.

One call per ``vision_msgs/Detection3DArray`` (either layout, see :mod:`.detection_reader`):
its instances are read and checked, given stable ids (:mod:`.identity_tracker`), and returned as
the ``ObjectHypotheses`` fields of one ``SceneHypotheses``; every problem is counted
(:mod:`.problems`) and returned with whether it is new, for the node to log once.
"""

from . import problems
from .detection_reader import read_detections
from .identity_tracker import DEFAULT_FORGET_AFTER_SEC, DEFAULT_GATE_M, IdentityTracker
from .problems import Problem, ProblemCounter
from .score_rule import DEFAULT_FLOOR


class AdaptedObject(object):
    """One object of the output scene (the fields of physics_mapper/ObjectHypotheses)."""

    def __init__(self, object_id, instance):
        self.object_id = object_id
        self.model = instance.model
        self.hypotheses = instance.hypotheses  #: [(position, quaternion, probability)]
        self.estimate = instance.estimate  #: (position, quaternion, 6x6 covariance) or None
        self.detection_index = instance.index  #: k of the array's detections[k]


class DetectionAdapter(object):
    """Reads arrays, keeps the identities and counts the problems of one input topic."""

    def __init__(self, class_models, floor=DEFAULT_FLOOR, gate_m=DEFAULT_GATE_M,
                 forget_after_sec=DEFAULT_FORGET_AFTER_SEC, models=None):
        """@param class_models dict from class id (any key, compared as a string) to model name
        @param models the node's model names, or None when not known; a class mapped to another
            model is not used (its detections are counted as of an unknown class)
        @raise ValueError on an empty model name, a floor outside [0, 1] or a bad gate or time"""
        self.class_models = dict((str(k), str(v)) for k, v in class_models.items())
        for class_id, model in self.class_models.items():
            if not model:
                raise ValueError("class_models['%s'] is empty: must be a model name" % class_id)
        #: Classes whose model the node does not have: class id -> model.
        self.unavailable = dict((k, v) for k, v in self.class_models.items() if models is not None and v not in models)
        self.usable = dict((k, v) for k, v in self.class_models.items() if k not in self.unavailable)
        if not (0.0 <= floor <= 1.0):
            raise ValueError("probability_floor is %s: must be in [0, 1]" % floor)
        self.floor = float(floor)
        self.tracker = IdentityTracker(gate_m, forget_after_sec)
        self.counter = ProblemCounter()
        self.arrays = 0
        self.published = 0

    def adapt(self, array, stamp_sec):
        """The objects of one array.

        @param array the Detection3DArray
        @param stamp_sec its time (s): header.stamp, or the receipt time when that is zero
        @return ([AdaptedObject] in the order of the array's detections, [(Problem, new)]);
            no objects when the array is refused as a whole (its frame)
        """
        self.arrays += 1
        frame = array.header.frame_id
        if not frame:
            return [], self.count([Problem(problems.EMPTY_FRAME, "header.frame_id", "is empty")])
        if not self.tracker.accepts_frame(frame, stamp_sec):
            return [], self.count([Problem(
                problems.FRAME_CHANGED, "header.frame_id",
                "is '%s', the ids alive are in '%s' (they are forgotten %g s after their last detection)" %
                (frame, self.tracker.frame_id, self.tracker.forget_after_sec), key=frame)])
        instances, found = read_detections(array, self.usable, self.floor, self.unavailable)
        ids = self.tracker.assign(frame, stamp_sec, [(i.model, i.position) for i in instances])
        if instances:
            self.published += 1
        return [AdaptedObject(object_id, i) for object_id, i in zip(ids, instances)], self.count(found)

    def count(self, found):
        """Count problems found outside :meth:`adapt` too (the message's type or layout).
        @return [(Problem, True when new)]"""
        return [(p, self.counter.add(p)) for p in found]

    def status(self):
        """(name, value) pairs of the diagnostics, in a fixed order."""
        t = self.tracker
        values = [("arrays received", self.arrays), ("scenes published", self.published),
                  ("objects in view", len(t.identities)), ("ids given", sum(t.counters.values())),
                  ("ids forgotten", t.forgotten), ("clock jumps back", t.clock_jumps),
                  ("frame of the ids", t.frame_id or "")]
        return values + [(reason, self.counter.counts[reason]) for reason in problems.REASONS]
