#!/usr/bin/python3
"""rostest: detector.launch (detection_adapter -> physics_mapper_node) fed by a stand-in detector.

The test is the detector: it publishes ~frames vision_msgs/Detection3DArray messages, of the
class built from the tests' own definition (vision_msgs_classes.py, vision_msgs not installed),
one detection per object of the scene's ground truth with ~results_per_detection results at
the truth plus Gaussian noise, in random order, each detection missing with probability
~missing_probability. It checks that every object keeps one id over all frames (no identity
swap), and that the node's results name those objects with their models and choose poses within
~max_object_error_m of the truth.

Parameters (private): ~scene_file, ~class_models (the adapter's class map), ~frames (200),
~rate_hz (10), ~position_sigma_m (0.01), ~rotation_sigma_rad (0.0175), ~results_per_detection
(3), ~missing_probability (0.05), ~max_object_error_m (0.05), ~min_results (5), ~seed (0).
"""

import math
import os
import re
import sys
import time
import unittest

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "demo"))

import numpy as np  # noqa: E402
import rospy  # noqa: E402
import rostest  # noqa: E402
from demo_checks import Collector, check_result  # noqa: E402
from vision_msgs_classes import ARRAY_TYPE, vision_msgs_classes  # noqa: E402

from physics_mapper.msg import ConfigurationResult, SceneHypotheses  # noqa: E402
from physics_mapper_demo.geometry import quaternion_from_rotation_vector, quaternion_multiply  # noqa: E402
from physics_mapper_demo.scene import load_scene  # noqa: E402

DETECTIONS_TOPIC = "/stand_in_detector/detections"
WAIT_SEC = 30.0


def wait_until(condition, timeout):
    end = time.monotonic() + timeout
    while not condition() and time.monotonic() < end and not rospy.is_shutdown():
        time.sleep(0.05)
    return condition()


class StandInDetector(object):
    """Noisy, reordered, incomplete detections of a scene's true poses."""

    def __init__(self, scene, class_models, classes):
        self.scene = scene
        self.class_ids = dict((model, int(class_id)) for class_id, model in class_models.items())
        self.classes = classes
        self.rng = np.random.default_rng(rospy.get_param("~seed", 0))
        self.sigma = rospy.get_param("~position_sigma_m", 0.01)
        self.rotation_sigma = rospy.get_param("~rotation_sigma_rad", 0.0175)
        self.results = rospy.get_param("~results_per_detection", 3)
        self.missing = rospy.get_param("~missing_probability", 0.05)

    def result(self, obj):
        result = self.classes["vision_msgs/ObjectHypothesisWithPose"](id=self.class_ids[obj.model],
                                                                     score=float(self.rng.uniform(0.2, 1.0)))
        p = obj.position + self.rng.normal(0.0, self.sigma, 3)
        q = quaternion_multiply(quaternion_from_rotation_vector(self.rng.normal(0.0, self.rotation_sigma, 3)),
                                obj.orientation)
        pose = result.pose.pose
        pose.position.x, pose.position.y, pose.position.z = (float(v) for v in p)
        pose.orientation.x, pose.orientation.y, pose.orientation.z, pose.orientation.w = (float(v) for v in q)
        result.pose.covariance = list(np.diag([self.sigma ** 2] * 3 + [self.rotation_sigma ** 2] * 3).reshape(36))
        return result

    def frame(self, stamp):
        """(array, {true object id: [result positions]}) of one frame."""
        array = self.classes[ARRAY_TYPE]()
        array.header.stamp, array.header.frame_id = stamp, "map"
        sent = {}
        for k in self.rng.permutation(len(self.scene.objects)):
            obj = self.scene.objects[k]
            if self.rng.random() < self.missing:
                continue
            detection = self.classes["vision_msgs/Detection3D"]()
            detection.header = array.header
            detection.results = [self.result(obj) for _ in range(self.results)]
            array.detections.append(detection)
            sent[obj.object_id] = [r.pose.pose.position for r in detection.results]
        return array, sent


def same(a, b):
    return a.x == b.x and a.y == b.y and a.z == b.z


class DetectionSceneTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("detection_scene_test")
        cls.scene = load_scene(rospy.get_param("~scene_file"))
        cls.truth = dict((o.object_id, o) for o in cls.scene.objects)
        detector = StandInDetector(cls.scene, rospy.get_param("~class_models"), vision_msgs_classes())
        cls.scenes, cls.results = Collector(), Collector()
        cls.subscribers = [
            rospy.Subscriber("/physics_mapper/scene_hypotheses", SceneHypotheses, cls.scenes, queue_size=300),
            rospy.Subscriber("/physics_mapper/result", ConfigurationResult, cls.results, queue_size=300)]
        publisher = rospy.Publisher(DETECTIONS_TOPIC, detector.classes[ARRAY_TYPE], queue_size=20)
        # The adapter subscribed and the node up (it advertises ~result once its models are loaded).
        assert wait_until(lambda: publisher.get_num_connections() > 0, WAIT_SEC), "the adapter did not subscribe"
        assert wait_until(lambda: "/physics_mapper/result" in [t for t, _ in rospy.get_published_topics()],
                          WAIT_SEC), "the node did not start"
        cls.sent = {}
        rate = rospy.Rate(rospy.get_param("~rate_hz", 10.0))
        for _ in range(rospy.get_param("~frames", 200)):
            stamp = rospy.Time.now()
            array, sent = detector.frame(stamp)
            cls.sent[stamp] = sent
            publisher.publish(array)
            rate.sleep()
        cls.last = max(cls.sent)
        cls.scenes.wait_for(lambda m: any(s.header.stamp == cls.last for s in m) or not cls.sent[cls.last], WAIT_SEC)
        cls.results.wait_for(lambda m: any(r.header.stamp >= cls.last for r in m), WAIT_SEC)
        cls.ids = cls.identities()
        results = [r for r in cls.results.snapshot() if r.header.stamp >= min(cls.sent)]
        rospy.loginfo("detection_scene_test: %d frames, %d scenes, %d results (%s), ids %s", len(cls.sent),
                      len(cls.scenes.snapshot()), len(results),
                      ", ".join("%d status %d" % (sum(1 for r in results if r.status == s), s)
                                for s in sorted(set(r.status for r in results))),
                      dict((t, sorted(set(i))) for t, i in cls.ids.items()))

    @classmethod
    def identities(cls):
        """{true id: [the ids its detections were given, in order of the frames]}."""
        ids = {}
        for scene in cls.scenes.snapshot():
            sent = cls.sent.get(scene.header.stamp, {})
            for obj in scene.objects:
                truth = [t for t, positions in sent.items() if any(same(obj.hypotheses[0].pose.position, p)
                                                                   for p in positions)]
                ids.setdefault(truth[0] if len(truth) == 1 else None, []).append(obj.object_id)
        return ids

    def test_every_frame_with_detections_gives_a_scene_of_them(self):
        with_detections = sum(1 for sent in self.sent.values() if sent)
        scenes = [s for s in self.scenes.snapshot() if s.header.stamp in self.sent]
        self.assertGreaterEqual(len(scenes), with_detections - 2, "scenes received of %d frames" % with_detections)
        for scene in scenes:
            self.assertEqual(scene.header.frame_id, "map")
            self.assertEqual(len(scene.objects), len(self.sent[scene.header.stamp]))

    def test_ids_never_swap(self):
        self.assertNotIn(None, self.ids, "an object of the output is none of the detections sent")
        self.assertEqual(sorted(self.ids), sorted(self.truth))
        given = {}
        for truth, ids in self.ids.items():
            self.assertEqual(set(ids), {ids[0]}, "%s was given the ids %s" % (truth, sorted(set(ids))))
            model = self.truth[truth].model
            self.assertRegex(ids[0], "^%s_[0-9]+$" % re.escape(model))
            given[ids[0]] = truth
        self.assertEqual(len(given), len(self.truth), "two objects share an id: %s" % self.ids)

    def test_results_have_the_objects_and_poses_near_the_truth(self):
        truth_of = dict((ids[0], t) for t, ids in self.ids.items() if t is not None)
        first = min(self.sent)
        results = [r for r in self.results.snapshot() if r.header.stamp >= first]
        complete = [r for r in results if set(r.object_ids) == set(truth_of)]
        self.assertGreaterEqual(len(complete), rospy.get_param("~min_results", 5), "complete results")
        max_error = rospy.get_param("~max_object_error_m", 0.05)
        for r in results:
            check_result(self, r, list(truth_of), rospy.get_param("~results_per_detection", 3))
            for k, object_id in enumerate(r.object_ids):
                obj = self.truth[truth_of[object_id]]
                self.assertEqual(r.models[k], obj.model)
                p = r.poses[k].position
                error = math.sqrt(sum((a - b) ** 2 for a, b in zip([p.x, p.y, p.z], obj.position)))
                self.assertLess(error, max_error, "%s (%s) in result %s" % (object_id, obj.object_id, r.header.stamp))


if __name__ == "__main__":
    rostest.rosrun("physics_mapper", "detection_scene_test", DetectionSceneTest)
