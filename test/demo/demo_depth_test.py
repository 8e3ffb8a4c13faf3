#!/usr/bin/python3
"""rostest: the demo with depth:=true (simulated depth camera -> physics_mapper_node).

For ~duration_sec of a static scene: every result after the first image is scored against the
depth image (depth_fit in [0, 1], the fit in the message); the image is 32FC1 with its camera
info, missing pixels as NaN and the camera's frame in tf; ~rendered_depth comes in the same
camera; and the selection never flips between consecutive valid maps
(physics_mapper_demo.selection_flips: an object moving more than 5 cm).
"""

import os
import sys
import unittest

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)

import numpy as np  # noqa: E402
import rospy  # noqa: E402
import rostest  # noqa: E402
import tf2_ros  # noqa: E402
from sensor_msgs.msg import CameraInfo, Image  # noqa: E402

from demo_checks import Collector  # noqa: E402
from physics_mapper.msg import ConfigurationResult  # noqa: E402
from physics_mapper_demo.scene import load_scene  # noqa: E402
from physics_mapper_demo.selection_flips import count_flips  # noqa: E402

CAMERA_FRAME = "depth_camera_optical"


def arrays(result):
    positions = [[p.position.x, p.position.y, p.position.z] for p in result.poses]
    orientations = [[p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w] for p in result.poses]
    return result.valid, positions, orientations


class DemoDepthTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("demo_depth_test")
        cls.scene = load_scene(rospy.get_param("~scene_file"))
        duration = rospy.get_param("~duration_sec", 30.0)
        cls.results, cls.images, cls.infos, cls.rendered = Collector(), Collector(), Collector(), Collector()
        cls.tf_buffer = tf2_ros.Buffer()
        cls.tf_listener = tf2_ros.TransformListener(cls.tf_buffer)
        cls.subscribers = [
            rospy.Subscriber("/physics_mapper/result", ConfigurationResult, cls.results, queue_size=50),
            rospy.Subscriber("/camera/depth/image_rect", Image, cls.images, queue_size=5),
            rospy.Subscriber("/camera/depth/camera_info", CameraInfo, cls.infos, queue_size=5),
            rospy.Subscriber("/physics_mapper/rendered_depth", Image, cls.rendered, queue_size=5),
        ]
        ids = set(cls.scene.object_ids)
        # The first complete result, then duration_sec of cycles (wall time).
        cls.results.wait_for(lambda rs: any(set(r.object_ids) == ids for r in rs), 60.0)
        start = len(cls.results.snapshot())
        cls.results.wait_for(lambda rs: False, duration)
        cls.cycle_results = [r for r in cls.results.snapshot()[start:] if set(r.object_ids) == ids]

    def test_every_result_is_scored_against_the_image(self):
        self.assertGreaterEqual(len(self.cycle_results), 20, "results in the run")
        for r in self.cycle_results:
            self.assertTrue(0.0 <= r.depth_fit <= 1.0, "%s: depth_fit %s (%s)" % (r.header.stamp, r.depth_fit, r.message))
            self.assertIn("depth fit", r.message)
            self.assertNotIn("no depth term", r.message)
            self.assertEqual(len(r.object_depth_fit), len(r.object_ids))

    def test_camera_outputs(self):
        image, info = self.images.snapshot()[-1], self.infos.snapshot()[-1]
        self.assertEqual(image.encoding, "32FC1")
        self.assertEqual((image.width, image.height), (info.width, info.height))
        self.assertEqual(image.header.frame_id, CAMERA_FRAME)
        self.assertGreater(info.K[0], 0.0)
        depth = np.frombuffer(image.data, dtype="<f4").reshape(image.height, image.width)
        finite = np.isfinite(depth)
        self.assertGreater(finite.mean(), 0.5, "most pixels measured")
        self.assertGreater((~finite).sum(), 0, "grazing angles and edges give missing pixels")
        self.assertTrue(np.all((depth[finite] > 0.2) & (depth[finite] < 6.0)))
        transform = self.tf_buffer.lookup_transform("map", CAMERA_FRAME, rospy.Time(0), rospy.Duration(5.0))
        self.assertGreater(transform.transform.translation.z, 0.3, "the camera stands above the scene")
        rendered = self.rendered.snapshot()[-1]
        self.assertEqual((rendered.width, rendered.height, rendered.header.frame_id),
                         (image.width, image.height, CAMERA_FRAME))

    def test_selection_never_flips(self):
        flips = count_flips([arrays(r) for r in self.cycle_results])
        self.assertGreaterEqual(flips["pairs"], 10, flips)
        self.assertEqual(flips["flips"], 0, flips)


if __name__ == "__main__":
    rostest.rosrun("physics_mapper", "demo_depth_test", DemoDepthTest)
