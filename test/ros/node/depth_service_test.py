#!/usr/bin/python3
"""rostest: ValidateConfiguration with a depth image (the depth term, docs/design.md "Depth fit").

A 20 cm cube may rest at either of two places, both physically valid; the request's depth image
(rendered here analytically, independently of the node's renderer) shows one of them, and
`selection: best_fit` must pick it. Bad images get INVALID_INPUT or TRANSFORM_FAILED with a
message naming the field, and the node keeps answering.
"""
import unittest

import numpy as np
import rospy
import rostest
from sensor_msgs.msg import CameraInfo, Image

import scenes
from physics_mapper.msg import ConfigurationResult, SearchNode
from physics_mapper.srv import ValidateConfiguration, ValidateConfigurationRequest

SERVICE = '/physics_mapper/validate_configuration'
CAMERA_FRAME = 'depth_camera_optical'  # 2 m above the origin, looking straight down (see .test)
WIDTH, HEIGHT, F = 64, 48, 50.0
CX, CY = 31.5, 23.5
CUBE = 0.2
PLACES = [(-0.3, 0.0), (0.3, 0.1)]


def analytic_depth(cube_xy):
    """Depth (m) of a 20 cm cube resting at cube_xy on the ground, seen from the camera."""
    u, v = np.meshgrid(np.arange(WIDTH), np.arange(HEIGHT))
    # Optical frame = world rotated 180 degrees about x: x_w = x_c, y_w = -y_c, z_w = -z_c.
    d = np.stack([(u - CX) / F, -(v - CY) / F, -np.ones_like(u, dtype=float)], axis=-1)
    o = np.array([0.0, 0.0, 2.0])
    lo = np.array([cube_xy[0] - CUBE / 2, cube_xy[1] - CUBE / 2, 0.0])
    hi = np.array([cube_xy[0] + CUBE / 2, cube_xy[1] + CUBE / 2, CUBE])
    with np.errstate(divide='ignore', invalid='ignore'):
        ta = (lo - o) / d
        tb = (hi - o) / d
    t0 = np.nanmax(np.minimum(ta, tb), axis=-1)
    t1 = np.nanmin(np.maximum(ta, tb), axis=-1)
    ground = 2.0 * np.ones((HEIGHT, WIDTH))
    return np.where((t0 <= t1) & (t0 > 0), np.minimum(t0, ground), ground)


def image_32fc1(depth, frame=CAMERA_FRAME):
    msg = Image()
    msg.header.frame_id = frame
    msg.height, msg.width = depth.shape
    msg.encoding = '32FC1'
    msg.is_bigendian = 0
    msg.step = msg.width * 4
    msg.data = depth.astype('<f4').tobytes()
    return msg


def image_16uc1(depth):
    msg = image_32fc1(depth)
    msg.encoding = '16UC1'
    msg.step = msg.width * 2
    msg.data = np.round(depth * 1000.0).astype('<u2').tobytes()
    return msg


def camera_info(width=WIDTH, height=HEIGHT, fx=F):
    info = CameraInfo()
    info.header.frame_id = CAMERA_FRAME
    info.width, info.height = width, height
    info.K = [fx, 0.0, CX, 0.0, F, CY, 0.0, 0.0, 1.0]
    return info


def request(shown, image=None, info=None):
    r = ValidateConfigurationRequest()
    r.scene = scenes.scene([scenes.obj('cube_0', 'cube_20cm',
                                       [((PLACES[0][0], PLACES[0][1], 0.1), 0.6),
                                        ((PLACES[1][0], PLACES[1][1], 0.1), 0.4)])])
    r.selection = 'best_fit'
    # The live map (publish): ~rendered_depth is a live output, as ~result and the markers.
    r.publish = True
    r.return_trace = True
    r.depth = image if image is not None else image_32fc1(analytic_depth(PLACES[shown]))
    r.camera_info = info if info is not None else camera_info()
    return r


class DepthService(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('depth_service_test')
        rospy.wait_for_service(SERVICE, timeout=60.0)
        cls.proxy = rospy.ServiceProxy(SERVICE, ValidateConfiguration)

    def call(self, req):
        # The static transform may arrive a little after the node starts.
        deadline = rospy.Time.now() + rospy.Duration(20.0)
        while True:
            result = self.proxy(req).result
            if result.status != ConfigurationResult.TRANSFORM_FAILED or rospy.Time.now() > deadline \
                    or req.depth.header.frame_id != CAMERA_FRAME:
                return result
            rospy.sleep(0.2)

    def test_best_fit_picks_the_place_the_image_shows(self):
        for shown in (0, 1):
            result = self.call(request(shown))
            self.assertEqual(result.status, ConfigurationResult.SUCCESS, result.message)
            self.assertEqual(list(result.selected), [shown], result.message)
            valid = [n for n in result.trace if n.outcome == SearchNode.VALID]
            self.assertEqual(len(valid), 2, 'both places are physically valid')
            self.assertTrue(all(0.0 <= n.depth_fit <= 1.0 for n in valid))
            self.assertGreater(result.depth_fit, 0.9)
            self.assertEqual(len(result.object_depth_fit), 1)
            self.assertIn('depth fit', result.message)
            # ~rendered_depth: the selection as the same camera sees it (latched).
            rendered = rospy.wait_for_message('/physics_mapper/rendered_depth', Image, timeout=10.0)
            self.assertEqual((rendered.encoding, rendered.width, rendered.height), ('32FC1', WIDTH, HEIGHT))
            self.assertEqual(rendered.header.frame_id, CAMERA_FRAME)
            depth = np.frombuffer(rendered.data, dtype='<f4').reshape(HEIGHT, WIDTH)
            close = np.abs(depth - analytic_depth(PLACES[shown])) < 0.005
            self.assertGreater(close.mean(), 0.98)

    def test_min_depth_fit_rejects_what_the_image_contradicts(self):
        # The image shows the cube at neither hypothesised place.
        r = request(0, image=image_32fc1(analytic_depth((0.0, -0.35))))
        r.min_depth_fit = 0.8
        result = self.call(r)
        self.assertEqual(result.status, ConfigurationResult.NO_VALID_CONFIGURATION, result.message)
        self.assertEqual([n.outcome for n in result.trace], [SearchNode.MISMATCH] * 2)
        self.assertEqual(result.rejected_mismatch, 2)
        self.assertTrue(all(n.depth_fit < 0.8 for n in result.trace))
        r.min_depth_fit = 1.5
        result = self.call(r)
        self.assertEqual(result.status, ConfigurationResult.INVALID_INPUT)
        self.assertIn('min_depth_fit', result.message)

    def test_sixteen_bit_millimetres(self):
        result = self.call(request(1, image=image_16uc1(analytic_depth(PLACES[1]))))
        self.assertEqual(result.status, ConfigurationResult.SUCCESS, result.message)
        self.assertEqual(list(result.selected), [1])

    def test_float_data_labelled_mono16_does_not_claim_every_object_pixel_explained(self):
        # 32-bit floats read as 16-bit millimetres: the fit must not claim that every object pixel is explained.
        wrong = image_32fc1(analytic_depth(PLACES[1]))
        wrong.encoding = 'mono16'
        result = self.call(request(1, image=wrong))
        self.assertIn('depth fit', result.message)
        self.assertNotIn('100% of observed object pixels explained', result.message)

    def test_without_depth_no_depth_term(self):
        r = request(1)
        r.depth = Image()
        result = self.call(r)
        self.assertEqual(result.status, ConfigurationResult.SUCCESS, result.message)
        self.assertEqual(result.depth_fit, -1.0)
        self.assertTrue(all(n.depth_fit == -1.0 for n in result.trace))

    def test_bad_images_name_the_field_and_the_node_keeps_answering(self):
        good = analytic_depth(PLACES[1])
        rgb = image_32fc1(good)
        rgb.encoding = 'rgb8'
        invalid = image_32fc1(np.full((HEIGHT, WIDTH), np.nan))
        cases = [
            ('unknown encoding', request(1, image=rgb), ConfigurationResult.INVALID_INPUT, "field 'encoding'"),
            ('wrong size', request(1, info=camera_info(width=32)), ConfigurationResult.INVALID_INPUT,
             "field 'width'"),
            ('all invalid', request(1, image=invalid), ConfigurationResult.INVALID_INPUT, 'no valid pixel'),
            ('zero focal length', request(1, info=camera_info(fx=0.0)), ConfigurationResult.INVALID_INPUT,
             "field 'K[0] (fx)'"),
            ('frame not in tf', request(1, image=image_32fc1(good, frame='nowhere')),
             ConfigurationResult.TRANSFORM_FAILED, "depth.header.frame_id: no transform from frame 'nowhere'"),
            # Finite and positive, but rays of slope 3e21: Embree aborted the node on them.
            ('tiny focal length', request(1, info=camera_info(fx=1e-20)), ConfigurationResult.INVALID_INPUT,
             "field 'K[0] (fx)'"),
            ('frame with a leading slash', request(1, image=image_32fc1(good, frame='/' + CAMERA_FRAME)),
             ConfigurationResult.INVALID_INPUT, "must not start with '/'"),
            ('NUL in the frame id', request(1, image=image_32fc1(good, frame=CAMERA_FRAME + '\0x')),
             ConfigurationResult.INVALID_INPUT, CAMERA_FRAME + '\\x00x'),
        ]
        for name, req, status, text in cases:
            result = self.call(req)
            self.assertEqual(result.status, status, '%s: %s' % (name, result.message))
            self.assertIn(text, result.message, name)
            # The node still answers a good request.
            self.assertEqual(self.call(request(1)).status, ConfigurationResult.SUCCESS, name)


if __name__ == '__main__':
    rostest.rosrun('physics_mapper', 'depth_service', DepthService)
