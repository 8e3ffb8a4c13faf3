#!/usr/bin/python3
"""rostest: the simulated perception's hypotheses have the configured count, frame and stamps;
the ground truth matches the scene file. Parameters (private):
  ~scene_file, ~expected_frame, ~expected_count (M), ~messages_per_topic (how many to check).
"""

import os
import sys
import unittest

import numpy

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)

import rospy  # noqa: E402
import rostest  # noqa: E402
from visualization_msgs.msg import Marker, MarkerArray  # noqa: E402

from demo_checks import Collector, finite_pose, quaternion_norm_error  # noqa: E402
from physics_mapper.msg import ObjectHypotheses, SceneHypotheses  # noqa: E402
from physics_mapper_demo.scene import load_scene  # noqa: E402

WAIT_SEC = 40.0


class SimulatedPerceptionTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("simulated_perception_test")
        cls.scene = load_scene(rospy.get_param("~scene_file"))
        cls.frame = rospy.get_param("~expected_frame")
        cls.count = rospy.get_param("~expected_count")
        cls.per_topic = rospy.get_param("~messages_per_topic", 3)
        cls.start = rospy.Time.now()
        cls.received = {}
        cls.hypotheses = {}
        cls.subscribers = []
        for obj in cls.scene.objects:
            collector = Collector()
            cls.hypotheses[obj.object_id] = collector

            def on_message(msg, collector=collector):
                cls.received.setdefault(id(collector), []).append(rospy.Time.now())
                collector(msg)

            cls.subscribers.append(rospy.Subscriber(obj.topic, ObjectHypotheses, on_message, queue_size=20))
        cls.truth = Collector()
        cls.subscribers.append(rospy.Subscriber("/simulated_perception/ground_truth", SceneHypotheses, cls.truth))
        cls.markers = Collector()
        cls.subscribers.append(rospy.Subscriber("/simulated_perception/ground_truth_markers", MarkerArray,
                                                cls.markers))
        for obj in cls.scene.objects:
            cls.hypotheses[obj.object_id].wait_for(lambda m: len(m) >= cls.per_topic, WAIT_SEC)

    def test_every_object_topic_publishes_m_hypotheses_in_the_frame(self):
        for obj in self.scene.objects:
            messages = self.hypotheses[obj.object_id].snapshot()
            self.assertGreaterEqual(len(messages), self.per_topic, obj.topic)
            for msg in messages:
                self.assertEqual(msg.object_id, obj.object_id)
                self.assertEqual(msg.model, obj.model)
                self.assertEqual(msg.header.frame_id, self.frame)
                self.assertEqual(len(msg.hypotheses), self.count, obj.topic)
                self.assertEqual(len(msg.shapes), 0)
                probabilities = [h.probability for h in msg.hypotheses]
                self.assertEqual(probabilities, sorted(probabilities, reverse=True), "best first")
                self.assertTrue(all(p > 0.0 for p in probabilities))
                self.assertLessEqual(sum(probabilities), 1.0 + 1e-9, "posterior particle weights")
                for h in msg.hypotheses:
                    self.assertTrue(finite_pose(h.pose))
                    self.assertLess(quaternion_norm_error(h.pose), 1e-6)
                    # 3 cm noise: a hypothesis far from the truth would be a frame or unit bug.
                    d = [h.pose.position.x - obj.position[0], h.pose.position.y - obj.position[1],
                         h.pose.position.z - obj.position[2]]
                    self.assertLess(sum(v * v for v in d) ** 0.5, 0.3, obj.object_id)
                # The filter's own mean and covariance (~send_estimate, default true): near the
                # truth, a symmetric positive semi-definite covariance with centimetre variances.
                self.assertEqual(len(msg.estimate), 1, obj.topic)
                e = msg.estimate[0]
                self.assertTrue(finite_pose(e.pose))
                self.assertLess(quaternion_norm_error(e.pose), 1e-6)
                d = [e.pose.position.x - obj.position[0], e.pose.position.y - obj.position[1],
                     e.pose.position.z - obj.position[2]]
                self.assertLess(sum(v * v for v in d) ** 0.5, 0.3, obj.object_id)
                c = numpy.reshape(e.covariance, (6, 6))
                self.assertTrue(numpy.allclose(c, c.T))
                self.assertGreaterEqual(numpy.linalg.eigvalsh(c).min(), -1e-12)
                self.assertTrue(all(0.0 < c[k, k] < 0.1 ** 2 for k in range(3)), c.diagonal())

    def test_stamps_are_current_increasing_and_shared_by_a_cycle(self):
        stamp_sets = []
        for obj in self.scene.objects:
            messages = self.hypotheses[obj.object_id].snapshot()
            stamps = [m.header.stamp for m in messages]
            self.assertTrue(all(a < b for a, b in zip(stamps, stamps[1:])), "%s: stamps increase" % obj.topic)
            for stamp in stamps:
                self.assertFalse(stamp.is_zero())
                # Stamped when published: after this test started (less a cycle) and not in
                # the future of the moment it is checked.
                self.assertGreater(stamp, self.start - rospy.Duration(2.0))
                self.assertLessEqual(stamp, rospy.Time.now())
            stamp_sets.append(set(stamps))
        self.assertTrue(set.intersection(*stamp_sets), "the objects of one cycle share its stamp")

    def test_ground_truth_is_the_scene(self):
        self.assertTrue(self.truth.wait_for(lambda m: len(m) >= 1, WAIT_SEC))
        msg = self.truth.snapshot()[-1]
        self.assertEqual(msg.header.frame_id, self.frame)
        self.assertFalse(msg.header.stamp.is_zero())
        self.assertEqual([o.object_id for o in msg.objects], self.scene.object_ids)
        for obj, truth in zip(self.scene.objects, msg.objects):
            self.assertEqual(truth.model, obj.model)
            self.assertEqual(len(truth.hypotheses), 1)
            self.assertEqual(truth.hypotheses[0].probability, 1.0)
            p = truth.hypotheses[0].pose.position
            self.assertAlmostEqual(p.x, obj.position[0])
            self.assertAlmostEqual(p.y, obj.position[1])
            self.assertAlmostEqual(p.z, obj.position[2])
        self.assertEqual([s.object_id for s in msg.static_objects], [s["id"] for s in self.scene.static_world])

    def test_ground_truth_markers_outline_every_object(self):
        self.assertTrue(self.markers.wait_for(lambda m: len(m) >= 1, WAIT_SEC))
        markers = self.markers.snapshot()[-1].markers
        self.assertEqual(markers[0].action, Marker.DELETEALL)
        outlines = [m for m in markers if m.ns == "ground_truth"]
        self.assertEqual(sorted(m.id for m in outlines), list(range(len(self.scene.objects))))
        for m in outlines:
            self.assertEqual(m.type, Marker.LINE_LIST)
            self.assertEqual(m.header.frame_id, self.frame)
            self.assertGreater(len(m.points), 0)
            self.assertEqual(len(m.points) % 2, 0)


if __name__ == "__main__":
    rostest.rosrun("physics_mapper", "simulated_perception_test", SimulatedPerceptionTest)
