#!/usr/bin/python3
"""tools/setup.sh builds one workspace per clone, linked to that clone only.

It used to build every clone in ~/.cache/physics_mapper_ws, whose src/physics_mapper was a link
to wherever the script had run last: after another clone ran it (and was perhaps deleted), the
first clone's workspace built the other clone's sources. The test copies tools/setup.sh into two
fake clones, runs each with its own HOME and a stub catkin_make on PATH (no real build), and
checks that each prints its own workspace whose src/physics_mapper is that clone.
Run alone: /usr/bin/python3 test/tools/setup_workspace_test.py --text
"""

import os
import shutil
import subprocess
import sys
import tempfile
import unittest

SETUP = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.realpath(__file__)))), "tools",
                     "setup.sh")


class SetupWorkspaceTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="physics_mapper_setup_test.")
        self.home = os.path.join(self.tmp, "home")
        stubs = os.path.join(self.tmp, "bin")
        os.makedirs(stubs)
        with open(os.path.join(stubs, "catkin_make"), "w") as f:
            f.write("#!/bin/sh\nexit 0\n")
        os.chmod(os.path.join(stubs, "catkin_make"), 0o755)
        self.env = {k: v for k, v in os.environ.items() if k not in ("CI", "PHYSICS_MAPPER_WS")}
        self.env.update(HOME=self.home, PATH=stubs + os.pathsep + os.environ.get("PATH", "/usr/bin:/bin"))

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def clone(self, name):
        root = os.path.join(self.tmp, name, "physics_mapper")
        os.makedirs(os.path.join(root, "tools"))
        shutil.copy(SETUP, os.path.join(root, "tools", "setup.sh"))
        return root

    def workspace_of(self, clone):
        done = subprocess.run(["bash", os.path.join(clone, "tools", "setup.sh")], env=self.env,
                              stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              universal_newlines=True, timeout=120)
        self.assertEqual(done.returncode, 0, done.stderr)
        return done.stdout.strip().splitlines()[-1]

    def test_each_clone_has_its_own_workspace_linked_to_it(self):
        first, second = self.clone("a"), self.clone("b")
        ws_first = self.workspace_of(first)
        ws_second = self.workspace_of(second)
        self.assertNotEqual(ws_first, ws_second)
        for clone, ws in ((first, ws_first), (second, ws_second)):
            self.assertTrue(ws.startswith(self.home + os.sep), ws)
            self.assertEqual(os.path.realpath(os.path.join(ws, "src", "physics_mapper")), os.path.realpath(clone))
        # Running the first clone again keeps its workspace, still linked to it.
        self.assertEqual(self.workspace_of(first), ws_first)
        self.assertEqual(os.path.realpath(os.path.join(ws_first, "src", "physics_mapper")), os.path.realpath(first))


if __name__ == "__main__":
    if "--text" in sys.argv:
        unittest.main(argv=[sys.argv[0]], verbosity=2)
    else:
        import rosunit
        rosunit.unitrun("physics_mapper", "setup_workspace", SetupWorkspaceTest)
