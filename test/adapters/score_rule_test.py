#!/usr/bin/python3
"""Unit tests of physics_mapper_adapters.score_rule: scores to probabilities.

No ROS graph is needed. Run alone: /usr/bin/python3 test/adapters/score_rule_test.py --text
"""

import sys
import unittest

from physics_mapper_adapters.score_rule import probabilities


class ScoreRuleTest(unittest.TestCase):
    def test_scores_are_normalised_then_floored(self):
        # n = 3, f = 0.01: p = 0.01 + 0.97 * score / 2.
        p = probabilities([1.0, 0.6, 0.4], floor=0.01)
        for value, expected in zip(p, [0.01 + 0.97 * 0.5, 0.01 + 0.97 * 0.3, 0.01 + 0.97 * 0.2]):
            self.assertAlmostEqual(value, expected, places=12)
        self.assertAlmostEqual(sum(p), 1.0, places=12)

    def test_a_zero_or_negative_score_gets_the_floor(self):
        p = probabilities([0.9, 0.0, -2.0], floor=0.05)
        self.assertAlmostEqual(p[1], 0.05, places=12)
        self.assertAlmostEqual(p[2], 0.05, places=12)
        self.assertAlmostEqual(p[0], 0.9, places=12)

    def test_all_zero_scores_are_uniform(self):
        self.assertEqual(probabilities([0.0, 0.0, 0.0, 0.0], floor=0.01), [0.25] * 4)

    def test_one_result_is_certain(self):
        self.assertEqual(probabilities([0.3]), [1.0])

    def test_order_is_kept_and_a_floor_above_uniform_is_capped(self):
        p = probabilities([0.2, 0.5, 0.3], floor=0.9)  # f = min(0.9, 1/3): uniform
        for value in p:
            self.assertAlmostEqual(value, 1.0 / 3.0, places=12)
        q = probabilities([0.2, 0.5, 0.3], floor=0.0)
        self.assertEqual(sorted(range(3), key=lambda k: q[k]), [0, 2, 1])

    def test_bad_input_is_refused(self):
        for scores, floor in (([], 0.01), ([float("nan")], 0.01), ([float("inf"), 1.0], 0.01), ([1.0], -0.1),
                              ([1.0], 1.5)):
            with self.assertRaises(ValueError, msg="%s, floor %s" % (scores, floor)):
                probabilities(scores, floor)


if __name__ == "__main__":
    if "--text" in sys.argv:
        unittest.main(argv=[sys.argv[0]], verbosity=2)
    else:
        import rosunit
        rosunit.unitrun("physics_mapper", "adapters_score_rule", ScoreRuleTest)
