#!/usr/bin/python3
"""Unit tests of physics_mapper_adapters.sigma_points and .pose_adapter: tracked poses to
hypotheses.

No ROS graph is needed. Run alone: /usr/bin/python3 test/adapters/sigma_points_test.py --text
"""

import sys
import unittest

import numpy as np

from physics_mapper_adapters import problems
from physics_mapper_adapters.pose_adapter import PoseAdapter, parse_tracked_objects
from physics_mapper_adapters.sigma_points import sigma_points
from physics_mapper_demo.geometry import (quaternion_conjugate, quaternion_from_rpy, quaternion_multiply,
                                          rotation_vector_from_quaternion)

MEAN_P = np.array([0.3, -0.2, 0.5])
MEAN_Q = quaternion_from_rpy(0.2, -0.1, 0.8)


def random_covariance(rng):
    a = rng.normal(0.0, 1.0, (6, 6)) * np.array([0.02, 0.02, 0.02, 0.05, 0.05, 0.05])
    return a.dot(a.T)


def offsets(positions, orientations):
    """(dp, dr) of every point from the mean, dr about the fixed axes: q = exp(dr) * mean."""
    dr = rotation_vector_from_quaternion(quaternion_multiply(orientations, quaternion_conjugate(MEAN_Q)))
    return np.hstack([positions - MEAN_P, dr])


class SigmaPointsTest(unittest.TestCase):
    def test_thirteen_points_reproduce_mean_and_covariance(self):
        rng = np.random.default_rng(11)
        for _ in range(20):
            c = random_covariance(rng)
            for w0 in (0.1, 0.25, 0.6):
                p, q, w = sigma_points(MEAN_P, MEAN_Q, c, 13, w0)
                self.assertEqual(p.shape, (13, 3))
                self.assertAlmostEqual(float(np.sum(w)), 1.0, places=12)
                self.assertAlmostEqual(float(w[0]), w0, places=12)
                np.testing.assert_allclose(p[0], MEAN_P, atol=1e-12)
                d = offsets(p, q)
                np.testing.assert_allclose(w.dot(d), np.zeros(6), atol=1e-12)
                np.testing.assert_allclose((d * w[:, None]).T.dot(d), c, atol=1e-10)
                np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12)

    def test_fewer_points_take_the_largest_axes(self):
        c = np.diag([1e-4, 4e-4, 9e-6, 1e-6, 1e-6, 2.5e-3])
        p, q, w = sigma_points(MEAN_P, MEAN_Q, c, 5, 0.5)
        d = offsets(p, q)
        # k = 2: the yaw axis (2.5e-3) then y (4e-4), each at +- sqrt(k / (1 - W0)) sigma = 2 sigma.
        np.testing.assert_allclose(d[1], [0, 0, 0, 0, 0, 2.0 * 0.05], atol=1e-12)
        np.testing.assert_allclose(d[2], [0, 0, 0, 0, 0, -2.0 * 0.05], atol=1e-12)
        np.testing.assert_allclose(d[3], [0, 2.0 * 0.02, 0, 0, 0, 0], atol=1e-12)
        np.testing.assert_allclose(w, [0.5, 0.125, 0.125, 0.125, 0.125])

    def test_deterministic_and_one_point_is_the_mean(self):
        c = random_covariance(np.random.default_rng(2))
        a = sigma_points(MEAN_P, MEAN_Q, c)
        b = sigma_points(MEAN_P, MEAN_Q, c.copy())
        for x, y in zip(a, b):
            np.testing.assert_array_equal(x, y)
        p, q, w = sigma_points(MEAN_P, MEAN_Q, c, 1)
        np.testing.assert_allclose(p, [MEAN_P])
        np.testing.assert_allclose(w, [1.0])

    def test_bad_covariances_and_settings_are_refused(self):
        c = np.eye(6) * 1e-4
        bad = [c * np.nan, c - 2e-4 * np.eye(6)]
        asymmetric = c.copy()
        asymmetric[0, 1] = 1e-5
        bad.append(asymmetric)
        for value in bad:
            with self.assertRaises(ValueError):
                sigma_points(MEAN_P, MEAN_Q, value)
        for num, w0 in ((2, 0.25), (15, 0.25), (0, 0.25), (13, 0.0), (13, 1.0)):
            with self.assertRaises(ValueError):
                sigma_points(MEAN_P, MEAN_Q, c, num, w0)


class PoseAdapterTest(unittest.TestCase):
    def test_a_pose_becomes_sigma_points_with_its_covariance_as_estimate(self):
        adapter = PoseAdapter(13, 0.25)
        c = np.diag([1e-4, 1e-4, 1e-4, 1e-3, 1e-3, 1e-3])
        hypotheses, estimate, found = adapter.adapt(MEAN_P, MEAN_Q, c.reshape(36))
        self.assertEqual(found, [])
        self.assertEqual(len(hypotheses), 13)
        np.testing.assert_allclose(estimate[2], c)
        np.testing.assert_allclose(estimate[0], MEAN_P)
        self.assertAlmostEqual(sum(h[2] for h in hypotheses), 1.0, places=12)

    def test_a_covariance_not_set_gives_the_pose_alone(self):
        hypotheses, estimate, found = PoseAdapter().adapt(MEAN_P, MEAN_Q, [0.0] * 36)
        self.assertEqual(len(hypotheses), 1)
        self.assertEqual(hypotheses[0][2], 1.0)
        self.assertIsNone(estimate)

    def test_bad_poses_are_dropped_and_bad_covariances_not_used_each_counted_once(self):
        adapter = PoseAdapter()
        c = list(np.eye(6).reshape(36) * 1e-4)
        inf_c = list(c)
        inf_c[7] = float("inf")
        for position, quaternion, field in (([np.nan, 0, 0], MEAN_Q, "pose.pose.position.x"),
                                            (MEAN_P, [0, 0, 0, 0.5], "pose.pose.orientation"),
                                            ([2000.0, 0, 0], MEAN_Q, "pose.pose.position.x")):
            hypotheses, _, found = adapter.adapt(position, quaternion, c)
            self.assertIsNone(hypotheses)
            self.assertEqual([(p.reason, p.field) for p, _ in found], [(problems.BAD_POSE, field)])
        self.assertEqual(adapter.counter.counts[problems.BAD_POSE], 3)
        self.assertEqual([new for _, new in adapter.adapt([np.nan, 0, 0], MEAN_Q, c)[2]], [False])
        hypotheses, estimate, found = adapter.adapt(MEAN_P, MEAN_Q, inf_c)
        self.assertEqual([(p.reason, p.field, new) for p, new in found],
                         [(problems.BAD_COVARIANCE, "pose.covariance[7]", True)])
        self.assertEqual((len(hypotheses), hypotheses[0][2], estimate), (1, 1.0, None))
        self.assertEqual(adapter.status()[:2], [("messages received", 5), ("messages published", 1)])


class TrackedObjectsTest(unittest.TestCase):
    def test_entries_are_parsed_with_default_outputs(self):
        objects = parse_tracked_objects([{"topic": "/t/a", "id": "box_a", "model": "cube_20cm"},
                                         {"topic": "/t/b", "id": "box_b", "model": "cube_20cm", "output": "/x"}])
        self.assertEqual([(o.topic, o.object_id, o.model, o.output) for o in objects],
                         [("/t/a", "box_a", "cube_20cm", "hypotheses/box_a"), ("/t/b", "box_b", "cube_20cm", "/x")])

    def test_bad_entries_are_named(self):
        good = {"topic": "/t/a", "id": "a", "model": "m"}
        cases = [(None, "objects must"), ([], "objects must"), ([good, "x"], "objects[1]"),
                 ([dict(good, id="")], "objects[0].id"), ([dict(good, model=3)], "objects[0].model"),
                 ([dict(good, id="/a")], "leading '/'"), ([good, dict(good, id="b")], "topic ['/t/a']"),
                 ([good, dict(good, topic="/t/b")], "id ['a']")]
        for value, message in cases:
            with self.assertRaises(ValueError) as raised:
                parse_tracked_objects(value)
            self.assertIn(message, str(raised.exception))


if __name__ == "__main__":
    if "--text" in sys.argv:
        unittest.main(argv=[sys.argv[0]], verbosity=2)
    else:
        import rosunit
        rosunit.unitrun("physics_mapper", "adapters_sigma_points", "sigma_points_test")
