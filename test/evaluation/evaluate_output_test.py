#!/usr/bin/python3
"""scripts/evaluate.py writes its page into an output directory, not over the package's docs/.

A copy of the script in a scratch package tree (so that a failure cannot touch the real
docs/results.md) re-draws a page from a --json dump (no search runs) from a scratch working
directory: without --output-dir the page goes to ./physics_mapper_evaluation/results.md and the
package's docs/results.md is left alone; --output-dir DIR puts it in DIR.

Usage: evaluate_output_test.py [--gtest_output=xml:PATH] [--text]
"""

import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.realpath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "scripts", "evaluate.py")
PAGE = "results.md"
META = {"profile": "quick", "wall_sec": 1.0, "searches": 0, "cores": 2, "solver": "none", "source": "test",
        "solver_built": "-", "date": "-", "matched_penetration_m": 0.02}


class EvaluateOutputTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="evaluate_output_")
        package = os.path.join(self.tmp, "package")
        os.makedirs(os.path.join(package, "scripts"))
        os.makedirs(os.path.join(package, "docs"))
        self.script = os.path.join(package, "scripts", "evaluate.py")
        shutil.copy(SCRIPT, self.script)
        self.docs_page = os.path.join(package, "docs", PAGE)
        with open(self.docs_page, "w") as f:
            f.write("the package's page\n")
        self.dump = os.path.join(self.tmp, "dump.json")
        with open(self.dump, "w") as f:
            json.dump({"meta": META, "results": {}}, f)
        self.work = os.path.join(self.tmp, "work")
        os.makedirs(self.work)

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def run_script(self, *args):
        done = subprocess.run([sys.executable, self.script, "--from-json", self.dump] + list(args), cwd=self.work,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True, timeout=120)
        self.assertEqual(done.returncode, 0, done.stdout)
        return done.stdout

    def test_default_is_a_directory_of_the_current_one(self):
        output = self.run_script()
        written = os.path.join(self.work, "physics_mapper_evaluation", PAGE)
        self.assertTrue(os.path.exists(written), output)
        with open(self.docs_page) as f:
            self.assertEqual(f.read(), "the package's page\n", "docs/results.md was rewritten")
        self.assertIn(written, output, "says where the page went")

    def test_output_dir_is_used(self):
        self.run_script("--output-dir", "elsewhere")
        self.assertTrue(os.path.exists(os.path.join(self.work, "elsewhere", PAGE)))


if __name__ == "__main__":
    if "--text" in sys.argv:
        unittest.main(argv=[sys.argv[0]], verbosity=2)
    else:
        import rosunit
        rosunit.unitrun("physics_mapper", "evaluate_output", EvaluateOutputTest)
