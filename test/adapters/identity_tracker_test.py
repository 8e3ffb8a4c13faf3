#!/usr/bin/python3
"""Unit tests of physics_mapper_adapters.gated_assignment and .identity_tracker: stable ids.

No ROS graph is needed. Run alone: /usr/bin/python3 test/adapters/identity_tracker_test.py --text
"""

import itertools
import sys
import unittest

import numpy as np

from physics_mapper_adapters.gated_assignment import gated_assignment
from physics_mapper_adapters.identity_tracker import IdentityTracker


def brute_force(previous, current, gate):
    """The best matching by enumeration: most pairs within the gate, then least distance."""
    n, m = len(previous), len(current)
    best, best_key = [], (0, 0.0)
    for size in range(min(n, m) + 1):
        for rows in itertools.combinations(range(n), size):
            for cols in itertools.permutations(range(m), size):
                d = [np.linalg.norm(previous[i] - current[j]) for i, j in zip(rows, cols)]
                if all(x <= gate for x in d):
                    key = (size, -sum(d))
                    if key > best_key:
                        best, best_key = sorted(zip(rows, cols)), key
    return best, best_key


class GatedAssignmentTest(unittest.TestCase):
    def test_matches_brute_force_on_random_small_instances(self):
        rng = np.random.default_rng(7)
        for trial in range(300):
            previous = rng.uniform(0.0, 0.3, (rng.integers(0, 5), 3))
            current = rng.uniform(0.0, 0.3, (rng.integers(0, 5), 3))
            pairs = gated_assignment(previous, current, 0.12)
            _, (size, negative_total) = brute_force(previous, current, 0.12)
            total = sum(np.linalg.norm(previous[i] - current[j]) for i, j in pairs)
            self.assertEqual(len(pairs), size, "trial %d" % trial)
            self.assertAlmostEqual(total, -negative_total, places=9, msg="trial %d" % trial)
            self.assertEqual(len(set(i for i, _ in pairs)), len(pairs))
            self.assertEqual(len(set(j for _, j in pairs)), len(pairs))

    def test_one_more_pair_beats_a_shorter_total(self):
        # A alone is nearest x, but matching A-y and B-x keeps both within the gate.
        previous = np.array([[0.0, 0.0, 0.0], [0.09, 0.0, 0.0]])
        current = np.array([[0.05, 0.0, 0.0], [-0.06, 0.0, 0.0]])
        self.assertEqual(gated_assignment(previous, current, 0.1), [(0, 1), (1, 0)])

    def test_nothing_beyond_the_gate_and_bad_gates(self):
        self.assertEqual(gated_assignment([[0, 0, 0]], [[0.2, 0, 0]], 0.1), [])
        self.assertEqual(gated_assignment(np.zeros((0, 3)), [[0, 0, 0]], 0.1), [])
        for gate in (0.0, -1.0, float("inf"), float("nan")):
            with self.assertRaises(ValueError):
                gated_assignment([[0, 0, 0]], [[0, 0, 0]], gate)


class IdentityTrackerTest(unittest.TestCase):
    def test_ids_follow_their_objects_whatever_the_order(self):
        tracker = IdentityTracker(gate_m=0.1, forget_after_sec=5.0)
        left, right = np.array([-0.1, 0.0, 0.1]), np.array([0.1, 0.0, 0.1])
        first = tracker.assign("map", 0.0, [("cube", left), ("cube", right)])
        self.assertEqual(first, ["cube_1", "cube_2"])
        rng = np.random.default_rng(3)
        for t in range(1, 50):
            moved = [left + rng.normal(0, 0.01, 3), right + rng.normal(0, 0.01, 3)]
            order = rng.permutation(2)
            ids = tracker.assign("map", 0.1 * t, [("cube", moved[k]) for k in order])
            self.assertEqual([ids[list(order).index(k)] for k in range(2)], first, "frame %d" % t)

    def test_models_are_matched_apart_and_numbered_apart(self):
        tracker = IdentityTracker(0.1, 5.0)
        here = np.zeros(3)
        self.assertEqual(tracker.assign("map", 0.0, [("mug", here), ("bowl", here)]), ["mug_1", "bowl_1"])
        self.assertEqual(tracker.assign("map", 0.1, [("bowl", here), ("mug", here)]), ["bowl_1", "mug_1"])

    def test_a_move_beyond_the_gate_is_a_new_object(self):
        tracker = IdentityTracker(0.1, 5.0)
        tracker.assign("map", 0.0, [("cube", np.zeros(3))])
        self.assertEqual(tracker.assign("map", 0.1, [("cube", np.array([0.15, 0.0, 0.0]))]), ["cube_2"])

    def test_an_absence_keeps_the_id_until_forgotten_and_ids_are_never_reused(self):
        tracker = IdentityTracker(0.1, forget_after_sec=1.0)
        here = np.zeros(3)
        tracker.assign("map", 0.0, [("cube", here)])
        self.assertEqual(tracker.assign("map", 1.0, [("cube", here)]), ["cube_1"])  # 1.0 s: not more than
        self.assertEqual(tracker.assign("map", 2.5, [("cube", here)]), ["cube_2"])
        self.assertEqual(tracker.forgotten, 1)
        tracker.assign("map", 10.0, [])
        self.assertEqual(tracker.assign("map", 10.1, [("cube", here)]), ["cube_3"])

    def test_the_frame_of_live_ids_is_kept_until_they_are_forgotten(self):
        tracker = IdentityTracker(0.1, forget_after_sec=1.0)
        tracker.assign("camera", 0.0, [("cube", np.zeros(3))])
        self.assertFalse(tracker.accepts_frame("map", 0.5))
        with self.assertRaises(ValueError):
            tracker.assign("map", 0.5, [("cube", np.zeros(3))])
        self.assertTrue(tracker.accepts_frame("camera", 0.6))
        self.assertTrue(tracker.accepts_frame("map", 1.7))
        self.assertEqual(tracker.assign("map", 1.7, [("cube", np.zeros(3))]), ["cube_2"])

    def test_a_clock_jump_back_forgets_every_id(self):
        tracker = IdentityTracker(0.1, 5.0)
        tracker.assign("map", 100.0, [("cube", np.zeros(3))])
        self.assertEqual(tracker.assign("map", 99.5, [("cube", np.zeros(3))]), ["cube_1"])  # within 1 s
        self.assertEqual(tracker.assign("map", 3.0, [("cube", np.zeros(3))]), ["cube_2"])
        self.assertEqual(tracker.clock_jumps, 1)

    def test_bad_settings_are_refused(self):
        for gate, forget in ((0.0, 1.0), (float("nan"), 1.0), (0.1, -1.0), (0.1, float("inf"))):
            with self.assertRaises(ValueError):
                IdentityTracker(gate, forget)


if __name__ == "__main__":
    if "--text" in sys.argv:
        unittest.main(argv=[sys.argv[0]], verbosity=2)
    else:
        import rosunit
        rosunit.unitrun("physics_mapper", "adapters_identity_tracker", "identity_tracker_test")
