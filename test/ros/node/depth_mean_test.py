#!/usr/bin/python3
"""rostest: a depth request with mean proposals (docs/design.md, "One mapping entry point").

The node (propose_hypotheses: [mean]) and physics_mapper_solve get the same scene, camera and
depth image: the cube of depth_service_test.py at two places, both physically valid, and their
mean, a third valid place. Both map it through core::Mapper: the mean is proposed and scored
against the image, and they agree on the selection, the trace and the depth fits.
"""
import unittest

import rospy
import rostest

import depth_service_test as depth
from physics_mapper.msg import ConfigurationResult, SearchNode
from physics_mapper.srv import ValidateConfiguration
from physics_mapper_eval.problem import PHYSICS, default_models
from physics_mapper_eval.solver import Solver

# What test/ros/node/config/report_scenes.yaml and config/default.yaml give the node, for the solver.
SEARCH = {"probability_threshold": 0.0, "time_budget_sec": 20.0, "max_configurations": 10000,
          "selection": "best_fit", "strategy": "fast", "normalise_probabilities": False, "jitter_bound": False,
          "propose_hypotheses": ["mean"]}
STATIC_WORLD = {"ground_plane": True, "ground_height_m": 0.0,
                "objects": [{"id": "hole_block", "model": "square_hole_block", "pose": {"position": [1.0, 0.0, 0.0]}}]}


def solver_problem(shown):
    """The request of depth_service_test.request(shown) as the solver's JSON problem."""
    models = default_models()
    image = depth.analytic_depth(depth.PLACES[shown]).astype("<f4")
    hypotheses = [{"position": [x, y, 0.1], "orientation": [0.0, 0.0, 0.0, 1.0], "probability": p}
                  for (x, y), p in zip(depth.PLACES, (0.6, 0.4))]
    camera = {"fx": depth.F, "fy": depth.F, "cx": depth.CX, "cy": depth.CY, "width": depth.WIDTH,
              "height": depth.HEIGHT, "pose": {"position": [0.0, 0.0, 2.0], "orientation": [1.0, 0.0, 0.0, 0.0]}}
    return {"id": "depth_mean/%d" % shown,
            "object_models": {name: models[name] for name in ("cube_20cm", "square_hole_block")},
            "objects": [{"id": "cube_0", "model": "cube_20cm", "hypotheses": hypotheses}],
            "static_world": STATIC_WORLD, "physics": dict(PHYSICS), "search": dict(SEARCH), "trace": True,
            "depth": {"camera": camera, "image": [float(v) for v in image.ravel()]}}


class DepthMean(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('depth_mean_test')
        rospy.wait_for_service(depth.SERVICE, timeout=60.0)
        cls.proxy = rospy.ServiceProxy(depth.SERVICE, ValidateConfiguration)
        cls.solver = Solver()

    @classmethod
    def tearDownClass(cls):
        cls.solver.close()

    def call(self, req):
        # The static transform may arrive a little after the node starts.
        deadline = rospy.Time.now() + rospy.Duration(20.0)
        while True:
            result = self.proxy(req).result
            if result.status != ConfigurationResult.TRANSFORM_FAILED or rospy.Time.now() > deadline:
                return result
            rospy.sleep(0.2)

    def test_node_and_solver_agree(self):
        for shown in (0, 1):
            node = self.call(depth.request(shown))
            solved = self.solver.solve(solver_problem(shown))
            self.assertEqual(node.status, ConfigurationResult.SUCCESS, node.message)
            self.assertTrue(solved["ok"], solved)
            # The mean is proposed (index 2) and tested with the two places sent.
            self.assertEqual(solved["proposed_hypotheses"], [1])
            self.assertEqual(len(node.posteriors[0].probabilities), 3)
            self.assertEqual(len(node.trace), 3)
            self.assertEqual(len([n for n in node.trace if n.outcome == SearchNode.VALID]), 3)
            self.assertEqual(list(node.selected), [shown], node.message)
            self.assertEqual(list(node.selected), solved["selected"])
            self.assertEqual(len(solved["trace"]), len(node.trace))
            for n, s in zip(node.trace, solved["trace"]):
                self.assertEqual(list(n.ranks), s["ranks"])
                self.assertAlmostEqual(n.depth_fit, s["depth_fit"], places=6)
            self.assertAlmostEqual(node.depth_fit, solved["depth_fit"], places=6)
            self.assertGreater(node.depth_fit, 0.9)


if __name__ == '__main__':
    rostest.rosrun('physics_mapper', 'depth_mean', DepthMean)
