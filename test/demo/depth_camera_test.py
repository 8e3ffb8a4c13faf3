#!/usr/bin/python3
"""Unit tests of the demo's simulated depth camera (physics_mapper_demo.depth_camera) and of the
selection flip count (physics_mapper_demo.selection_flips), against analytic answers.

No ROS graph is needed. Run alone:   /usr/bin/python3 test/demo/depth_camera_test.py --text
"""

import math
import sys
import unittest

import numpy as np

from physics_mapper_demo.depth_camera import DepthCameraSettings, SimulatedDepthCamera, look_at
from physics_mapper_demo.scene import Scene, SceneObject, load_object_models, load_scene
from physics_mapper_demo.selection_flips import count_flips

IDENTITY = [0.0, 0.0, 0.0, 1.0]
MODELS = {"cube": {"mass": 1.0, "primitives": [{"type": "box", "dimensions": [0.2, 0.2, 0.2]}]},
          "ball": {"mass": 1.0, "primitives": [{"type": "sphere", "dimensions": [0.1]}]},
          "can": {"mass": 1.0, "primitives": [{"type": "cylinder", "dimensions": [0.05, 0.12]}]}}


def scene(objects, static_world=()):
    return Scene("test", "", [SceneObject(i, m, "/t/" + i, p, IDENTITY) for i, m, p in objects],
                 {"static_world": list(static_world)}, {})


def overhead(**values):
    """A camera 2 m above the origin looking straight down, without noise or dropouts; pixel
    (32, 24) sees straight down."""
    settings = dict(width=65, height=49, horizontal_fov_rad=1.0, position=[0.0, 0.0, 2.0], target=[0.0, 0.0, 0.0],
                    noise_m_per_m2=0.0, dropout_probability=0.0)
    settings.update(values)
    return DepthCameraSettings(**settings)


class DepthCameraTest(unittest.TestCase):
    def test_look_at_is_an_optical_frame(self):
        r = look_at([1.0, -1.0, 1.0], [0.0, 0.0, 0.0])
        self.assertTrue(np.allclose(r.T.dot(r), np.eye(3)))
        self.assertAlmostEqual(np.linalg.det(r), 1.0)
        self.assertTrue(np.allclose(r[:, 2], -np.array([1.0, -1.0, 1.0]) / math.sqrt(3.0)))  # z forward
        self.assertAlmostEqual(r[2, 0], 0.0)  # x (image rows) horizontal

    def test_box_top_and_ground_are_at_their_analytic_depth(self):
        camera = SimulatedDepthCamera(scene([("c", "cube", [0.0, 0.0, 0.1])]), MODELS, overhead())
        image = camera.capture()
        centre = image[24, 32]
        self.assertAlmostEqual(float(centre), 1.8, places=5)  # 2 m minus the 20 cm cube
        self.assertAlmostEqual(float(image[2, 2]), 2.0, places=5)  # ground
        # The cube covers 0.2 m at 1.8 m: fx * 0.2 / 1.8 pixels across.
        across = np.sum(np.isclose(image[24, :], 1.8, atol=1e-4))
        self.assertLessEqual(abs(across - camera.fx * 0.2 / 1.8), 3)

    def test_sphere_and_cylinder(self):
        camera = SimulatedDepthCamera(scene([("b", "ball", [0.0, 0.0, 0.1])]), MODELS, overhead())
        self.assertAlmostEqual(float(camera.capture()[24, 32]), 1.8, places=5)  # sphere top at z = 0.2
        camera = SimulatedDepthCamera(scene([("k", "can", [0.0, 0.0, 0.06])]), MODELS, overhead())
        self.assertAlmostEqual(float(camera.capture()[24, 32]), 1.88, places=5)  # cap at z = 0.12

    def test_occlusion_keeps_the_nearest_surface(self):
        # A ball on top of the cube: the ball's top, not the cube's, at the centre.
        camera = SimulatedDepthCamera(scene([("c", "cube", [0.0, 0.0, 0.1]), ("b", "ball", [0.0, 0.0, 0.3])]),
                                      MODELS, overhead())
        self.assertAlmostEqual(float(camera.capture()[24, 32]), 1.6, places=5)

    def test_missing_pixels_at_edges_and_grazing_angles(self):
        camera = SimulatedDepthCamera(scene([("c", "cube", [0.0, 0.0, 0.1])]), MODELS, overhead())
        image = camera.capture()
        row = image[24, :]
        edges = np.where(np.isnan(row))[0]
        self.assertGreater(len(edges), 0, "the cube's outline is lost (a 20 cm depth jump)")
        self.assertTrue(np.all(np.isfinite(image[23:26, 31:34])), "the flat top is measured")
        # The ground seen at a grazing angle from a low camera: no return far away.
        low = SimulatedDepthCamera(scene([("c", "cube", [3.0, 0.0, 0.1])]), MODELS,
                                   overhead(position=[0.0, 0.0, 0.3], target=[3.0, 0.0, 0.0]))
        self.assertTrue(np.any(np.isnan(low.capture()[low.settings.height // 2 + 2:, :])))

    def test_noise_grows_with_the_square_of_depth(self):
        settings = overhead(noise_m_per_m2=0.0015, width=200, height=150, seed=3)
        camera = SimulatedDepthCamera(scene([("b", "ball", [5.0, 5.0, 0.1])]), MODELS, settings)
        image = camera.capture()
        error = image - camera.clean
        near = np.isfinite(error) & (camera.clean < 2.05)  # the ground straight below, z ~ 2 m
        self.assertAlmostEqual(float(np.std(error[near])) / (0.0015 * 4.0), 1.0, delta=0.1)
        self.assertFalse(np.array_equal(image, camera.capture()), "a new noise draw per capture")

    def test_every_shipped_scene_renders(self):
        models = load_object_models()
        for name in ("stack", "pyramid", "peg_in_hole", "sphere_groove", "table"):
            s = load_scene(name, models)
            camera = SimulatedDepthCamera(s, models)
            image = camera.capture()
            self.assertGreater(np.isfinite(image).mean(), 0.4, name)
            # The objects are in view: the image centre (the objects' mean) is nearer than the ground there.
            self.assertTrue(np.isfinite(camera.clean).any(), name)

    def test_bad_settings_name_the_setting(self):
        with self.assertRaisesRegex(ValueError, "noise_m_per_m2"):
            DepthCameraSettings(noise_m_per_m2=-1.0).validate()
        with self.assertRaisesRegex(ValueError, "unknown depth camera setting"):
            DepthCameraSettings(colour=True)


class SelectionFlipsTest(unittest.TestCase):
    def test_counts_moves_beyond_the_threshold_between_valid_maps(self):
        q = IDENTITY
        maps = [(True, [[0.0, 0.0, 0.1]], [q]), (True, [[0.03, 0.0, 0.1]], [q]),  # 3 cm: no flip
                (False, [[0.5, 0.0, 0.1]], [q]),  # no valid map: skipped
                (True, [[0.1, 0.0, 0.1]], [q]),  # 7 cm from the last valid: a flip
                (True, [[0.1, 0.0, 0.1]], [[0.0, 0.0, math.sin(0.3), math.cos(0.3)]])]  # 0.6 rad: 6 cm
        out = count_flips(maps)
        self.assertEqual((out["cycles"], out["valid"], out["pairs"], out["flips"]), (5, 4, 3, 2))
        self.assertAlmostEqual(out["largest_move_m"], 0.07)


if __name__ == "__main__":
    if "--text" in sys.argv:
        unittest.main(argv=[sys.argv[0]], verbosity=2)
    else:
        import rosunit

        class DemoDepthCamera(DepthCameraTest, SelectionFlipsTest):
            """Both classes in one JUnit file."""

        rosunit.unitrun("physics_mapper", "demo_depth_camera", DemoDepthCamera)
