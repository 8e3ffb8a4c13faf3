#!/usr/bin/python3
"""rostest: the detection_adapter's bad inputs (docs/connect_your_detector.md, "Common errors").

Each case is an array with one bad detection (or an array-level fault) beside a good one, sent
twice: the good detection must reach scene_hypotheses, the adapter's diagnostics must count the
problem twice and /rosout must carry its warning, naming the field, once. A publisher of
std_msgs/String on the same topic (rostopic pub, a process of its own: a second type on one topic
in one rospy process would share the first's connection) is counted and logged the same way, and
the adapter keeps working after every case.
"""

import os
import subprocess
import sys
import time
import unittest

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "demo"))

import rospy  # noqa: E402
import rostest  # noqa: E402
from demo_checks import Collector  # noqa: E402
from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402
from rosgraph_msgs.msg import Log  # noqa: E402
from vision_msgs_classes import ARRAY_TYPE, vision_msgs_classes  # noqa: E402

from physics_mapper.msg import SceneHypotheses  # noqa: E402
from physics_mapper_adapters import problems  # noqa: E402

TOPIC = "/bad_detector/detections"
CUBE = 101  # cube_20cm in config/demo_class_map.yaml
WAIT_SEC = 20.0

CLASSES = vision_msgs_classes()


def result(class_id=CUBE, x=0.0, score=0.9, w=1.0):
    r = CLASSES["vision_msgs/ObjectHypothesisWithPose"](id=class_id, score=score)
    r.pose.pose.position.x, r.pose.pose.position.z, r.pose.pose.orientation.w = x, 0.1, w
    return r


def detection(*results, frame=""):
    d = CLASSES["vision_msgs/Detection3D"](results=list(results))
    d.header.frame_id = frame
    return d


def array(frame, *detections):
    a = CLASSES[ARRAY_TYPE](detections=list(detections))
    a.header.frame_id, a.header.stamp = frame, rospy.Time.now()
    return a


def nan_covariance():
    r = result(x=0.5)
    r.pose.covariance = [1e-4 if k % 7 == 0 else 0.0 for k in range(36)]
    r.pose.covariance[14] = float("nan")
    return r


#: (reason, field in the warning, the bad detection); each array also holds a good cube at x = 1.
CASES = [
    (problems.NO_RESULTS, "detections[0].results is empty", detection()),
    (problems.BAD_POSE, "detections[0].results[0].pose.pose.position.x is nan", detection(result(x=float("nan")))),
    (problems.BAD_COVARIANCE, "detections[0].results[0].pose.covariance[14] is nan", detection(nan_covariance())),
    (problems.UNKNOWN_CLASS, "detections[0].results[0] has class id 999", detection(result(class_id=999))),
]


class DetectionBadInputsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("detection_bad_inputs_test")
        cls.scenes, cls.logs, cls.diagnostics = Collector(), Collector(), Collector()
        cls.subscribers = [rospy.Subscriber("/scene_hypotheses", SceneHypotheses, cls.scenes, queue_size=50),
                           rospy.Subscriber("/rosout", Log, cls.logs, queue_size=200),
                           rospy.Subscriber("/diagnostics", DiagnosticArray, cls.diagnostics, queue_size=50)]
        cls.publisher = rospy.Publisher(TOPIC, CLASSES[ARRAY_TYPE], queue_size=10)
        end = time.monotonic() + WAIT_SEC
        while cls.publisher.get_num_connections() == 0 and time.monotonic() < end:
            time.sleep(0.05)
        time.sleep(0.5)  # the /rosout and /scene_hypotheses connections too

    def send(self, msg, expected=True):
        """Publish and wait for the adapter's scene of it (briefly when none is expected);
        @return that scene or None."""
        stamp = msg.header.stamp
        self.publisher.publish(msg)
        self.scenes.wait_for(lambda m: any(s.header.stamp == stamp for s in m), 5.0 if expected else 1.0)
        found = [s for s in self.scenes.snapshot() if s.header.stamp == stamp]
        return found[0] if found else None

    def counts(self, after):
        """The adapter's latest diagnostics values published after ``after`` (wall time)."""
        self.diagnostics.wait_for(lambda m: len(m) > after + 2, 5.0)
        for msg in reversed(self.diagnostics.snapshot()):
            for status in msg.status:
                if status.name == "detection_adapter: input":
                    return dict((v.key, v.value) for v in status.values)
        return {}

    def warnings(self, text):
        time.sleep(0.3)
        return [m.msg for m in self.logs.snapshot() if m.name == "/detection_adapter" and text in m.msg]

    def good(self):
        return detection(result(x=1.0))

    def test_1_each_bad_detection_is_counted_logged_once_and_the_rest_goes_through(self):
        for reason, field, bad in CASES:
            for _ in range(2):
                scene = self.send(array("camera", bad, self.good()))
                self.assertIsNotNone(scene, "%s: the good detection did not go through" % reason)
                self.assertEqual([o.hypotheses[0].pose.position.x for o in scene.objects][-1], 1.0)
            self.assertEqual(int(self.counts(len(self.diagnostics.snapshot())).get(reason, -1)), 2, reason)
            self.assertEqual(len(self.warnings(field)), 1, "%s: warnings %s" % (field, self.warnings("")))

    def test_2_an_array_in_another_frame_than_the_last_is_dropped(self):
        self.assertIsNotNone(self.send(array("camera", self.good())))
        for _ in range(2):
            self.assertIsNone(self.send(array("other_camera", self.good()), expected=False))
        self.assertEqual(int(self.counts(len(self.diagnostics.snapshot()))[problems.FRAME_CHANGED]), 2)
        self.assertEqual(len(self.warnings("header.frame_id is 'other_camera', the ids alive are in 'camera'")), 1)
        self.assertIsNotNone(self.send(array("camera", self.good())))

    def test_3_a_publisher_of_another_type_is_counted_and_the_adapter_keeps_working(self):
        for _ in range(2):
            subprocess.run(["rostopic", "pub", "-1", TOPIC, "std_msgs/String", "data: not a detection"], timeout=30,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
        self.assertEqual(int(self.counts(len(self.diagnostics.snapshot()))[problems.WRONG_TYPE]), 2)
        self.assertEqual(len(self.warnings("type is std_msgs/String")), 1, self.warnings(""))
        self.assertIsNotNone(self.send(array("camera", self.good())))


if __name__ == "__main__":
    rostest.rosrun("physics_mapper", "detection_bad_inputs_test", DetectionBadInputsTest)
