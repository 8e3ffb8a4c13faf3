#!/usr/bin/python3
"""demo.launch works on a master that a replay left on simulated time.

replay.launch sets /use_sim_time true, and the parameter stays on the master after the replay
ends. A demo.launch started next on that master used to run on simulated time without a /clock:
the perception waited forever and no search ran. This test starts a master, sets /use_sim_time
true as a replay would, then runs `roslaunch physics_mapper demo.launch duration:=6` on it and
expects searches. Run alone: /usr/bin/python3 test/demo/demo_after_replay_test.py --text
"""

import os
import re
import subprocess
import sys
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))
from launch_run import free_port, run_until_exit  # noqa: E402

DURATION_SEC = 6
#: Generous bound for roslaunch to start, run DURATION_SEC and shut down; hitting it is a failure.
END_WITHIN_SEC = 90


class DemoAfterReplayTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        port = free_port()
        env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % port)
        master = subprocess.Popen(["rosmaster", "--core", "-p", str(port)], env=env, stdin=subprocess.DEVNULL,
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            deadline = time.time() + 30
            while subprocess.call(["rosparam", "set", "/use_sim_time", "true"], env=env, stdout=subprocess.DEVNULL,
                                  stderr=subprocess.DEVNULL) != 0:
                if time.time() > deadline:
                    raise RuntimeError("rosmaster on port %d did not start" % port)
                time.sleep(0.2)
            command = ["roslaunch", "physics_mapper", "demo.launch", "scene:=pyramid", "duration:=%d" % DURATION_SEC]
            cls.returncode, cls.output, cls.ended = run_until_exit(command, env, END_WITHIN_SEC)
            cls.use_sim_time = subprocess.run(["rosparam", "get", "/use_sim_time"], env=env, stdout=subprocess.PIPE,
                                              universal_newlines=True).stdout.strip()
        finally:
            master.terminate()
            master.wait(timeout=30)

    def test_searches_run_on_wall_time(self):
        self.assertTrue(self.ended, "the demo did not end within %d s:\n%s" % (END_WITHIN_SEC, self.output[-3000:]))
        searches = re.findall(r"^\[search (\d+)\] (SUCCESS|NO_VALID_CONFIGURATION)", self.output, re.M)
        self.assertGreaterEqual(len(searches), 2, self.output[-3000:])
        self.assertEqual(self.use_sim_time, "false")


if __name__ == "__main__":
    if "--text" in sys.argv:
        unittest.main(argv=[sys.argv[0]], verbosity=2)
    else:
        import rosunit
        rosunit.unitrun("physics_mapper", "demo_after_replay", DemoAfterReplayTest)
