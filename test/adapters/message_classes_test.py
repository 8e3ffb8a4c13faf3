#!/usr/bin/python3
"""Unit tests of physics_mapper_adapters.message_classes: vision_msgs classes without vision_msgs.

No ROS graph is needed (genmsg, genpy and the installed std_msgs, geometry_msgs, sensor_msgs
definitions are). Run alone: /usr/bin/python3 test/adapters/message_classes_test.py --text
"""

import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))
from vision_msgs_classes import ARRAY_TYPE, vision_msgs_classes  # noqa: E402

from physics_mapper_adapters.message_classes import (NOETIC_DETECTION_ARRAY_MD5, ClassCache,  # noqa: E402
                                                     detection_array_class)


def sample(classes):
    """An array of the tests' class with one detection of two results."""
    msg = classes[ARRAY_TYPE]()
    msg.header.frame_id = "camera"
    detection = classes["vision_msgs/Detection3D"]()
    for class_id, score, x in ((7, 0.8, 0.25), (7, 0.1, 0.5)):
        result = classes["vision_msgs/ObjectHypothesisWithPose"](id=class_id, score=score)
        result.pose.pose.position.x = x
        result.pose.pose.orientation.w = 1.0
        result.pose.covariance = [0.5] * 36
        detection.results.append(result)
    msg.detections.append(detection)
    return msg


def serialised(msg):
    from io import BytesIO
    buffer = BytesIO()
    msg.serialize(buffer)
    return buffer.getvalue()


class MessageClassesTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.classes = vision_msgs_classes()

    def test_the_packages_layout_is_the_noetic_release(self):
        self.assertEqual(detection_array_class()._md5sum, NOETIC_DETECTION_ARRAY_MD5)
        self.assertEqual(self.classes[ARRAY_TYPE]._md5sum, NOETIC_DETECTION_ARRAY_MD5)

    def test_a_class_is_built_from_the_connection_header_and_reads_the_payload(self):
        test_class = self.classes[ARRAY_TYPE]
        header = {"type": test_class._type, "md5sum": test_class._md5sum, "message_definition": test_class._full_text}
        cache = ClassCache()
        built = cache.resolve(header)
        self.assertIs(cache.resolve(header), built)
        msg = built().deserialize(serialised(sample(self.classes)))
        self.assertEqual(msg.header.frame_id, "camera")
        self.assertEqual([(r.id, r.score, r.pose.pose.position.x) for r in msg.detections[0].results],
                         [(7, 0.8, 0.25), (7, 0.1, 0.5)])
        self.assertEqual(list(msg.detections[0].results[1].pose.covariance), [0.5] * 36)

    def test_the_demos_class_speaks_the_same_wire_format(self):
        msg = detection_array_class()().deserialize(serialised(sample(self.classes)))
        self.assertEqual(msg.detections[0].results[0].id, 7)

    def test_a_definition_that_does_not_parse_is_a_value_error(self):
        with self.assertRaises(ValueError):
            ClassCache().resolve({"type": ARRAY_TYPE, "md5sum": "0" * 32, "message_definition": "Nonsense[ x y"})


if __name__ == "__main__":
    if "--text" in sys.argv:
        unittest.main(argv=[sys.argv[0]], verbosity=2)
    else:
        import rosunit
        rosunit.unitrun("physics_mapper", "adapters_message_classes", MessageClassesTest)
