#!/usr/bin/python3
"""rostest: the demo (simulated perception -> physics_mapper_node), live or replayed from a bag,
produces well-formed results and markers.

Parameters (private):
  ~scene_file: the scene (ground truth and object topics).
  ~results (int, default 3): how many results with every object of the scene to check.
  ~num_hypotheses (int, default 5): M of the perception.
  ~max_object_error_m (double, default 0.15): largest error of a chosen pose against the truth;
      the noise is 3 cm per axis, so more means a frame, unit or ordering bug.
  ~check_hypothesis_markers (bool, default true).
  ~first_input_margin_sec (double, default 2.0): the identity check of chosen poses only uses
      results stamped at least this long after the first message of every object was received:
      the node assembles the latest message of each object, and under load an object's latest
      message at the node can still be one sent before this test subscribed.
"""

import math
import os
import sys
import unittest

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)

import rospy  # noqa: E402
import rostest  # noqa: E402
from visualization_msgs.msg import MarkerArray  # noqa: E402

from demo_checks import Collector, check_result  # noqa: E402
from physics_mapper.msg import ConfigurationResult, ObjectHypotheses, SceneHypotheses  # noqa: E402
from physics_mapper_demo.scene import load_scene  # noqa: E402

WAIT_SEC = 40.0  # per wait; two waits stay within the rostest time limits (90 s, 120 s)


def same_position(a, b):
    return abs(a.x - b.x) < 1e-9 and abs(a.y - b.y) < 1e-9 and abs(a.z - b.z) < 1e-9


def complete(scene_ids):
    return lambda r: set(r.object_ids) == set(scene_ids)


class DemoResultTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("demo_result_test")
        cls.scene = load_scene(rospy.get_param("~scene_file"))
        cls.count = rospy.get_param("~results", 3)
        cls.num_hypotheses = rospy.get_param("~num_hypotheses", 5)
        cls.max_error = rospy.get_param("~max_object_error_m", 0.15)
        cls.first_margin = rospy.Duration(rospy.get_param("~first_input_margin_sec", 2.0))
        cls.inputs = {}
        cls.subscribers = []
        for obj in cls.scene.objects:
            cls.inputs[obj.object_id] = Collector()
            cls.subscribers.append(rospy.Subscriber(obj.topic, ObjectHypotheses, cls.inputs[obj.object_id],
                                                    queue_size=50))
        cls.truth = Collector()
        cls.results = Collector()
        cls.map_markers = Collector()
        cls.hypothesis_markers = Collector()
        cls.subscribers += [
            rospy.Subscriber("/simulated_perception/ground_truth", SceneHypotheses, cls.truth),
            rospy.Subscriber("/physics_mapper/result", ConfigurationResult, cls.results, queue_size=50),
            rospy.Subscriber("/physics_mapper/map_markers", MarkerArray, cls.map_markers, queue_size=10),
            rospy.Subscriber("/physics_mapper/hypothesis_markers", MarkerArray, cls.hypothesis_markers, queue_size=10),
        ]
        is_complete = complete(cls.scene.object_ids)
        cls.results.wait_for(lambda rs: sum(1 for r in rs if is_complete(r)) >= cls.count, WAIT_SEC)

        def newer_than_first_inputs(results):
            firsts = [c.snapshot()[:1] for c in cls.inputs.values()]
            if not all(firsts):
                return False
            first = max(f[0].header.stamp for f in firsts) + cls.first_margin
            return any(is_complete(r) and r.header.stamp > first for r in results)

        cls.results.wait_for(newer_than_first_inputs, WAIT_SEC)

    def complete_results(self):
        return [r for r in self.results.snapshot() if complete(self.scene.object_ids)(r)]

    def test_results_are_well_formed_for_the_whole_scene(self):
        results = self.complete_results()
        self.assertGreaterEqual(len(results), self.count, "results with every object of %s" % self.scene.name)
        for r in self.results.snapshot():
            check_result(self, r, self.scene.object_ids, self.num_hypotheses)

    def test_chosen_poses_are_the_selected_hypotheses_near_the_truth(self):
        truth = {o.object_id: o.position for o in self.scene.objects}
        # A result may use messages sent before this test subscribed: compare only results newer
        # than the first message received of every object, by a margin (~first_input_margin_sec).
        firsts = [c.snapshot()[0].header.stamp for c in self.inputs.values() if c.snapshot()]
        self.assertEqual(len(firsts), len(self.inputs), "every object's hypotheses arrive")
        first = max(firsts) + self.first_margin
        matched = 0
        for r in self.complete_results():
            for k, object_id in enumerate(r.object_ids):
                p = r.poses[k].position
                error = math.sqrt(sum((a - b) ** 2 for a, b in zip([p.x, p.y, p.z], truth[object_id])))
                self.assertLess(error, self.max_error, "%s in result %s" % (object_id, r.header.stamp))
                # The result reports hypothesis `selected` of the input as sent: of one of the
                # object's messages (not always the one with the result's stamp: the node
                # assembles the latest message of each object, some from the cycle before).
                sent = [m for m in self.inputs[object_id].snapshot() if m.header.stamp <= r.header.stamp]
                if r.header.stamp > first:
                    self.assertTrue(any(same_position(m.hypotheses[r.selected[k]].pose.position, p)
                                        for m in sent if r.selected[k] < len(m.hypotheses)),
                                    "%s: pose of result %s is not its hypothesis %d as sent" %
                                    (object_id, r.header.stamp, r.selected[k]))
                    matched += 1
        self.assertGreater(matched, 0, "no result after the first hypotheses received")

    def test_markers_are_published(self):
        self.assertTrue(self.map_markers.wait_for(lambda m: any(len(a.markers) > 0 for a in m), WAIT_SEC))
        if rospy.get_param("~check_hypothesis_markers", True):
            self.assertTrue(self.hypothesis_markers.wait_for(lambda m: any(len(a.markers) > 0 for a in m), WAIT_SEC))

    def test_ground_truth_arrives(self):
        self.assertTrue(self.truth.wait_for(lambda m: len(m) >= 1, WAIT_SEC))
        self.assertEqual([o.object_id for o in self.truth.snapshot()[-1].objects], self.scene.object_ids)


if __name__ == "__main__":
    rostest.rosrun("physics_mapper", "demo_result_test", DemoResultTest)
