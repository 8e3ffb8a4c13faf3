#!/usr/bin/python3
"""The Quick start demo ends by itself and prints a summary per search, as the README's Quick start says.

Runs `roslaunch physics_mapper demo.launch scene:=pyramid duration:=8` with its own master on a
free port, as a user would, and checks its exit status and output. No ROS graph is needed
beforehand. Run alone: /usr/bin/python3 test/demo/quick_start_test.py --text
"""

import os
import re
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))
from launch_run import free_port, run_until_exit  # noqa: E402

DURATION_SEC = 8
#: Generous bound for roslaunch to start, run DURATION_SEC and shut down; hitting it is a failure.
END_WITHIN_SEC = 120


class QuickStartTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        port = free_port()
        env = dict(os.environ, ROS_MASTER_URI="http://localhost:%d" % port)
        command = ["roslaunch", "-p", str(port), "physics_mapper", "demo.launch", "scene:=pyramid",
                   "duration:=%d" % DURATION_SEC]
        cls.returncode, cls.output, cls.ended = run_until_exit(command, env, END_WITHIN_SEC)

    def test_ends_by_itself_cleanly(self):
        self.assertTrue(self.ended, "the demo did not end within %d s:\n%s" % (END_WITHIN_SEC, self.output[-3000:]))
        self.assertEqual(self.returncode, 0, self.output[-3000:])

    def test_prints_a_summary_per_search_with_errors(self):
        searches = re.findall(r"^\[search (\d+)\] (SUCCESS|NO_VALID_CONFIGURATION)", self.output, re.M)
        self.assertGreaterEqual(len(searches), 3, self.output[-3000:])
        self.assertEqual([int(n) for n, _ in searches], list(range(1, len(searches) + 1)))
        # Each object's row: rank, jitter and the chosen / settled / C_111 errors in cm, then the
        # refined map's ("-" when its poses are not valid).
        for name in ("cube_left", "cube_right", "cube_top"):
            rows = re.findall(r"^  %s +(\d) +[\d.]+ +([\d.]+) +([\d.]+) +([\d.]+) +(?:[\d.]+|-)$" % name, self.output,
                              re.M)
            self.assertGreaterEqual(len(rows), 2, name)
            for rank, chosen, settled, best in rows:
                self.assertLess(int(rank), 5)
                for value in (chosen, settled, best):
                    self.assertLess(float(value), 30.0, "%s error in cm" % name)

    def test_prints_a_final_total(self):
        match = re.search(r"^\[demo_console\] (\d+) searches in (\d+) s", self.output, re.M)
        self.assertIsNotNone(match, self.output[-3000:])
        self.assertGreaterEqual(int(match.group(1)), 3)
        self.assertIn("mean total configuration error over", self.output)
        refined = re.search(r"^  refined poses valid in (\d+) of (\d+) searches \((\d+) of the (\d+) "
                            r"NO_VALID_CONFIGURATION", self.output, re.M)
        self.assertIsNotNone(refined, self.output[-3000:])
        valid, searches, fallbacks_refined, fallbacks = (int(g) for g in refined.groups())
        self.assertEqual(searches, int(match.group(1)))
        self.assertLessEqual(valid, searches)
        self.assertLessEqual(fallbacks_refined, min(valid, fallbacks))


if __name__ == "__main__":
    if "--text" in sys.argv:
        unittest.main(argv=[sys.argv[0]], verbosity=2)
    else:
        import rosunit
        rosunit.unitrun("physics_mapper", "demo_quick_start", QuickStartTest)
