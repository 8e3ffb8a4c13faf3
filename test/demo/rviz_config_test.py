#!/usr/bin/python3
"""The shipped rviz configurations: hull outlines hidden, the ycb scene's own view.

Every config/*.rviz hides the namespace of the convex hull outlines (MarkerBuilder's
kHullNamespace, read from its header) in its display of /physics_mapper/map_markers; the ycb
configuration hides tf frame names (in a pile they fall on the labels); demo.launch picks it for
scene:=ycb (roslaunch --args). Run alone: /usr/bin/python3 test/demo/rviz_config_test.py --text
"""

import glob
import os
import re
import subprocess
import sys
import unittest

import yaml

PACKAGE = os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "..")
MARKER_HEADER = os.path.join(PACKAGE, "include", "physics_mapper", "ros", "marker_builder.h")


def displays(config, cls):
    return [d for d in config["Visualization Manager"]["Displays"] if d.get("Class") == cls]


def load(path):
    with open(path) as f:
        return yaml.safe_load(f)


class RvizConfigTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        with open(MARKER_HEADER) as f:
            cls.hull_namespace = re.search(r'kHullNamespace = "([^"]+)"', f.read()).group(1)
        cls.configs = sorted(glob.glob(os.path.join(PACKAGE, "config", "*.rviz")))

    def test_every_configuration_hides_the_hull_outlines(self):
        self.assertGreaterEqual(len(self.configs), 4)
        for path in self.configs:
            maps = [d for d in displays(load(path), "rviz/MarkerArray")
                    if d.get("Marker Topic") == "/physics_mapper/map_markers"]
            self.assertEqual(len(maps), 1, path)
            self.assertIs((maps[0].get("Namespaces") or {}).get(self.hull_namespace), False, path)

    def test_ycb_view_has_no_frame_names(self):
        (tf,) = displays(load(os.path.join(PACKAGE, "config", "physics_mapper_ycb.rviz")), "rviz/TF")
        self.assertIs(tf["Show Names"], False)

    def test_demo_launch_picks_the_ycb_view(self):
        done = subprocess.run(["roslaunch", "--args", "/rviz", "physics_mapper", "demo.launch", "scene:=ycb",
                               "rviz:=true"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                              universal_newlines=True, timeout=120)
        self.assertEqual(done.returncode, 0, done.stdout)
        self.assertIn("physics_mapper_ycb.rviz", done.stdout)


if __name__ == "__main__":
    if "--text" in sys.argv:
        unittest.main(argv=[sys.argv[0]], verbosity=2)
    else:
        import rosunit
        rosunit.unitrun("physics_mapper", "rviz_config", RvizConfigTest)
