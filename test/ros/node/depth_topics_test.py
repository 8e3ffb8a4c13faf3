#!/usr/bin/python3
"""rostest: depth input on topics (depth_topic, camera_info_topic, max_depth_age_sec).

The scene of depth_service_test (a 20 cm cube that may rest at either of two places, both
physically valid) comes in on ~scene_hypotheses; the depth image, rendered analytically here,
comes in on the node's depth topics. A live image decides the selection and the result carries
its depth fit; an image older than max_depth_age_sec is not used (and the result says so); bad
images are reported on ~result naming the field, and the node goes on.
"""
import unittest

import rospy
import rostest
from sensor_msgs.msg import CameraInfo, Image

import depth_service_test as images
import scenes
from physics_mapper.msg import ConfigurationResult, SceneHypotheses
from topics_test import Latest

NODE = '/physics_mapper'
DEPTH_TOPIC = '/camera/depth/image'
INFO_TOPIC = '/camera/depth/camera_info'
WAIT_SEC = 30.0


def cube_scene(stamp):
    s = scenes.scene([scenes.obj('cube_0', 'cube_20cm',
                                 [((images.PLACES[0][0], images.PLACES[0][1], 0.1), 0.6),
                                  ((images.PLACES[1][0], images.PLACES[1][1], 0.1), 0.4)])])
    s.header.stamp = stamp
    return s


class DepthTopics(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('depth_topics_test')
        cls.results = Latest(NODE + '/result', ConfigurationResult)
        cls.scene_pub = rospy.Publisher(NODE + '/scene_hypotheses', SceneHypotheses, queue_size=1)
        cls.depth_pub = rospy.Publisher(DEPTH_TOPIC, Image, queue_size=5)
        cls.info_pub = rospy.Publisher(INFO_TOPIC, CameraInfo, queue_size=5)
        deadline = rospy.get_time() + WAIT_SEC
        while rospy.get_time() < deadline and (cls.scene_pub.get_num_connections() == 0 or
                                               cls.depth_pub.get_num_connections() == 0 or
                                               cls.info_pub.get_num_connections() == 0 or
                                               cls.results.subscriber.get_num_connections() == 0):
            rospy.sleep(0.1)

    def cycle(self, image, stamp=None, image_stamp=None, predicate=None):
        """Publishes camera info, image and scene (as a camera and a pose estimator would, the
        image first) until a result of this cycle's stamp satisfies `predicate`."""
        for _ in range(int(WAIT_SEC)):
            now = rospy.Time.now() if stamp is None else stamp
            info = images.camera_info()
            info.header.stamp = now if image_stamp is None else image_stamp
            image.header.stamp = info.header.stamp
            self.info_pub.publish(info)
            self.depth_pub.publish(image)
            rospy.sleep(0.05)
            self.scene_pub.publish(cube_scene(now))
            result = self.results.wait(lambda r: r.header.stamp == now and r.status != ConfigurationResult.INVALID_INPUT
                                       and (predicate is None or predicate(r)), timeout=1.0)
            if result is not None:
                return result
        return None

    def test_a_live_image_decides_and_the_result_has_its_depth_fit(self):
        for shown, encode in ((0, images.image_32fc1), (1, images.image_16uc1), (0, images.image_32fc1)):
            image = encode(images.analytic_depth(images.PLACES[shown]))
            result = self.cycle(image, predicate=lambda r: r.depth_fit >= 0.0)
            self.assertIsNotNone(result, 'no result with a depth fit')
            self.assertEqual(result.status, ConfigurationResult.SUCCESS, result.message)
            self.assertEqual(list(result.selected), [shown], result.message)
            self.assertGreater(result.depth_fit, 0.9, result.message)
            self.assertEqual(len(result.object_depth_fit), 1)
            self.assertIn('depth fit', result.message)
            self.assertNotIn('no depth term', result.message)
        rendered = rospy.wait_for_message(NODE + '/rendered_depth', Image, timeout=10.0)
        self.assertEqual(rendered.header.frame_id, images.CAMERA_FRAME)
        self.assertEqual((rendered.width, rendered.height), (images.WIDTH, images.HEIGHT))

    def test_a_stale_image_is_ignored(self):
        rospy.sleep(1.0)  # images of other tests are older than max_depth_age_sec now
        now = rospy.Time.now()
        image = images.image_32fc1(images.analytic_depth(images.PLACES[1]))
        result = self.cycle(image, stamp=now, image_stamp=now - rospy.Duration(3.0))
        self.assertIsNotNone(result)
        self.assertEqual(result.status, ConfigurationResult.SUCCESS, result.message)
        self.assertEqual(result.depth_fit, -1.0, 'a 3 s old image must not score the search')
        self.assertIn('no depth term', result.message)
        self.assertIn('max_depth_age_sec 0.5', result.message)
        # Without the image, best_fit is min_jitter: either place, but no depth figures.
        self.assertEqual(len(result.object_depth_fit), 0)

    def test_bad_images_are_reported_and_the_node_goes_on(self):
        good = images.analytic_depth(images.PLACES[1])
        rgb = images.image_32fc1(good)
        rgb.encoding = 'rgb8'
        narrow = images.image_32fc1(good[:, :32])
        cases = [('unknown encoding', rgb, "field 'encoding'"), ('wrong size', narrow, "field 'width'")]
        for name, image, text in cases:
            since = rospy.Time.now()
            found = None
            for _ in range(int(WAIT_SEC)):
                image.header.stamp = rospy.Time.now()
                self.depth_pub.publish(image)
                found = self.results.wait(lambda r: r.status == ConfigurationResult.INVALID_INPUT and
                                          r.header.stamp >= since and 'depth image' in r.message, timeout=1.0)
                if found is not None:
                    break
            self.assertIsNotNone(found, name)
            self.assertIn(text, found.message, name)
            self.assertIn(DEPTH_TOPIC, found.message, name)
            # The node goes on: a good image still decides the next search.
            result = self.cycle(images.image_32fc1(good), predicate=lambda r: r.depth_fit >= 0.0)
            self.assertIsNotNone(result, name)
            self.assertEqual(list(result.selected), [1], name)
        # An image in a frame tf does not know: that search runs without the depth term.
        now = rospy.Time.now()
        result = self.cycle(images.image_32fc1(good, frame='nowhere'), stamp=now,
                            predicate=lambda r: 'no depth term' in r.message)
        self.assertIsNotNone(result)
        self.assertEqual(result.status, ConfigurationResult.SUCCESS, result.message)
        self.assertIn("'nowhere'", result.message)

    def test_c_min_depth_fit_set_by_dynamic_reconfigure(self):
        import dynamic_reconfigure.client
        client = dynamic_reconfigure.client.Client(NODE, timeout=30.0)
        client.update_configuration({'min_depth_fit': 0.8})
        try:
            # The image shows the cube at neither hypothesised place: both contradict it.
            elsewhere = images.image_32fc1(images.analytic_depth((0.0, -0.35)))
            result = self.cycle(elsewhere, predicate=lambda r: r.status == ConfigurationResult.NO_VALID_CONFIGURATION)
            self.assertIsNotNone(result, 'min_depth_fit 0.8 must reject both places')
            self.assertEqual(result.rejected_mismatch, 2, result.message)
        finally:
            client.update_configuration({'min_depth_fit': 0.0})
        result = self.cycle(images.image_32fc1(images.analytic_depth(images.PLACES[0])),
                            predicate=lambda r: r.status == ConfigurationResult.SUCCESS and r.depth_fit >= 0.0)
        self.assertIsNotNone(result)
        self.assertEqual(list(result.selected), [0])


if __name__ == '__main__':
    rostest.rosrun('physics_mapper', 'depth_topics', DepthTopics)
