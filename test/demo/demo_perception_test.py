#!/usr/bin/python3
"""Unit tests of the ROS-free demo package physics_mapper_demo: noise model, particle
filter, simulated perception, errors, and the geometry of every shipped scene.

No ROS graph is needed. Run alone:   /usr/bin/python3 test/demo/demo_perception_test.py --text
Under catkin (run_tests) it writes JUnit XML through rosunit.
"""

import math
import os
import sys
import unittest

import numpy as np

from physics_mapper_demo import geometry  # noqa: E402
from physics_mapper_demo.configuration_code import configuration_code  # noqa: E402
from physics_mapper_demo.errors import configuration_error  # noqa: E402
from physics_mapper_demo.particle_filter import (DEFAULT_POSITION_SIGMA_M, DEFAULT_ROTATION_SIGMA_RAD,  # noqa: E402
                                                 NoiseModel, ParticleFilter)
from physics_mapper_demo.perception import PerceptionSettings, SimulatedPerception  # noqa: E402
from physics_mapper_demo.scene import (SCENE_NAMES, Scene, SceneError, load_object_models, load_scene,  # noqa: E402
                                       parse_pose)

IDENTITY = np.array([0.0, 0.0, 0.0, 1.0])
TRUE_POSITION = np.array([0.1, -0.2, 0.3])
TRUE_ORIENTATION = geometry.quaternion_from_rpy(0.1, -0.2, 0.7)


class GeometryTest(unittest.TestCase):
    def test_rotation_vector_round_trip(self):
        rng = np.random.default_rng(1)
        v = rng.normal(0.0, 1.0, (100, 3))
        v *= (np.minimum(np.linalg.norm(v, axis=1), 3.0) / np.linalg.norm(v, axis=1))[:, None]
        back = geometry.rotation_vector_from_quaternion(geometry.quaternion_from_rotation_vector(v))
        np.testing.assert_allclose(back, v, atol=1e-9)

    def test_rpy_matches_rotation_matrix_convention(self):
        # yaw of 90 degrees maps x onto y
        r = geometry.rotation_matrix(geometry.quaternion_from_rpy(0.0, 0.0, math.pi / 2))
        np.testing.assert_allclose(r.dot([1.0, 0.0, 0.0]), [0.0, 1.0, 0.0], atol=1e-12)
        # fixed-axis rpy: R = Rz(yaw) Ry(pitch) Rx(roll)
        q = geometry.quaternion_from_rpy(0.3, 0.2, 0.1)
        qx = geometry.quaternion_from_rotation_vector([0.3, 0.0, 0.0])
        qy = geometry.quaternion_from_rotation_vector([0.0, 0.2, 0.0])
        qz = geometry.quaternion_from_rotation_vector([0.0, 0.0, 0.1])
        expected = geometry.quaternion_multiply(qz, geometry.quaternion_multiply(qy, qx))
        self.assertAlmostEqual(geometry.rotation_angle(q, expected), 0.0, places=6)

    def test_half_extents_of_rotated_primitives(self):
        box = {"type": "box", "dimensions": [0.2, 0.1, 0.4]}
        yaw90 = geometry.quaternion_from_rpy(0.0, 0.0, math.pi / 2)
        np.testing.assert_allclose(geometry.primitive_half_extents(box, yaw90), [0.05, 0.1, 0.2], atol=1e-12)
        cylinder = {"type": "cylinder", "dimensions": [0.05, 0.2]}
        lying = geometry.quaternion_from_rpy(math.pi / 2, 0.0, 0.0)  # axis along -y
        np.testing.assert_allclose(geometry.primitive_half_extents(cylinder, lying), [0.05, 0.1, 0.05], atol=1e-12)
        sphere = {"type": "sphere", "dimensions": [0.05]}
        np.testing.assert_allclose(geometry.primitive_half_extents(sphere, TRUE_ORIENTATION), [0.05] * 3)

    def test_wireframes_outline_the_primitive(self):
        box = {"type": "box", "dimensions": [0.2, 0.2, 0.2]}
        segments = geometry.wireframe_segments(box, TRUE_POSITION, IDENTITY)
        self.assertEqual(len(segments), 12)
        for a, b in segments:
            self.assertAlmostEqual(float(np.linalg.norm(a - b)), 0.2)
            np.testing.assert_allclose(np.abs(a - TRUE_POSITION), [0.1] * 3, atol=1e-12)
        sphere = {"type": "sphere", "dimensions": [0.05]}
        for a, _ in geometry.wireframe_segments(sphere, TRUE_POSITION, TRUE_ORIENTATION):
            self.assertAlmostEqual(float(np.linalg.norm(a - TRUE_POSITION)), 0.05)


class NoiseModelTest(unittest.TestCase):
    def test_defaults_are_the_reports_three_centimetres_and_one_degree(self):
        self.assertEqual(DEFAULT_POSITION_SIGMA_M, 0.03)
        self.assertAlmostEqual(DEFAULT_ROTATION_SIGMA_RAD, math.radians(1.0))
        noise = NoiseModel()
        np.testing.assert_allclose(noise.position_sigma, [DEFAULT_POSITION_SIGMA_M] * 3)
        np.testing.assert_allclose(noise.rotation_sigma, [DEFAULT_ROTATION_SIGMA_RAD] * 3)
        settings = PerceptionSettings()
        np.testing.assert_allclose(settings.position_sigma_m, noise.position_sigma)
        np.testing.assert_allclose(settings.rotation_sigma_rad, noise.rotation_sigma)

    def test_samples_have_the_configured_mean_and_sigma_per_axis(self):
        noise = NoiseModel([0.01, 0.02, 0.03], [0.01, 0.05, 0.1])
        positions, orientations = noise.sample(TRUE_POSITION, TRUE_ORIENTATION, np.random.default_rng(7), 20000)
        np.testing.assert_allclose(positions.mean(axis=0), TRUE_POSITION, atol=0.001)
        np.testing.assert_allclose(positions.std(axis=0), [0.01, 0.02, 0.03], rtol=0.03)
        relative = geometry.quaternion_multiply(geometry.quaternion_conjugate(TRUE_ORIENTATION), orientations)
        rotation = geometry.rotation_vector_from_quaternion(relative)
        np.testing.assert_allclose(rotation.mean(axis=0), [0.0] * 3, atol=0.003)
        np.testing.assert_allclose(rotation.std(axis=0), [0.01, 0.05, 0.1], rtol=0.03)
        np.testing.assert_allclose(np.linalg.norm(orientations, axis=1), 1.0, atol=1e-12)

    def test_zero_sigma_is_exact(self):
        position, orientation = NoiseModel(0.0, 0.0).sample(TRUE_POSITION, TRUE_ORIENTATION, np.random.default_rng(0))
        np.testing.assert_allclose(position, TRUE_POSITION)
        self.assertAlmostEqual(geometry.rotation_angle(orientation, TRUE_ORIENTATION), 0.0, places=6)

    def test_likelihood_falls_with_distance(self):
        noise = NoiseModel(0.03, 0.05)
        positions = TRUE_POSITION + np.array([[0.0, 0.0, 0.0], [0.01, 0.0, 0.0], [0.0, 0.03, 0.0]])
        ll = noise.log_likelihood(positions, np.tile(TRUE_ORIENTATION, (3, 1)), TRUE_POSITION, TRUE_ORIENTATION)
        self.assertAlmostEqual(ll[0], 0.0)
        self.assertAlmostEqual(ll[1], -0.5 * (0.01 / 0.03) ** 2)
        self.assertAlmostEqual(ll[2], -0.5)
        turned = geometry.quaternion_multiply(TRUE_ORIENTATION, geometry.quaternion_from_rotation_vector([0.05, 0, 0]))
        self.assertAlmostEqual(float(noise.log_likelihood(TRUE_POSITION, turned, TRUE_POSITION, TRUE_ORIENTATION)),
                               -0.5, places=9)

    def test_rejects_bad_sigmas(self):
        with self.assertRaises(ValueError):
            NoiseModel([0.03, 0.03], 0.1)
        with self.assertRaises(ValueError):
            NoiseModel(-0.01, 0.1)
        with self.assertRaises(ValueError):
            NoiseModel(float("nan"), 0.1)


class ParticleFilterTest(unittest.TestCase):
    def run_filter(self, seed, updates, **kwargs):
        rng = np.random.default_rng(seed)
        noise = NoiseModel()
        pf = ParticleFilter(noise, rng, **kwargs)
        first = None
        for _ in range(updates):
            observation = noise.sample(TRUE_POSITION, TRUE_ORIENTATION, rng)
            first = observation if first is None else first
            pf.update(*observation)
        return pf, first

    def test_estimate_converges_towards_the_truth(self):
        # Over 10 seeds: the posterior mean after 30 observations is far better than one
        # observation (3 cm per axis, 4.8 cm expected distance) and within 1.5 cm.
        filter_errors, observation_errors = [], []
        for seed in range(10):
            pf, first = self.run_filter(seed, 30)
            filter_errors.append(np.linalg.norm(pf.mean()[0] - TRUE_POSITION))
            observation_errors.append(np.linalg.norm(first[0] - TRUE_POSITION))
        self.assertLess(np.mean(filter_errors), 0.015)
        self.assertLess(np.mean(filter_errors), 0.5 * np.mean(observation_errors))

    def test_best_particles_are_sorted_posterior_weights(self):
        pf, _ = self.run_filter(3, 5)
        positions, orientations, weights = pf.best(5)
        self.assertEqual(positions.shape, (5, 3))
        self.assertEqual(orientations.shape, (5, 4))
        self.assertTrue(np.all(np.diff(weights) <= 0.0))
        self.assertTrue(np.all(weights > 0.0))
        self.assertLessEqual(float(np.sum(weights)), 1.0 + 1e-12)
        self.assertAlmostEqual(float(np.sum(pf.weights)), 1.0)
        np.testing.assert_allclose(weights[0], np.max(pf.weights))
        np.testing.assert_allclose(np.linalg.norm(orientations, axis=1), 1.0, atol=1e-12)
        self.assertEqual(len(pf.best(5000)[2]), 1000)

    def test_resampling_happens_and_keeps_the_particle_count(self):
        pf, _ = self.run_filter(4, 10, num_particles=300)
        self.assertGreater(pf.resamples, 0)
        self.assertEqual(pf.positions.shape, (300, 3))
        self.assertGreater(pf.effective_sample_size(), 1.0)
        # Regularisation keeps the copies apart: no two particles coincide.
        self.assertEqual(len(np.unique(np.round(pf.positions, 12), axis=0)), 300)

    def test_same_seed_same_particles_other_seed_others(self):
        a, _ = self.run_filter(11, 4)
        b, _ = self.run_filter(11, 4)
        c, _ = self.run_filter(12, 4)
        # Equal up to rounding: numpy's SIMD loops may round the last bit differently with the
        # memory alignment of an array.
        np.testing.assert_allclose(a.positions, b.positions, rtol=0.0, atol=1e-12)
        np.testing.assert_allclose(a.log_weights, b.log_weights, rtol=0.0, atol=1e-9)
        self.assertFalse(np.allclose(a.positions, c.positions))

    def test_best_before_any_observation_is_an_error(self):
        pf = ParticleFilter(NoiseModel(), np.random.default_rng(0))
        with self.assertRaises(RuntimeError):
            pf.best(5)

    def test_rejects_bad_settings(self):
        for kwargs in ({"num_particles": 0}, {"resample_threshold": 1.5}, {"initial_spread": 0.0},
                       {"diffusion_position_m": -0.1}):
            with self.assertRaises(ValueError):
                ParticleFilter(NoiseModel(), np.random.default_rng(0), **kwargs)


class SimulatedPerceptionTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.models = load_object_models()
        cls.pyramid = load_scene("pyramid", cls.models)

    def test_one_estimate_per_object_with_m_hypotheses(self):
        perception = SimulatedPerception(self.pyramid, PerceptionSettings(num_hypotheses=4, num_particles=200))
        estimates = perception.step()
        self.assertEqual([e.object_id for e in estimates], self.pyramid.object_ids)
        self.assertEqual([e.model for e in estimates], ["cube_20cm"] * 3)
        for e in estimates:
            self.assertEqual(len(e.probabilities), 4)
            self.assertEqual(e.positions.shape, (4, 3))
            self.assertTrue(np.all(np.diff(e.probabilities) <= 0.0))

    def test_normalised_hypotheses_sum_to_one(self):
        perception = SimulatedPerception(self.pyramid, PerceptionSettings(normalise_hypotheses=True, num_particles=100))
        for e in perception.step():
            self.assertAlmostEqual(float(np.sum(e.probabilities)), 1.0)

    def test_seeded_and_each_object_has_its_own_stream(self):
        settings = dict(seed=5, num_particles=100)
        a = SimulatedPerception(self.pyramid, PerceptionSettings(**settings))
        b = SimulatedPerception(self.pyramid, PerceptionSettings(**settings))
        first_two = Scene("two", "", self.pyramid.objects[:2], {}, {})
        c = SimulatedPerception(first_two, PerceptionSettings(**settings))
        for _ in range(3):
            ea, eb, ec = a.step(), b.step(), c.step()
        for x, y in zip(ea, eb):
            np.testing.assert_allclose(x.positions, y.positions, rtol=0.0, atol=1e-12)
        for x, y in zip(ea[:2], ec):
            np.testing.assert_allclose(x.positions, y.positions, rtol=0.0, atol=1e-12)
        other = SimulatedPerception(self.pyramid, PerceptionSettings(seed=6, num_particles=100)).step()
        self.assertFalse(np.allclose(other[0].positions, ea[0].positions))

    def test_settings_name_the_bad_field(self):
        with self.assertRaisesRegex(ValueError, "num_hypotheses"):
            PerceptionSettings(num_particles=10, num_hypotheses=11).validate()
        with self.assertRaisesRegex(ValueError, "seed"):
            PerceptionSettings(seed=-1).validate()
        with self.assertRaisesRegex(ValueError, "no_such_setting"):
            PerceptionSettings().update({"no_such_setting": 1})


class ErrorsTest(unittest.TestCase):
    def test_total_is_the_sum_of_centre_distances(self):
        truth = np.array([[0.0, 0.0, 0.1], [0.0, 0.0, 0.3]])
        poses = truth + np.array([[0.03, 0.04, 0.0], [0.0, 0.0, -0.01]])
        q_truth = np.tile(IDENTITY, (2, 1))
        q = np.array([IDENTITY, geometry.quaternion_from_rpy(0.0, 0.0, 0.2)])
        error = configuration_error(poses, q, truth, q_truth)
        np.testing.assert_allclose(error.position_errors, [0.05, 0.01])
        self.assertAlmostEqual(error.total, 0.06)
        self.assertAlmostEqual(error.mean, 0.03)
        np.testing.assert_allclose(error.rotation_errors, [0.0, 0.2], atol=1e-7)
        with self.assertRaises(ValueError):
            configuration_error(poses[:1], q[:1], truth, q_truth)


def bounds(models, model_name, position, orientation):
    return geometry.model_bounds(models[model_name]["primitives"], position, orientation)


class SceneTest(unittest.TestCase):
    """The shipped scenes load, and their resting contacts are exact (ODE thresholds are 5 mm
    penetration and 2 cm jitter: the truth must sit well inside both)."""

    TOLERANCE = 1e-6

    @classmethod
    def setUpClass(cls):
        cls.models = load_object_models()
        cls.scenes = {name: load_scene(name, cls.models) for name in SCENE_NAMES}

    def supports(self, scene):
        """(lower, upper) bounds of everything that can carry an object: dynamic objects and
        static primitives (generated static compounds are checked per scene)."""
        boxes = {}
        for obj in scene.objects:
            boxes[obj.object_id] = bounds(self.models, obj.model, obj.position, obj.orientation)
        for entry in scene.static_world:
            if "primitives" in entry:
                position, orientation = parse_pose(entry["pose"], entry["id"])
                boxes[entry["id"]] = geometry.model_bounds(entry["primitives"], position, orientation)
        return boxes

    def test_every_scene_loads_with_consistent_topics(self):
        self.assertEqual(sorted(self.scenes), sorted(["stack", "pyramid", "peg_in_hole", "sphere_groove", "table"]))
        for name, scene in self.scenes.items():
            self.assertTrue(scene.description, name)
            self.assertEqual(sorted(scene.object_topics), sorted(o.topic for o in scene.objects), name)
            for topic in scene.object_topics:
                self.assertTrue(topic.startswith("/perception/"), topic)
        self.assertEqual(len(self.scenes["table"].objects), 10)

    def test_no_two_bodies_overlap(self):
        for name, scene in self.scenes.items():
            boxes = self.supports(scene)
            ids = sorted(boxes)
            for i, a in enumerate(ids):
                for b in ids[i + 1:]:
                    overlap = np.minimum(boxes[a][1], boxes[b][1]) - np.maximum(boxes[a][0], boxes[b][0])
                    self.assertFalse(np.all(overlap > self.TOLERANCE), "%s: %s and %s overlap" % (name, a, b))

    def test_objects_on_flat_supports_rest_exactly(self):
        # Every object except the groove's sphere rests on the ground or on the top face of a
        # support under its centre of mass.
        for name, scene in self.scenes.items():
            boxes = self.supports(scene)
            for obj in scene.objects:
                if name == "sphere_groove":
                    continue
                lower = boxes[obj.object_id][0]
                if abs(lower[2]) < self.TOLERANCE:
                    continue
                upper = boxes[obj.object_id][1]
                # Supports whose top face is at the object's bottom face, under its footprint.
                carriers = [boxes[k] for k, (lo, up) in boxes.items()
                            if k != obj.object_id and abs(up[2] - lower[2]) < self.TOLERANCE
                            and np.all(np.minimum(up[:2], upper[:2]) > np.maximum(lo[:2], lower[:2]))]
                self.assertTrue(carriers, "%s: %s (bottom z = %.6f) rests on nothing" % (name, obj.object_id, lower[2]))
                # Its centre of mass is over them (the pyramid's top cube spans two carriers).
                lo = np.min([c[0] for c in carriers], axis=0)
                up = np.max([c[1] for c in carriers], axis=0)
                self.assertTrue(np.all(lo[:2] < obj.position[:2]) and np.all(obj.position[:2] < up[:2]),
                                "%s: %s is not over its supports" % (name, obj.object_id))

    def test_stack(self):
        z = [o.position[2] for o in self.scenes["stack"].objects]
        np.testing.assert_allclose(z, [0.1, 0.3, 0.5])

    def test_pyramid_has_a_one_to_two_millimetre_gap_and_a_centred_top(self):
        left, right, top = self.scenes["pyramid"].objects
        gap = (right.position[0] - 0.1) - (left.position[0] + 0.1)
        self.assertTrue(0.001 - 1e-9 <= gap <= 0.002 + 1e-9, gap)
        self.assertAlmostEqual(top.position[0], 0.5 * (left.position[0] + right.position[0]))
        self.assertAlmostEqual(top.position[2], 0.3)

    def test_peg_stands_in_the_hole_clear_of_the_walls(self):
        scene = self.scenes["peg_in_hole"]
        block = scene.static_world[0]
        hole = self.models[block["model"]]
        self.assertEqual(hole["generator"], "square_hole_block")
        block_position, _ = parse_pose(block["pose"], "hole_block")
        lower, upper = bounds(self.models, "peg", scene.objects[0].position, scene.objects[0].orientation)
        self.assertAlmostEqual(lower[2], 0.0)
        self.assertGreater(upper[2], block_position[2] + hole["height"])  # sticks out
        half_hole = 0.5 * hole["hole_size"]
        for axis in (0, 1):
            self.assertLess(upper[axis] - block_position[axis], half_hole)
            self.assertGreater(lower[axis] - block_position[axis], -half_hole)

    def test_sphere_touches_both_faces_of_the_groove(self):
        scene = self.scenes["sphere_groove"]
        groove = self.models[scene.static_world[0]["model"]]
        self.assertEqual(groove["generator"], "v_groove")
        groove_position, _ = parse_pose(scene.static_world[0]["pose"], "groove")
        radius = self.models[scene.objects[0].model]["primitives"][0]["dimensions"][0]
        sphere = scene.objects[0].position
        self.assertAlmostEqual(sphere[2] - groove_position[2], radius / math.cos(groove["slope_rad"]), places=5)
        self.assertAlmostEqual(sphere[1], groove_position[1])
        # The groove's lowest edges touch the ground.
        self.assertAlmostEqual(groove_position[2], groove["thickness"] * math.cos(groove["slope_rad"]), places=5)

    def test_bad_scenes_are_rejected_with_the_field(self):
        import tempfile
        cases = [
            ("object_topics: [/perception/a]\nground_truth: {objects: [{id: a, model: nope, topic: /perception/a, "
             "pose: {position: [0, 0, 0.1]}}]}\n", "unknown model"),
            ("object_topics: [/perception/b]\nground_truth: {objects: [{id: a, model: cube_20cm, topic: "
             "/perception/a, pose: {position: [0, 0, 0.1]}}]}\n", "object_topics"),
            ("object_topics: [/perception/a]\nground_truth: {objects: [{id: a, model: cube_20cm, topic: "
             "/perception/a, pose: {position: [0, 0]}}]}\n", "position"),
            ("static_world: []\n", "ground_truth"),
        ]
        for text, expected in cases:
            with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
                f.write(text)
            try:
                with self.assertRaisesRegex(SceneError, expected):
                    load_scene(f.name, self.models)
            finally:
                os.unlink(f.name)


class ConfigurationCodeTest(unittest.TestCase):
    """The Python twin of core::ConfigurationCode, on the examples of configuration_code_test.cpp."""

    def test_same_codes_as_the_core(self):
        self.assertEqual(configuration_code([0, 0, 0]), "C_111")
        self.assertEqual(configuration_code([0, 3, 3]), "C_144")
        self.assertEqual(configuration_code([8]), "C_9")
        self.assertEqual(configuration_code([0, 9, 1]), "C_1.10.2")
        self.assertEqual(configuration_code([]), "C_")


class FeedbackTest(unittest.TestCase):
    """physics_mapper_demo.feedback: the physics posterior reweights the particles nearest each
    hypothesis by posterior / prior, and a fraction is re-seeded around valid refined poses."""

    def filter_with_two_modes(self):
        pf = ParticleFilter(NoiseModel(0.01, 0.01), np.random.default_rng(3), num_particles=200)
        pf.update(np.zeros(3), IDENTITY)
        pf.positions[:100] = [0.0, 0.0, 0.0]
        pf.positions[100:] = [0.1, 0.0, 0.0]
        pf.log_weights = np.zeros(200)
        return pf

    def test_posterior_reweights_nearest_particles(self):
        from physics_mapper_demo.feedback import reweight
        pf = self.filter_with_two_modes()
        # Equal priors; the physics says hypothesis 1 (at x = 0.1) is the valid one.
        self.assertTrue(reweight(pf, [[0.0, 0.0, 0.0], [0.1, 0.0, 0.0]], [0.5, 0.5], [0.0, 1.0], 0.1))
        w = pf.weights
        self.assertAlmostEqual(np.sum(w[100:]) / np.sum(w[:100]), 10.0, places=9)  # the floor, 0.1
        # No posterior (no valid configuration tested): nothing changes.
        before = pf.log_weights.copy()
        self.assertFalse(reweight(pf, [[0.0, 0.0, 0.0], [0.1, 0.0, 0.0]], [0.5, 0.5], [], 0.1))
        np.testing.assert_array_equal(pf.log_weights, before)

    def test_reseed_moves_the_lowest_weights_to_the_refined_pose(self):
        from physics_mapper_demo.feedback import FeedbackLoop, FeedbackSettings
        pf = self.filter_with_two_modes()
        pf.log_weights[:100] = -5.0  # the mode at x = 0 is the unlikely one
        perception = type("P", (), {})()
        perception.scene = type("S", (), {"objects": [type("O", (), {"object_id": "a"})()]})()
        perception.filters = [pf]
        loop = FeedbackLoop(perception, FeedbackSettings(reseed_fraction=0.25), seed=1)
        estimate = type("E", (), {"object_id": "a", "positions": [[0.0, 0.0, 0.0], [0.1, 0.0, 0.0]],
                                  "probabilities": [0.5, 0.5]})()
        loop.remember(7, [estimate])
        self.assertIsNone(loop.on_result(8, ["a"], [[]], [], False))  # another stamp: nothing
        done = loop.on_result(7, ["a"], [[0.5, 0.5]], [([0.05, 0.2, 0.0], [0.0, 0.0, 0.0, 1.0])], True)
        self.assertEqual(done["reseeded"], 50)
        near = np.linalg.norm(pf.positions - [0.05, 0.2, 0.0], axis=1) < 0.03
        self.assertEqual(int(np.sum(near)), 50)
        self.assertTrue(np.all(near[:50]))  # the lowest-weight ones were replaced
        self.assertTrue(np.all(np.isfinite(pf.log_weights)))


if __name__ == "__main__":
    if "--text" in sys.argv:
        unittest.main(argv=[sys.argv[0]], verbosity=2)
    else:
        import rosunit
        rosunit.unitrun("physics_mapper", "demo_perception", "demo_perception_test")
