#!/usr/bin/python3
"""rostest: three trackers through the pose_adapter into physics_mapper_node.

The test is the trackers: every cycle it publishes, for each cube of the pyramid, its true pose
plus noise with a fixed covariance on /tracker/<id>/pose (one stamp per cycle, so that the
node's sync: stamp searches each cycle once). It checks the adapter's ObjectHypotheses (13
sigma points with the documented weights, the covariance as the estimate, the tracker's header)
and the node's results (the three ids, poses near the truth, a valid map), and that a message
with a non-finite covariance is counted and sent as its pose alone.
"""

import math
import os
import sys
import time
import unittest

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "demo"))

import numpy as np  # noqa: E402
import rospy  # noqa: E402
import rostest  # noqa: E402
from demo_checks import Collector, check_result  # noqa: E402
from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402
from geometry_msgs.msg import PoseWithCovarianceStamped  # noqa: E402

from physics_mapper.msg import ConfigurationResult, ObjectHypotheses  # noqa: E402
from physics_mapper_demo.scene import load_scene  # noqa: E402

CYCLES = 30
SIGMA_M = 0.005  # tracker noise per axis
COVARIANCE = list(np.diag([0.01 ** 2] * 3 + [0.0175 ** 2] * 3).reshape(36))
WAIT_SEC = 30.0


class PoseAdapterNodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("pose_adapter_node_test")
        cls.scene = load_scene(rospy.get_param("~scene_file"))
        cls.outputs, cls.results, cls.diagnostics = Collector(), Collector(), Collector()
        cls.subscribers = [rospy.Subscriber("/hypotheses/" + o.object_id, ObjectHypotheses, cls.outputs, queue_size=200)
                           for o in cls.scene.objects]
        cls.subscribers += [
            rospy.Subscriber("/physics_mapper/result", ConfigurationResult, cls.results, queue_size=100),
            rospy.Subscriber("/diagnostics", DiagnosticArray, cls.diagnostics, queue_size=100)]
        cls.trackers = dict((o.object_id, rospy.Publisher("/tracker/%s/pose" % o.object_id, PoseWithCovarianceStamped,
                                                          queue_size=10)) for o in cls.scene.objects)
        end = time.monotonic() + WAIT_SEC
        while time.monotonic() < end and not all(p.get_num_connections() for p in cls.trackers.values()):
            time.sleep(0.05)
        while time.monotonic() < end and "/physics_mapper/result" not in [t for t, _ in rospy.get_published_topics()]:
            time.sleep(0.05)
        rng = np.random.default_rng(4)
        cls.sent = {}  # (object id, stamp) -> message
        rate = rospy.Rate(4.0)
        for _ in range(CYCLES):
            stamp = rospy.Time.now()
            for obj in cls.scene.objects:
                msg = PoseWithCovarianceStamped()
                msg.header.stamp, msg.header.frame_id = stamp, "map"
                p = obj.position + rng.normal(0.0, SIGMA_M, 3)
                msg.pose.pose.position.x, msg.pose.pose.position.y, msg.pose.pose.position.z = (float(v) for v in p)
                msg.pose.pose.orientation.w = 1.0
                msg.pose.covariance = COVARIANCE
                cls.sent[(obj.object_id, stamp)] = msg
                cls.trackers[obj.object_id].publish(msg)
            rate.sleep()
        cls.last = stamp
        cls.results.wait_for(lambda m: any(r.header.stamp == cls.last for r in m), WAIT_SEC)

    def test_each_tracker_message_becomes_sigma_points_with_its_covariance(self):
        outputs = self.outputs.snapshot()
        self.assertGreaterEqual(len(outputs), 3 * CYCLES - 3)
        weights = [0.25] + [0.75 / 12] * 12
        for out in outputs:
            sent = self.sent[(out.object_id, out.header.stamp)]
            self.assertEqual(out.header.frame_id, "map")
            self.assertEqual(out.model, "cube_20cm")
            self.assertEqual(len(out.hypotheses), 13)
            for h, w in zip(out.hypotheses, weights):
                self.assertAlmostEqual(h.probability, w, places=12)
            self.assertEqual(out.hypotheses[0].pose.position, sent.pose.pose.position)
            self.assertEqual(len(out.estimate), 1)
            np.testing.assert_allclose(out.estimate[0].covariance, COVARIANCE, atol=1e-15)
            # The sigma points of a position axis lie at +- sqrt(6 / 0.75) sigma = 2.83 cm.
            spread = max(abs(h.pose.position.x - sent.pose.pose.position.x) for h in out.hypotheses)
            self.assertAlmostEqual(spread, math.sqrt(8.0) * 0.01, places=9)

    def test_results_have_the_three_objects_near_the_truth(self):
        truth = dict((o.object_id, o.position) for o in self.scene.objects)
        results = [r for r in self.results.snapshot() if set(r.object_ids) == set(truth)]
        self.assertGreaterEqual(len(results), 5)
        for r in results:
            check_result(self, r, list(truth), 13)
            for k, object_id in enumerate(r.object_ids):
                p = r.poses[k].position
                self.assertLess(math.sqrt(sum((a - b) ** 2 for a, b in zip([p.x, p.y, p.z], truth[object_id]))), 0.05)
        self.assertTrue(any(r.status == ConfigurationResult.SUCCESS for r in results), "no valid map")

    def test_z_a_non_finite_covariance_is_counted_and_the_pose_sent_alone(self):
        msg = PoseWithCovarianceStamped()
        msg.header.stamp, msg.header.frame_id = rospy.Time.now(), "map"
        msg.pose.pose.position.z, msg.pose.pose.orientation.w = 0.1, 1.0
        msg.pose.covariance = [float("nan")] * 36
        self.trackers["cube_left"].publish(msg)
        self.assertTrue(self.diagnostics.wait_for(lambda m: any(
            v.key == "covariances not used" and v.value == "1" for a in m for s in a.status for v in s.values), 5.0))
        self.assertTrue(self.outputs.wait_for(lambda m: any(o.header.stamp == msg.header.stamp for o in m), 5.0))
        out = [o for o in self.outputs.snapshot() if o.header.stamp == msg.header.stamp][0]
        self.assertEqual((len(out.hypotheses), out.hypotheses[0].probability, len(out.estimate)), (1, 1.0, 0))


if __name__ == "__main__":
    rostest.rosrun("physics_mapper", "pose_adapter_node_test", PoseAdapterNodeTest)
