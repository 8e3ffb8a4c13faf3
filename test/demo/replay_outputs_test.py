#!/usr/bin/python3
"""replay.launch plays only the inputs of a bag that also holds the node's recorded outputs.

A bag recorded while physics_mapper_node ran holds its ~result (and markers) too; played as
recorded, every subscriber would receive the recorded results beside the live node's. This
test writes such a bag (the committed pyramid bag plus a recorded ~result per cycle), replays
it with `roslaunch physics_mapper replay.launch` on a master of its own, and watches the master:
only the live node publishes /physics_mapper/result, the recorded results go to
/recorded/physics_mapper/result, and the node does not warn about another publisher.
Run alone: /usr/bin/python3 test/demo/replay_outputs_test.py --text
"""

import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import rosbag
import rosgraph

from physics_mapper.msg import ConfigurationResult

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
from launch_run import free_port  # noqa: E402

SOURCE_BAG = os.path.join(HERE, "..", "..", "data", "pyramid_hypotheses.bag")
RESULT = "/physics_mapper/result"
RECORDED = "/recorded" + RESULT
#: Generous bound for the replay (13 s of bag at rate 2, the node's start and shutdown).
END_WITHIN_SEC = 120


def write_bag_with_outputs(path):
    """The committed bag's messages, plus a recorded ~result after every cube_top message."""
    results = 0
    with rosbag.Bag(SOURCE_BAG) as source, rosbag.Bag(path, "w") as out:
        for topic, msg, t in source.read_messages():
            out.write(topic, msg, t)
            if topic == "/perception/cube_top":
                recorded = ConfigurationResult(status=ConfigurationResult.SUCCESS, message="recorded")
                recorded.header.stamp = msg.header.stamp
                out.write(RESULT, recorded, t)
                results += 1
    return results


class ReplayOutputsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="replay_outputs_")
        bag = os.path.join(cls.tmp, "with_outputs.bag")
        cls.recorded_results = write_bag_with_outputs(bag)
        port = free_port()
        uri = "http://127.0.0.1:%d" % port
        env = dict(os.environ, ROS_MASTER_URI=uri)
        command = ["roslaunch", "-p", str(port), "physics_mapper", "replay.launch", "bag:=" + bag,
                   "exit_at_end:=true", "console:=false", "rate:=2.0"]
        launch = subprocess.Popen(command, env=env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                  stderr=subprocess.STDOUT, universal_newlines=True)
        chunks = []
        reader = threading.Thread(target=lambda: chunks.extend(launch.stdout))
        reader.start()
        cls.publishers = {RESULT: set(), RECORDED: set()}
        master = rosgraph.Master("/replay_outputs_test", master_uri=uri)
        deadline = time.time() + END_WITHIN_SEC
        while launch.poll() is None and time.time() < deadline:
            try:
                for topic, nodes in master.getSystemState()[0]:
                    if topic in cls.publishers:
                        cls.publishers[topic].update(nodes)
            except Exception:  # noqa: B902 - the master is not up yet, or already gone
                pass
            time.sleep(0.2)
        cls.ended = launch.poll() is not None
        if not cls.ended:
            launch.terminate()
        launch.wait(timeout=60)
        reader.join(timeout=30)
        cls.output = "".join(chunks)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_only_the_live_node_publishes_results(self):
        self.assertTrue(self.ended, "the replay did not end within %d s:\n%s" % (END_WITHIN_SEC, self.output[-3000:]))
        self.assertGreater(self.recorded_results, 10)
        self.assertEqual(self.publishers[RESULT], {"/physics_mapper"}, self.output[-3000:])
        self.assertEqual(self.publishers[RECORDED], {"/rosbag_play"}, "the recorded results are played aside")
        self.assertNotIn("has another publisher", self.output)


if __name__ == "__main__":
    if "--text" in sys.argv:
        unittest.main(argv=[sys.argv[0]], verbosity=2)
    else:
        import rosunit
        rosunit.unitrun("physics_mapper", "replay_outputs", ReplayOutputsTest)
