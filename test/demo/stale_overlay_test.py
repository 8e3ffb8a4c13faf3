#!/usr/bin/python3
"""A failed parameter overlay does not stay on the master for the next launch.

roslaunch leaves the parameters it set on the master when a launch ends. Without clearing the
node's namespace first, a launch after one with a bad overlay fails with the first file's error
(its keys are still there), and a typo of an earlier overlay keeps being warned about. This test
starts a master, runs `roslaunch physics_mapper physics_mapper.launch params:=bad.yaml` (a bad
value and a misspelt key: the node must stop naming the value's key), then the same launch
without an overlay on that master: the node must start, and neither key may be mentioned (the
misspelt one would be warned about as unknown).
Run alone: /usr/bin/python3 test/demo/stale_overlay_test.py --text
"""

import os
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))
from launch_run import free_port, run_until_exit  # noqa: E402

# A model that config/default.yaml does not define (so the next launch does not overwrite its
# keys), with a bad mass; and a misspelt key.
BAD_OVERLAY = ("object_models:\n  bad_box: {mass: -1.0, primitives: [{type: box, dimensions: [0.1, 0.1, 0.1]}]}\n"
               "penetration_treshold_m: 0.01\n")
BAD_KEY = "/physics_mapper/object_models/bad_box"
TYPO_KEY = "/physics_mapper/penetration_treshold_m"
#: The node's start-up line (MapperNode's constructor, at its end).
READY = "physics_mapper: world frame"
START_WITHIN_SEC = 60


def start_master(port, env):
    master = subprocess.Popen(["rosmaster", "--core", "-p", str(port)], env=env, stdin=subprocess.DEVNULL,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 30
    while subprocess.call(["rosparam", "list"], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) != 0:
        if time.time() > deadline:
            master.terminate()
            raise RuntimeError("rosmaster on port %d did not start" % port)
        time.sleep(0.2)
    return master


def run_until_ready(command, env, timeout_sec):
    """Runs `command` until READY appears in its output (then stops it with SIGINT) or it ends.

    @return (ready, output)
    """
    launch = subprocess.Popen(command, env=env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, universal_newlines=True)
    lines = []
    ready = threading.Event()

    def read():
        with launch.stdout:
            for line in launch.stdout:
                lines.append(line)
                if READY in line:
                    ready.set()

    reader = threading.Thread(target=read)
    reader.start()
    deadline = time.time() + timeout_sec
    while not ready.is_set() and launch.poll() is None and time.time() < deadline:
        time.sleep(0.1)
    time.sleep(1.0)  # the start-up warnings come just before READY; let them all be read
    if launch.poll() is None:
        launch.send_signal(signal.SIGINT)
    try:
        launch.wait(timeout=30)
    except subprocess.TimeoutExpired:
        launch.kill()
        launch.wait()
    reader.join(timeout=30)
    return ready.is_set(), "".join(lines)


class StaleOverlayTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="stale_overlay_")
        bad = os.path.join(cls.tmp, "bad.yaml")
        with open(bad, "w") as f:
            f.write(BAD_OVERLAY)
        port = free_port()
        env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % port)
        master = start_master(port, env)
        try:
            launch = ["roslaunch", "physics_mapper", "physics_mapper.launch"]
            _, cls.first, cls.first_ended = run_until_exit(launch + ["params:=" + bad], env, START_WITHIN_SEC)
            cls.second_ready, cls.second = run_until_ready(launch, env, START_WITHIN_SEC)
        finally:
            master.terminate()
            master.wait(timeout=30)
            shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_bad_overlay_stops_the_node_naming_the_key(self):
        # roslaunch ends (the node is required) with status 0 even then: the FATAL line says it.
        self.assertTrue(self.first_ended, self.first[-3000:])
        self.assertTrue(any("FATAL" in line and BAD_KEY in line for line in self.first.splitlines()),
                        self.first[-3000:])

    def test_next_launch_does_not_inherit_the_bad_overlay(self):
        self.assertTrue(self.second_ready, "the second launch did not start the node:\n" + self.second[-3000:])
        self.assertNotIn(BAD_KEY, self.second)
        self.assertNotIn(TYPO_KEY, self.second)


if __name__ == "__main__":
    if "--text" in sys.argv:
        unittest.main(argv=[sys.argv[0]], verbosity=2)
    else:
        import rosunit
        rosunit.unitrun("physics_mapper", "stale_overlay", StaleOverlayTest)
