"""Detection scores to hypothesis probabilities (docs/connect_your_detector.md, "Scores").

A detector's score is a confidence per result, not a probability over the poses of one object.
The rule, per object instance (one ``vision_msgs/Detection3D``) with n results:

    w_k = max(score_k, 0)                 a negative score counts as 0
    q_k = w_k / sum_j w_j                 1/n each when every w_k is 0
    p_k = f + (1 - n f) q_k,              f = min(floor, 1/n)

The p_k sum to 1, keep the scores' order, and none is below f: a result scored 0 stays a
hypothesis the search can choose when physics rules out the others. The node multiplies the
probabilities of the objects' hypotheses into p(C) (report Sec. III-A).
"""

import math

#: Default floor f of every probability.
DEFAULT_FLOOR = 0.01


def probabilities(scores, floor=DEFAULT_FLOOR):
    """Probabilities of one instance's results from their scores, by the rule above.

    @param scores finite scores of the instance's results, at least one
    @param floor f in [0, 1]
    @return list of probabilities, in the order of ``scores``, summing to 1
    @raise ValueError on an empty list, a non-finite score or a floor outside [0, 1]
    """
    scores = [float(s) for s in scores]
    if not scores:
        raise ValueError("no scores")
    if not all(math.isfinite(s) for s in scores):
        raise ValueError("a score is not finite: %s" % scores)
    if not (0.0 <= floor <= 1.0):
        raise ValueError("floor is %s, must be in [0, 1]" % floor)
    n = len(scores)
    weights = [max(s, 0.0) for s in scores]
    total = sum(weights)
    shares = [w / total for w in weights] if total > 0.0 else [1.0 / n] * n
    f = min(floor, 1.0 / n)
    return [f + (1.0 - n * f) * q for q in shares]
