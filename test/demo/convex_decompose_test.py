#!/usr/bin/python3
"""scripts/convex_decompose.py writes only parts the node accepts (numpy and SciPy only: neither
CoACD nor trimesh nor the network is needed).

On generated meshes: the node's limits are read from its input_check.h; a closed cylinder (a can)
and a box are one convex part, an L-shaped bracket is not; a part thinner than the node's
kMinSize is merged into its neighbour or dropped, and said so; a part with too many hull
vertices is reduced to the limit; the OBJ written parses back into parts whose hulls pass the
node's checks (the width the node computes, at least kMinSize; at most the vertex limit).
Run alone: /usr/bin/python3 test/demo/convex_decompose_test.py --text
"""

import argparse
import importlib.util
import math
import os
import shutil
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.realpath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "scripts", "convex_decompose.py")
spec = importlib.util.spec_from_file_location("convex_decompose", SCRIPT)
cd = importlib.util.module_from_spec(spec)
spec.loader.exec_module(cd)


def box_points(size, centre=(0.0, 0.0, 0.0)):
    corners = np.array([[x, y, z] for x in (-0.5, 0.5) for y in (-0.5, 0.5) for z in (-0.5, 0.5)])
    return corners * np.asarray(size) + np.asarray(centre)


def closed_mesh(points):
    """The hull's surface of `points` as (vertices, outward triangles): a closed convex mesh."""
    return cd.outward_triangles(cd.hull_of(points))


def cylinder(radius, height, segments):
    angles = 2.0 * math.pi * np.arange(segments) / segments
    ring = np.stack([radius * np.cos(angles), radius * np.sin(angles)], axis=1)
    return np.vstack([np.hstack([ring, np.full((segments, 1), z)]) for z in (-height / 2, height / 2)])


def oriented(vertices, triangles, normals):
    """`triangles` turned so that each faces along its expected outward `normals` entry."""
    out = []
    for t, n in zip(triangles, normals):
        a, b, c = (vertices[i] for i in t)
        out.append(list(t) if np.dot(np.cross(b - a, c - a), n) > 0 else [t[0], t[2], t[1]])
    return np.asarray(out)


def can_with_recessed_lid(radius, height, recess, segments):
    """Closed, slightly non-convex: a can whose lid is `recess` deep inside a 2 mm rim."""
    angles = 2.0 * math.pi * np.arange(segments) / segments
    inner = radius - 0.002

    def ring(r, z):
        return np.stack([r * np.cos(angles), r * np.sin(angles), np.full(segments, z)], axis=1)

    top, lid = height / 2, height / 2 - recess
    vertices = np.vstack([ring(radius, -top), ring(radius, top), ring(inner, top), ring(inner, lid),
                          [[0.0, 0.0, -top], [0.0, 0.0, lid]]])
    bottom, rim, wall, recess_ring = 0, segments, 2 * segments, 3 * segments
    bottom_centre, lid_centre = 4 * segments, 4 * segments + 1
    triangles, normals = [], []
    for k in range(segments):
        j = (k + 1) % segments
        radial = np.array([math.cos(angles[k]), math.sin(angles[k]), 0.0])
        for lower, upper, normal in ((bottom, rim, radial), (rim, wall, [0, 0, 1]), (recess_ring, wall, -radial)):
            triangles += [[lower + k, lower + j, upper + j], [lower + k, upper + j, upper + k]]
            normals += [normal, normal]
        triangles += [[bottom + k, bottom + j, bottom_centre], [recess_ring + k, recess_ring + j, lid_centre]]
        normals += [[0, 0, -1], [0, 0, 1]]
    return vertices, oriented(vertices, triangles, normals)


def l_bracket():
    """Closed, non-convex: two 10 x 2 x 2 cm bars meeting at a right angle (an L), 12 faces a side."""
    v = []
    outline = [(0, 0), (0.10, 0), (0.10, 0.02), (0.02, 0.02), (0.02, 0.10), (0, 0.10)]
    for z in (0.0, 0.02):
        v += [(x, y, z) for x, y in outline]
    faces = []
    bottom = [[0, 2, 1], [0, 3, 2], [0, 5, 3], [3, 5, 4]]
    faces += bottom
    faces += [[a + 6, c + 6, b + 6] for a, b, c in bottom]
    for k in range(6):
        j = (k + 1) % 6
        faces += [[k, j, j + 6], [k, j + 6, k + 6]]
    return np.array(v, dtype=float), np.array(faces)


def read_obj_parts(path):
    """Vertex arrays of the `o` objects of an OBJ written by the script."""
    parts, current = [], None
    with open(path) as f:
        for line in f:
            if line.startswith("o "):
                current = []
                parts.append(current)
            elif line.startswith("v "):
                current.append([float(x) for x in line.split()[1:4]])
    return [np.asarray(p) for p in parts]


class ConvexDecomposeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.limits = cd.read_limits()
        cls.tmp = tempfile.mkdtemp(prefix="convex_decompose_")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def args(self, **overrides):
        values = dict(mode="auto", convex_tolerance=cd.DEFAULT_CONVEX_TOLERANCE, threshold=0.05, max_parts=32,
                      max_part_vertices=64, scale=1.0, output=os.path.join(self.tmp, "out.obj"))
        values.update(overrides)
        return argparse.Namespace(**values)

    def assert_accepted_by_node(self, path, max_vertices, scale=1.0):
        """Every part's hull as the node computes it: thick enough, few enough vertices."""
        parts = read_obj_parts(path)
        self.assertGreater(len(parts), 0)
        self.assertLessEqual(len(parts), self.limits["kMaxPrimitivesPerObject"])
        for k, points in enumerate(parts):
            hull = cd.hull_of(scale * points)
            self.assertIsNotNone(hull, "part %d is flat" % k)
            self.assertGreaterEqual(cd.hull_width(hull), self.limits["kMinSize"], "part %d" % k)
            self.assertLessEqual(len(hull.vertices), min(max_vertices, self.limits["kMaxHullVertices"]))
        return parts

    def test_limits_come_from_the_node_header(self):
        self.assertEqual(set(self.limits), set(cd.LIMIT_NAMES))
        self.assertTrue(all(v > 0 for v in self.limits.values()))
        # Another header, other limits: a 1 mm thick part passes the node's 0.1 mm but not 2 mm.
        header = os.path.join(self.tmp, "input_check.h")
        with open(header, "w") as f:
            f.write("  static constexpr double kMinSize = 2e-3;   ///< m\n"
                    "  static constexpr double kMaxSize = 100.0;\n  static constexpr int kMaxObjects = 1000;\n"
                    "  static constexpr int kMaxPrimitivesPerObject = 8;\n  static constexpr int kMaxHullVertices = 16;\n"
                    "  static constexpr int kMaxMeshVertices = 1000;\n")
        strict = cd.read_limits(header)
        self.assertEqual((strict["kMinSize"], strict["kMaxHullVertices"]), (2e-3, 16))
        plate = box_points([0.1, 0.1, 1e-3])
        self.assertEqual(len(cd.accepted_parts([plate], self.limits, 64)[0]), 1)
        self.assertEqual(len(cd.accepted_parts([plate], strict, 16)[0]), 0)

    def test_missing_header_is_a_clear_error(self):
        with self.assertRaises(SystemExit) as raised:
            cd.read_limits(os.path.join(self.tmp, "no_such_header.h"))
        self.assertIn("--limits-header", str(raised.exception))

    def test_can_and_box_are_one_part(self):
        # A can whose lid is 3 mm deep in its rim: 2.7 % of its volume is outside it but in its hull.
        can = can_with_recessed_lid(0.033, 0.10, 0.003, 200)
        exact = math.pi * 0.033 ** 2 * 0.10 - math.pi * 0.031 ** 2 * 0.003
        self.assertEqual(cd.open_edges(can[1])[0], 0)
        self.assertAlmostEqual(cd.mesh_volume(*can) / exact, 1.0, delta=0.002)
        for name, (vertices, faces) in (("can", can), ("box", closed_mesh(box_points([0.16, 0.06, 0.21])))):
            single, reason = cd.choose_single_hull(vertices, faces, cd.DEFAULT_CONVEX_TOLERANCE)
            self.assertTrue(single, "%s: %s" % (name, reason))
            self.assertEqual(cd.convert(vertices, faces, self.args(), self.limits, name), 1)
            parts = self.assert_accepted_by_node(self.args().output, 64)
            self.assertEqual(len(parts), 1)
        self.assertFalse(cd.choose_single_hull(*can, 0.02)[0], "2.7 % is more than a 2 % tolerance")

    def test_can_reduced_to_the_vertex_limit_keeps_its_volume(self):
        vertices, faces = closed_mesh(cylinder(0.033, 0.10, 200))
        self.assertEqual(cd.convert(vertices, faces, self.args(max_part_vertices=64), self.limits, "can"), 1)
        (points,) = self.assert_accepted_by_node(self.args().output, 64)
        self.assertEqual(len(points), 64)
        exact = math.pi * 0.033 ** 2 * 0.10
        self.assertGreater(cd.hull_of(points).volume, 0.95 * exact)

    def test_non_convex_bracket_is_decomposed(self):
        vertices, faces = l_bracket()
        self.assertEqual(cd.open_edges(faces)[0], 0)
        self.assertAlmostEqual(cd.mesh_volume(vertices, faces), 2 * 0.10 * 0.02 * 0.02 - 0.02 ** 3, places=12)
        single, reason = cd.choose_single_hull(vertices, faces, cd.DEFAULT_CONVEX_TOLERANCE)
        self.assertFalse(single, reason)
        self.assertIn("more than the tolerance", reason)

    def test_open_mesh_is_not_taken_as_convex(self):
        vertices, faces = closed_mesh(box_points([0.1, 0.1, 0.1]))
        single, reason = cd.choose_single_hull(vertices, faces[1:], cd.DEFAULT_CONVEX_TOLERANCE)
        self.assertFalse(single)
        self.assertIn("not closed", reason)

    def test_a_scan_with_a_small_hole_is_still_measured(self):
        vertices, faces = can_with_recessed_lid(0.033, 0.10, 0.003, 200)
        self.assertEqual(cd.open_edges(faces[1:])[0], 3)
        single, reason = cd.choose_single_hull(vertices, faces[1:], cd.DEFAULT_CONVEX_TOLERANCE)
        self.assertTrue(single, reason)

    def test_thin_part_beside_another_is_merged(self):
        block = box_points([0.05, 0.05, 0.05])
        # 0.095 mm thick, on the block's top face: the node refuses it alone.
        sliver = box_points([0.05, 0.05, 0.95e-4], centre=(0.0, 0.0, 0.025 + 0.475e-4))
        self.assertLess(cd.hull_width(cd.hull_of(sliver)), self.limits["kMinSize"])
        hulls, notes = cd.accepted_parts([block, sliver], self.limits, 64)
        self.assertEqual(len(hulls), 1)
        self.assertEqual(len(notes), 1)
        self.assertIn("part 1", notes[0])
        self.assertIn("merged", notes[0])
        self.assertGreaterEqual(cd.hull_width(hulls[0]), self.limits["kMinSize"])

    def test_thin_part_far_away_is_dropped(self):
        block = box_points([0.05, 0.05, 0.05])
        sliver = box_points([0.05, 0.05, 0.5e-4], centre=(0.5, 0.0, 0.0))
        hulls, notes = cd.accepted_parts([block, sliver], self.limits, 64)
        self.assertEqual(len(hulls), 1)
        self.assertIn("dropped", notes[0])
        cd.write_obj(os.path.join(self.tmp, "dropped.obj"), hulls, 1.0, "test")
        self.assert_accepted_by_node(os.path.join(self.tmp, "dropped.obj"), 64)

    def test_limits_apply_at_the_model_scale(self):
        # 0.2 mm thick in the file, 0.02 mm at the model's scale 0.1: refused by the node.
        plate = box_points([10.0, 10.0, 2e-4])
        block = box_points([1.0, 1.0, 1.0], centre=(20.0, 0.0, 0.0))
        self.assertEqual(len(cd.accepted_parts([block, plate], self.limits, 64, scale=1.0)[0]), 2)
        hulls, notes = cd.accepted_parts([block, plate], self.limits, 64, scale=0.1)
        self.assertEqual(len(hulls), 1)
        self.assertIn("dropped", notes[0])
        path = os.path.join(self.tmp, "scaled.obj")
        cd.write_obj(path, hulls, 0.1, "test")
        parts = self.assert_accepted_by_node(path, 64, scale=0.1)
        self.assertAlmostEqual(float(np.max(parts[0][:, 0])), 20.5, places=6, msg="written in the file's units")

    def test_written_triangles_face_outwards(self):
        hull = cd.hull_of(cylinder(0.05, 0.1, 12))
        vertices, triangles = cd.outward_triangles(hull)
        centre = vertices.mean(axis=0)
        for a, b, c in vertices[triangles]:
            self.assertGreater(np.dot(np.cross(b - a, c - a), (a + b + c) / 3.0 - centre), 0.0)


if __name__ == "__main__":
    if "--text" in sys.argv:
        unittest.main(argv=[sys.argv[0]], verbosity=2)
    else:
        import rosunit
        rosunit.unitrun("physics_mapper", "convex_decompose", ConvexDecomposeTest)
