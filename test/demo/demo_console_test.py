#!/usr/bin/python3
"""scripts/demo_console.py says why a search ended before it had tested every configuration
(the time budget, max_configurations, the memory bound, a newer input), and nothing for one that
finished (no ROS graph: the script's stop_reason on hand-made results).
Run alone: /usr/bin/python3 test/demo/demo_console_test.py --text
"""

import importlib.util
import os
import sys
import unittest

from physics_mapper.msg import ConfigurationResult

SCRIPT = os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "..", "scripts", "demo_console.py")
spec = importlib.util.spec_from_file_location("demo_console", SCRIPT)
demo_console = importlib.util.module_from_spec(spec)
spec.loader.exec_module(demo_console)


def result(**fields):
    r = ConfigurationResult(status=ConfigurationResult.SUCCESS, valid=True, configurations_tested=40,
                            configurations_simulated=5, rejected_collision=30, rejected_unstable=4,
                            unexplored_probability=2.5e-10)
    for key, value in fields.items():
        setattr(r, key, value)
    return r


class StopReasonTest(unittest.TestCase):
    def test_a_finished_search_has_none(self):
        self.assertEqual(demo_console.stop_reason(result()), ("", ""))

    def test_the_time_budget_is_named_with_the_counts(self):
        kind, text = demo_console.stop_reason(result(timed_out=True), budget_sec=2.0)
        self.assertEqual(kind, "by the time budget")
        for words in ("time_budget_sec = 2 s", "after 40 configurations (5 simulated)", "unexplored p = 2.5e-10",
                      "selection: max_probability"):
            self.assertIn(words, text)
        self.assertIn("time_budget_sec", demo_console.stop_reason(result(timed_out=True))[1])

    def test_max_configurations_says_what_the_tested_ones_did(self):
        kind, text = demo_console.stop_reason(result(node_limit_reached=True, configurations_tested=10000,
                                                     rejected_collision=10000, rejected_unstable=0, valid=False))
        self.assertEqual(kind, "at max_configurations")
        self.assertIn("max_configurations = 10000: 10000 collided, 0 were unstable", text)

    def test_memory_and_newer_input(self):
        self.assertEqual(demo_console.stop_reason(result(memory_limit_reached=True))[0], "at max_search_memory_mb")
        # A newer input stops a search before its budget: that is said, not the budget.
        self.assertEqual(demo_console.stop_reason(result(cancelled=True, timed_out=True))[0], "by a newer input")


if __name__ == "__main__":
    if "--text" in sys.argv:
        unittest.main(argv=[sys.argv[0]], verbosity=2)
    else:
        import rosunit
        rosunit.unitrun("physics_mapper", "demo_console", StopReasonTest)
