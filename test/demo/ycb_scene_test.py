#!/usr/bin/python3
"""The shipped ycb scene gives a valid physics map in most perception cycles.

The demo's own pipeline without ROS: the scene file's ground truth and perception settings
(physics_mapper_demo.SimulatedPerception, seed 0), the node's physics and search settings
(config/default.yaml's defaults with the scene file's overrides) and the core's search in the
batch solver (physics_mapper_solve). With the 1 cm perception noise the scene first had, 1 of
20 cycles had a valid configuration (docs/demo.md, "The ycb scene"), and with selection
min_jitter and a 1 s budget most searches were stopped by the budget. Also: every shipped scene
with several object topics searches once per perception cycle (sync: stamp), since with
sync: latest each object's message stops the running search and restarts it on a mix of two
cycles. JUnit XML through rosunit (``--gtest_output=xml:PATH``).

Usage: ycb_scene_test.py [--solver PATH] [--gtest_output=xml:PATH] [--text]
"""

import glob
import os
import sys
import unittest

from physics_mapper_demo.perception import PerceptionSettings, SimulatedPerception
from physics_mapper_demo.scene import load_object_models, load_scene
from physics_mapper_eval.problem import estimates_hypotheses, scene_problem
from physics_mapper_eval.solver import Solver

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.realpath(__file__))))
from solver_test_main import main  # noqa: E402

PACKAGE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.realpath(__file__))))
SCENES = os.path.join(PACKAGE, "config", "scenes")
CYCLES = 10
#: The node's settings a scene file may override that the solver takes as they are.
PHYSICS_KEYS = ("penetration_threshold_m", "jitter_threshold", "settle_time_sec", "time_step_sec")
SEARCH_KEYS = ("probability_threshold", "max_configurations", "selection", "strategy", "jitter_bound", "refine",
               "refine_target", "refine_max_iterations")


def node_settings(keys, scene, defaults):
    """The node's value of each key: the scene file's overlay, else config/default.yaml."""
    return {k: scene.node_parameters.get(k, defaults[k]) for k in keys if k in scene.node_parameters or k in defaults}


class YcbSceneTest(unittest.TestCase):
    def test_most_cycles_have_a_valid_map(self):
        import yaml

        with open(os.path.join(PACKAGE, "config", "default.yaml")) as f:
            defaults = yaml.safe_load(f)
        models = load_object_models(os.path.join(PACKAGE, "config", "default.yaml"))
        scene = load_scene(os.path.join(SCENES, "ycb.yaml"), models)
        models.update(scene.node_parameters["object_models"])
        # The solver reads files: the scene's package:// meshes from this source tree.
        for model in models.values():
            for primitive in model.get("primitives", []):
                if primitive.get("type") == "mesh":
                    primitive["resource"] = primitive["resource"].replace("package://physics_mapper",
                                                                          "file://" + PACKAGE)
        settings = PerceptionSettings().update(scene.perception_overrides)
        perception = SimulatedPerception(scene, settings)
        physics = node_settings(PHYSICS_KEYS, scene, defaults)
        search = node_settings(SEARCH_KEYS, scene, defaults)
        # Twice the node's wall-clock budgets (the scene's), for a loaded machine.
        budget = scene.node_parameters.get("time_budget_sec", defaults["time_budget_sec"])
        search.update({"time_budget_sec": 2.0 * budget,
                       "refine_time_limit_sec": 2.0 * defaults["refine_time_limit_sec"]})
        problems = [scene_problem("ycb/%d" % c, scene, models, estimates_hypotheses(perception.step()), search,
                                  physics) for c in range(CYCLES)]
        with Solver() as solver:
            results = [r for _, r in solver.solve_many(problems)]
        valid = sum(bool(r["valid"]) for r in results)
        shown_valid = sum(bool(r["valid"] or r["refined_valid"]) for r in results)
        finished = sum(not r["timed_out"] for r in results)
        summary = "%d of %d cycles valid, %d with a valid selection or refined map, %d not stopped by the budget" % (
            valid, CYCLES, shown_valid, finished)
        self.assertGreater(valid, CYCLES // 2, summary)
        self.assertGreaterEqual(shown_valid, CYCLES - 1, summary)
        # The scene's settings let its searches end before the budget: at the first valid
        # configuration (selection max_probability), or with every one tested colliding.
        self.assertGreaterEqual(finished, CYCLES - 2, summary)

    def test_multi_object_scenes_search_once_per_perception_cycle(self):
        import yaml

        files = sorted(glob.glob(os.path.join(SCENES, "*.yaml")))
        self.assertIn(os.path.join(SCENES, "ycb.yaml"), files)
        for path in files:
            with open(path) as f:
                parameters = yaml.safe_load(f)
            if len(parameters.get("object_topics", [])) > 1:
                self.assertEqual(parameters.get("sync"), "stamp", "%s: sync" % os.path.basename(path))


if __name__ == "__main__":
    main("ycb_scene", YcbSceneTest)
