#!/usr/bin/python3
"""Regression test of the evaluation: a few seeded runs of the report's pyramid
(Figs. 5-6) and sphere (Figs. 7-8) through the real batch solver, with the settings of
``scripts/evaluate.py --profile quick``.

Asserts behaviour, not time: on the pyramid, physics selection's mean total configuration
error is no worse than C_111's; on the sphere, the settled selection's mean error is below
C_1's. JUnit XML through rosunit (``--gtest_output=xml:PATH``).

Usage: evaluation_regression_test.py [--solver PATH] [--gtest_output=xml:PATH] [--text]
"""

import os
import sys
import unittest

import matplotlib

matplotlib.use("Agg")

from physics_mapper_demo.scene import load_scene  # noqa: E402
from physics_mapper_eval import pyramid_experiment, refinement_experiment, sphere_experiment  # noqa: E402
from physics_mapper_eval.problem import default_models  # noqa: E402
from physics_mapper_eval.settings import profile  # noqa: E402
from physics_mapper_eval.solver import Solver  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.realpath(__file__))))
from solver_test_main import main  # noqa: E402

class EvaluationRegressionTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.settings = profile("quick")
        cls.models = default_models()
        cls.solver = Solver()

    @classmethod
    def tearDownClass(cls):
        cls.solver.close()

    def test_pyramid_physics_no_worse_than_c111(self):
        result = pyramid_experiment.run(self.solver, self.models, self.settings["pyramid"])
        c111, physics = result["c1_total_ci"][0], result["physics_total_ci"][0]
        self.assertEqual(result["searches"], self.settings["pyramid"]["runs"] * self.settings["pyramid"]["iterations"])
        self.assertLessEqual(physics, c111, "pyramid: physics %.2f cm > C_111 %.2f cm" % (physics, c111))
        # The search did something: some valid configuration was found and chosen over C_111.
        self.assertGreater(result["valid_share"], 0.0)
        self.assertGreater(result["changed_share"], 0.0)

    def test_pyramid_refined_map_valid_and_better_than_selection(self):
        # The pyramid protocol with refinement on (the refinement experiment's generator).
        records = {}
        scene = load_scene("pyramid", self.models)
        rows = refinement_experiment.run_rows(
            self.solver, refinement_experiment.pyramid_problems(scene, self.models, self.settings["pyramid"], records),
            records)
        s = refinement_experiment.summarise(rows)
        self.assertEqual(s["searches"], self.settings["pyramid"]["runs"] * self.settings["pyramid"]["iterations"])
        self.assertGreaterEqual(s["refined_valid"], 0.9, "refined map valid in only %.0f%%" % (100 * s["refined_valid"]))
        self.assertLess(s["refined"][0], s["selection"][0],
                        "refined %.2f cm >= selection %.2f cm" % (s["refined"][0], s["selection"][0]))

    def test_scaling_refined_with_estimate_beats_the_filters_means(self):
        # The 10-cube scaling scenes (quick profile: 2 runs of each), each object sent with its
        # filter's mean and covariance: the refined map beats the filters' own weighted means in
        # every search's mean (without the estimate it did not: 5 of 1000 particles are sent).
        records = {}
        settings = dict(self.settings["scaling"], send_estimate=True)
        problems = (p for p in refinement_experiment.scaling_problems(self.models, settings, records)
                    if records[p["id"]]["n"] == 10 or records.pop(p["id"]) is None)
        rows = refinement_experiment.run_rows(self.solver, problems, records)
        s = refinement_experiment.summarise(rows)
        self.assertGreater(s["searches"], 0)
        self.assertEqual(s["refined_valid"], 1.0)
        self.assertGreater(s["difference_mean"][0], 0.0,
                           "refined %.2f cm >= means %.2f cm" % (s["refined"][0], s["mean"][0]))

    def test_settled_sphere_better_than_c1(self):
        result = sphere_experiment.run(self.solver, self.models, self.settings["sphere"])
        main = result["variants"][0]
        c1, settled = main["c1_ci"][0], main["settled_ci"][0]
        self.assertLess(settled, c1, "sphere: settled %.2f cm >= C_1 %.2f cm" % (settled, c1))
        # The settled poses are at the groove's minimum across it more often than C_1 is.
        self.assertLess(main["last_settled_lateral"], main["last_c1_lateral"])


if __name__ == "__main__":
    main("evaluation_regression", EvaluationRegressionTest)
