#!/usr/bin/python3
"""The batch solver's depth term (physics_mapper_solve with a problem's "depth"), which the
evaluation's depth section (scripts/evaluate.py --only depth) relies on.

A 20 cm cube may rest at either of two places, both physically valid; an image of one of them,
rendered by the demo's own camera model (physics_mapper_demo.depth_camera, not the core's
renderer), must make best_fit pick it; without the image the solver reports no fit; a bad image
is refused naming the field. JUnit XML through rosunit (``--gtest_output=xml:PATH``).

Usage: depth_evaluation_test.py [--solver PATH] [--gtest_output=xml:PATH] [--text]
"""

import os
import sys
import unittest

import numpy as np

from physics_mapper_demo.depth_camera import DepthCameraSettings, SimulatedDepthCamera
from physics_mapper_demo.scene import Scene, SceneObject
from physics_mapper_eval.depth_experiment import depth_json
from physics_mapper_eval.problem import default_models, scene_problem
from physics_mapper_eval.solver import Solver, SolverError

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.realpath(__file__))))
from solver_test_main import main  # noqa: E402

PLACES = [(-0.3, 0.0, 0.1), (0.3, 0.1, 0.1)]


def cube_scene(position):
    return Scene("two_places", "", [SceneObject("cube", "cube_20cm", "/cube", position, [0.0, 0.0, 0.0, 1.0])],
                 {"static_world": []}, {})


class DepthEvaluationTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.models = default_models()
        cls.solver = Solver()

    @classmethod
    def tearDownClass(cls):
        cls.solver.close()

    def problem(self, shown, seed=0):
        truth = cube_scene(PLACES[shown])
        camera = SimulatedDepthCamera(truth, self.models, DepthCameraSettings(
            seed=seed, position=[0.0, -1.2, 1.2], target=[0.0, 0.0, 0.1]))
        hypotheses = [(np.array(PLACES), np.array([[0.0, 0.0, 0.0, 1.0]] * 2), np.array([0.6, 0.4]))]
        problem = scene_problem("two_places/%d" % shown, truth, self.models, hypotheses,
                                {"selection": "best_fit", "refine": False})
        problem["depth"] = depth_json(camera, camera.capture())
        return problem

    def test_best_fit_picks_the_place_the_image_shows(self):
        for seed in range(3):
            for shown in (0, 1):
                result = self.solver.solve(self.problem(shown, seed))
                self.assertTrue(result["valid"])
                self.assertEqual(result["selected"], [shown], "seed %d" % seed)
                self.assertGreater(result["depth_fit"], 0.7)  # noise ~ 3 mm at 1.5 m against tau = 2 cm

    def test_without_an_image_no_fit(self):
        problem = self.problem(1)
        del problem["depth"]
        result = self.solver.solve(problem)
        self.assertEqual(result["depth_fit"], -1.0)
        self.assertEqual(result["selected"], [0], "best_fit without an image is min_jitter: the first of equals")

    def test_a_bad_image_names_the_field(self):
        problem = self.problem(0)
        problem["depth"]["image"] = problem["depth"]["image"][:-1]
        with self.assertRaisesRegex(SolverError, r"depth\.image: must be a list of width \* height"):
            self.solver.solve(problem)
        problem = self.problem(0)
        problem["depth"]["camera"]["fx"] = 0.0
        with self.assertRaisesRegex(SolverError, r"depth\.camera: fx is 0"):
            self.solver.solve(problem)
        # The solver goes on.
        self.assertEqual(self.solver.solve(self.problem(1))["selected"], [1])


if __name__ == "__main__":
    main("depth_evaluation", DepthEvaluationTest)
