#!/usr/bin/python3
"""Unit tests of physics_mapper_adapters.detection_reader and .detection_adapter, on plain
Python stand-ins for the messages of both vision_msgs layouts.

No ROS graph is needed. Run alone: /usr/bin/python3 test/adapters/detection_adapter_test.py --text
"""

import sys
import unittest
from types import SimpleNamespace as S

import numpy as np

from physics_mapper_adapters import problems
from physics_mapper_adapters.detection_adapter import DetectionAdapter

COVARIANCE = list(np.diag([1e-4, 1e-4, 1e-4, 1e-3, 1e-3, 1e-3]).reshape(36))
CLASSES = {7: "cracker_box", "3": "cube_20cm"}


def pose(x, y=0.0, z=0.1, q=(0.0, 0.0, 0.0, 1.0), covariance=None):
    return S(pose=S(position=S(x=x, y=y, z=z), orientation=S(x=q[0], y=q[1], z=q[2], w=q[3])),
             covariance=list(covariance) if covariance is not None else [0.0] * 36)


def result(class_id, score, x, **kwargs):
    """A result of the ROS 1 layout (int64 id)."""
    return S(id=class_id, score=score, pose=pose(x, **kwargs))


def result_ros2(class_id, score, x, **kwargs):
    """A result of the later layout (hypothesis.class_id, a string)."""
    return S(hypothesis=S(class_id=str(class_id), score=score), pose=pose(x, **kwargs))


def detection(*results, frame=""):
    return S(header=S(frame_id=frame), results=list(results))


def array(*detections, frame="camera"):
    return S(header=S(frame_id=frame), detections=list(detections))


def reasons(found):
    return [(p.reason, p.field) for p, _ in found]


class DetectionAdapterTest(unittest.TestCase):
    def test_each_detection_is_one_object_and_its_results_its_hypotheses(self):
        adapter = DetectionAdapter(CLASSES, floor=0.0)
        objects, found = adapter.adapt(array(detection(result(3, 0.6, 0.0), result(3, 0.2, 0.01)),
                                             detection(result(7, 0.9, 0.5, covariance=COVARIANCE))), 1.0)
        self.assertEqual(found, [])
        self.assertEqual([(o.object_id, o.model) for o in objects], [("cube_20cm_1", "cube_20cm"),
                                                                     ("cracker_box_1", "cracker_box")])
        np.testing.assert_allclose([h[2] for h in objects[0].hypotheses], [0.75, 0.25], atol=1e-12)
        self.assertIsNone(objects[0].estimate)
        np.testing.assert_allclose(objects[1].estimate[2], np.reshape(COVARIANCE, (6, 6)))
        np.testing.assert_allclose(objects[1].estimate[0], [0.5, 0.0, 0.1])

    def test_the_later_layout_reads_alike(self):
        a = DetectionAdapter(CLASSES, floor=0.0).adapt(array(detection(result(3, 0.6, 0.0), result(3, 0.2, 0.01))), 1.0)
        b = DetectionAdapter(CLASSES, floor=0.0).adapt(array(detection(result_ros2(3, 0.6, 0.0),
                                                                       result_ros2(3, 0.2, 0.01))), 1.0)
        self.assertEqual([(o.object_id, [h[2] for h in o.hypotheses]) for o in a[0]],
                         [(o.object_id, [h[2] for h in o.hypotheses]) for o in b[0]])

    def test_the_estimate_is_the_most_probable_result_with_a_covariance(self):
        objects, _ = DetectionAdapter(CLASSES).adapt(array(detection(
            result(3, 0.9, 0.0), result(3, 0.5, 0.02, covariance=COVARIANCE),
            result(3, 0.3, 0.04, covariance=np.array(COVARIANCE) * 2))), 1.0)
        np.testing.assert_allclose(objects[0].estimate[0], [0.02, 0.0, 0.1])

    def test_ids_stay_with_objects_over_reordered_and_missing_frames(self):
        adapter = DetectionAdapter(CLASSES)
        truth = {"left": -0.1005, "right": 0.1005}
        rng = np.random.default_rng(5)
        names = {}
        for t in range(100):
            seen = [k for k in truth if rng.random() > 0.1]
            rng.shuffle(seen)
            dets = [detection(result(3, 0.8, truth[k] + rng.normal(0, 0.01))) for k in seen]
            objects, _ = adapter.adapt(array(*dets), 0.1 * t)
            for k, o in zip(seen, objects):
                self.assertEqual(names.setdefault(k, o.object_id), o.object_id, "frame %d" % t)
        self.assertEqual(sorted(names.values()), ["cube_20cm_1", "cube_20cm_2"])

    def test_bad_values_are_counted_and_the_rest_goes_through(self):
        adapter = DetectionAdapter(CLASSES)
        bad_covariance = list(COVARIANCE)
        bad_covariance[3] = float("nan")
        objects, found = adapter.adapt(array(
            detection(),
            detection(result(3, 0.9, float("nan")), result(3, 0.5, 0.0)),
            detection(result(3, 0.9, 0.3, q=(0.0, 0.0, 0.0, 0.5))),
            detection(result(3, float("inf"), 0.6)),
            detection(result(3, 0.9, 0.9, covariance=bad_covariance)),
            detection(result(99, 0.9, 1.2)),
            detection(result(7, 0.4, 1.5), result(3, 0.9, 1.5)),
            detection(result(3, 0.9, 1.8), frame="elsewhere"),
            detection(result(3, 0.9, 2.1), frame="camera")), 1.0)
        self.assertEqual(reasons(found), [
            (problems.NO_RESULTS, "detections[0].results"),
            (problems.BAD_POSE, "detections[1].results[0].pose.pose.position.x"),
            (problems.BAD_POSE, "detections[2].results[0].pose.pose.orientation"),
            (problems.BAD_SCORE, "detections[3].results[0].score"),
            (problems.BAD_COVARIANCE, "detections[4].results[0].pose.covariance[3]"),
            (problems.UNKNOWN_CLASS, "detections[5].results[0]"),
            (problems.OTHER_CLASS, "detections[6].results[0]"),
            (problems.DETECTION_FRAME, "detections[7].header.frame_id")])
        # Kept: the finite result of detections[1], the pose of [4] without its covariance, [6]'s
        # cube and [8] (its own frame is the array's).
        self.assertEqual([o.detection_index for o in objects], [1, 4, 6, 8])
        self.assertIsNone(objects[1].estimate)
        self.assertEqual(len(objects[2].hypotheses), 1)
        self.assertIn("is nan, must be finite", str(found[1][0]))
        self.assertIn("the result is dropped (counted as 'results with a bad pose'", str(found[1][0]))

    def test_each_kind_of_problem_is_new_once_and_each_unknown_class_once(self):
        adapter = DetectionAdapter(CLASSES)
        bad = array(detection(), detection(result(99, 0.9, 0.0)), detection(result(98, 0.9, 0.5)))
        first = adapter.adapt(bad, 1.0)[1]
        second = adapter.adapt(bad, 1.1)[1]
        self.assertEqual([new for _, new in first], [True, True, True])
        self.assertEqual([new for _, new in second], [False, False, False])
        self.assertEqual(adapter.counter.counts[problems.UNKNOWN_CLASS], 4)
        self.assertEqual(adapter.counter.total(), 6)

    def test_a_class_whose_model_the_node_lacks_is_an_unknown_class(self):
        adapter = DetectionAdapter(CLASSES, models=["cube_20cm"])
        self.assertEqual(adapter.unavailable, {"7": "cracker_box"})
        objects, found = adapter.adapt(array(detection(result(7, 0.9, 0.0)), detection(result(3, 0.9, 0.5))), 0.0)
        self.assertEqual([o.model for o in objects], ["cube_20cm"])
        self.assertEqual(reasons(found), [(problems.UNKNOWN_CLASS, "detections[0].results[0]")])
        self.assertIn("mapped to 'cracker_box', which is not one of the node's object_models", found[0][0].detail)

    def test_arrays_without_a_frame_or_in_another_frame_are_dropped(self):
        adapter = DetectionAdapter(CLASSES, forget_after_sec=1.0)
        good = detection(result(3, 0.9, 0.0))
        self.assertEqual(len(adapter.adapt(array(good), 0.0)[0]), 1)
        objects, found = adapter.adapt(array(good, frame=""), 0.1)
        self.assertEqual((objects, reasons(found)), ([], [(problems.EMPTY_FRAME, "header.frame_id")]))
        objects, found = adapter.adapt(array(good, frame="map"), 0.2)
        self.assertEqual((objects, reasons(found)), ([], [(problems.FRAME_CHANGED, "header.frame_id")]))
        self.assertIn("the ids alive are in 'camera'", found[0][0].detail)
        # Once the ids of 'camera' are forgotten, 'map' is taken.
        self.assertEqual([o.object_id for o in adapter.adapt(array(good, frame="map"), 1.5)[0]], ["cube_20cm_2"])

    def test_status_lists_every_count(self):
        adapter = DetectionAdapter(CLASSES)
        adapter.adapt(array(detection(result(3, 0.9, 0.0)), detection()), 0.0)
        status = dict(adapter.status())
        self.assertEqual((status["arrays received"], status["scenes published"], status["ids given"]), (1, 1, 1))
        self.assertEqual(status[problems.NO_RESULTS], 1)
        for reason in problems.REASONS:
            self.assertIn(reason, status)

    def test_bad_settings_are_refused(self):
        for kwargs in ({"class_models": {1: ""}}, {"class_models": CLASSES, "floor": 2.0},
                       {"class_models": CLASSES, "gate_m": 0.0}, {"class_models": CLASSES, "forget_after_sec": -1}):
            with self.assertRaises(ValueError):
                DetectionAdapter(**kwargs)


if __name__ == "__main__":
    if "--text" in sys.argv:
        unittest.main(argv=[sys.argv[0]], verbosity=2)
    else:
        import rosunit
        rosunit.unitrun("physics_mapper", "adapters_detection_adapter", DetectionAdapterTest)
