"""Bad input of the adapters: what was wrong, where, and how often (their diagnostics)."""

#: Reasons, as the diagnostics name them (docs/connect_your_detector.md, "Common errors").
NO_RESULTS = "detections without results"
BAD_POSE = "results with a bad pose"
BAD_SCORE = "results with a non-finite score"
BAD_COVARIANCE = "covariances not used"
UNKNOWN_CLASS = "results of an unknown class"
OTHER_CLASS = "results of a second class"
DETECTION_FRAME = "detections in another frame than their array"
EMPTY_FRAME = "arrays without a frame"
FRAME_CHANGED = "arrays in another frame than the last"
WRONG_TYPE = "messages of another type"
BAD_LAYOUT = "messages of an unknown layout"

#: What becomes of the input with each problem.
EFFECTS = {
    NO_RESULTS: "the detection is skipped",
    BAD_POSE: "the result is dropped",
    BAD_SCORE: "the result is dropped",
    BAD_COVARIANCE: "the covariance is not used, the pose is kept",
    UNKNOWN_CLASS: "the result is dropped",
    OTHER_CLASS: "the result is dropped",
    DETECTION_FRAME: "the detection is skipped",
    EMPTY_FRAME: "the array is dropped",
    FRAME_CHANGED: "the array is dropped",
    WRONG_TYPE: "the message is dropped",
    BAD_LAYOUT: "the message is dropped",
}

#: Every reason, in the order the diagnostics list them.
REASONS = (NO_RESULTS, BAD_POSE, BAD_SCORE, BAD_COVARIANCE, UNKNOWN_CLASS, OTHER_CLASS, DETECTION_FRAME, EMPTY_FRAME,
           FRAME_CHANGED, WRONG_TYPE, BAD_LAYOUT)


class Problem(object):
    """One bad value: its reason (one of REASONS), the field as a path in the message
    (``detections[2].results[0].pose.pose.position.x``), what is wrong with it, and a key that
    makes it new (the class id of an unknown class, the type of another type; None: the reason
    alone)."""

    def __init__(self, reason, field, detail, key=None):
        self.reason = reason
        self.field = field
        self.detail = detail
        self.key = key

    def __str__(self):
        """The log line: field, what is wrong, what becomes of it, where it is counted."""
        return "%s %s: %s (counted as '%s' in the diagnostics; reported once)" % (
            self.field, self.detail, EFFECTS[self.reason], self.reason)


class ProblemCounter(object):
    """Counts problems per reason and says which ones are new, so that each is logged once."""

    def __init__(self):
        self.counts = dict((reason, 0) for reason in REASONS)
        self.seen = set()

    def add(self, problem):
        """Count ``problem``. @return True the first time its (reason, key) is seen."""
        self.counts[problem.reason] = self.counts.get(problem.reason, 0) + 1
        key = (problem.reason, problem.key)
        if key in self.seen:
            return False
        self.seen.add(key)
        return True

    def total(self):
        """Problems counted so far, of every reason."""
        return sum(self.counts.values())
