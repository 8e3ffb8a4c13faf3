#!/usr/bin/python3
"""docs/connect_your_detector.md, run as a user would: every command of its bash blocks, in order.

The YAML blocks whose first line is ``# <file name>`` are saved under that name in a temporary
directory, where every command runs (``$PWD/my_class_map.yaml``), each in a shell of its own
against a roscore of the test's (own port). STEPS says, per command in the order of the page,
whether it runs to its end (and what its output must contain), keeps running (stopped by a
later ``stop``), or is skipped and why; the test fails when the page's commands and STEPS differ.
Run alone: /usr/bin/python3 test/adapters/tutorial_test.py --text
"""

import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "demo"))
from launch_run import free_port  # noqa: E402

PAGE = os.path.join(os.path.dirname(os.path.dirname(HERE)), "docs", "connect_your_detector.md")
IDS = [r"cube_20cm_1", r"cube_20cm_2", r"cube_20cm_3"]


def run(command, expect=(), timeout=90):
    return ("run", command, [re.compile(e, re.M) for e in expect], timeout)


def start(command):
    return ("start", command, None, None)


def skip(command, reason):
    return ("skip", command, reason, None)


def stop(prefix=""):
    """Stop the commands started so far that start with ``prefix`` (all by default)."""
    return ("stop", prefix, None, None)


STEPS = [
    run("roslaunch physics_mapper demo.launch input:=detections duration:=20",
        [r"^\[search \d+\] (SUCCESS|NO_VALID_CONFIGURATION)"] + [r"^  %s +\d +[\d.]+ +[\d.]+ " % i for i in IDS] +
        [r"^\[demo_console\] \d+ searches in"], timeout=150),
    start("roslaunch physics_mapper demo.launch input:=detections mapper:=false console:=false"),
    start("roslaunch physics_mapper detector.launch detections:=/perception/detections "
          "class_map:=$PWD/my_class_map.yaml params:=$PWD/my_models.yaml"),
    run("rostopic echo -n 1 /physics_mapper/result/object_ids", IDS),
    run("rostopic echo -n 1 /physics_mapper/result/status", [r"^[12]$"]),
    run("rostopic echo /diagnostics | grep -m 1 -A 40 'detection_adapter: input'",
        [r"key: \"arrays received\"", r"key: \"ids given\"\s+value: \"3\""]),
    skip("rviz -d $(rospack find physics_mapper)/config/physics_mapper.rviz", "needs a display"),
    stop("roslaunch physics_mapper detector.launch"),
    start("roslaunch physics_mapper physics_mapper.launch"),
    start("rosrun physics_mapper detection_adapter detections:=/perception/detections "
          "scene_hypotheses:=/physics_mapper/scene_hypotheses _class_models:=\"{'101': cube_20cm}\""),
    run("rostopic echo -n 1 /physics_mapper/result/object_ids", IDS),
    stop(),
    start("roslaunch physics_mapper physics_mapper.launch params:=$PWD/my_trackers_node.yaml"),
    start("rosrun physics_mapper pose_adapter _objects:=\"[{topic: /tracker/box/pose, id: box, model: cube_20cm}]\""),
    start("rostopic pub -s -r 2 /tracker/box/pose geometry_msgs/PoseWithCovarianceStamped \"{header: {stamp: now, "
          "frame_id: map}, pose: {pose: {position: {z: 0.1}, orientation: {w: 1.0}}, covariance: [1.0e-4, 0, 0, 0, 0, "
          "0, 0, 1.0e-4, 0, 0, 0, 0, 0, 0, 1.0e-4, 0, 0, 0, 0, 0, 0, 3.0e-4, 0, 0, 0, 0, 0, 0, 3.0e-4, 0, 0, 0, 0, 0, "
          "0, 3.0e-4]}}\""),
    run("rostopic echo -n 1 /physics_mapper/result/object_ids", [r"\bbox\b"]),
    stop(),
]


def blocks(text, language):
    """The fenced blocks of ``language`` of a markdown text, in order."""
    return re.findall(r"^```%s\n(.*?)^```" % language, text, re.S | re.M)


def page_commands(text):
    """Every command of the page's bash blocks (one per line), in order."""
    return [line for block in blocks(text, "bash") for line in block.splitlines() if line.strip()]


class TutorialTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        with open(PAGE) as f:
            cls.text = f.read()
        cls.directory = tempfile.mkdtemp(prefix="connect_your_detector_")
        for block in blocks(cls.text, "yaml"):
            name = re.match(r"# (\S+\.yaml)\n", block)
            if name:
                with open(os.path.join(cls.directory, name.group(1)), "w") as f:
                    f.write(block)
        port = free_port()
        cls.env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % port, PWD=cls.directory)
        cls.started = []
        cls.roscore = cls.spawn("roscore -p %d" % port)
        time.sleep(3.0)

    @classmethod
    def tearDownClass(cls):
        cls.stop_started()
        cls.stop(cls.roscore)
        shutil.rmtree(cls.directory, ignore_errors=True)

    @classmethod
    def spawn(cls, command):
        """Start ``command`` in a process group of its own, its output in a file of the directory."""
        handle, path = tempfile.mkstemp(suffix=".log", dir=cls.directory)
        process = subprocess.Popen(["bash", "-c", command], cwd=cls.directory, env=cls.env, stdin=subprocess.DEVNULL,
                                   stdout=handle, stderr=subprocess.STDOUT, start_new_session=True)
        os.close(handle)
        process.log_path = path
        return process

    @staticmethod
    def output(process):
        with open(process.log_path) as f:
            return f.read()

    @classmethod
    def stop(cls, process):
        """SIGINT to its process group (roslaunch ends its nodes), then SIGKILL after 20 s."""
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGINT)
            try:
                process.wait(20)
            except subprocess.TimeoutExpired:
                os.killpg(process.pid, signal.SIGKILL)
                process.wait()
        return cls.output(process)

    @classmethod
    def stop_started(cls, prefix=""):
        """Stop the started commands that begin with ``prefix``. @return [(command, output)]"""
        stopping = [(c, p) for c, p in cls.started if c.startswith(prefix)]
        cls.started = [(c, p) for c, p in cls.started if not c.startswith(prefix)]
        return [(command, cls.stop(p)) for command, p in stopping]

    def test_1_steps_are_the_pages_commands(self):
        self.assertEqual([s[1] for s in STEPS if s[0] != "stop"], page_commands(self.text))
        for name in ("my_class_map.yaml", "my_models.yaml", "my_trackers_node.yaml"):
            self.assertTrue(os.path.exists(os.path.join(self.directory, name)), name)

    def test_2_every_command_works(self):
        for action, command, expect, timeout in STEPS:
            if action == "start":
                self.started.append((command, self.spawn(command)))
            elif action == "stop":
                for started, output in self.stop_started(command):
                    self.assertNotIn("Traceback", output, "%s:\n%s" % (started, output[-3000:]))
            elif action == "run":
                self.check_run(command, expect, timeout)

    def check_run(self, command, expect, timeout):
        try:
            done = subprocess.run(["bash", "-c", command], cwd=self.directory, env=self.env, stdin=subprocess.DEVNULL,
                                  stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True,
                                  timeout=timeout)
        except subprocess.TimeoutExpired as e:
            others = "\n".join("%s:\n%s" % (c, self.output(p)[-2000:]) for c, p in self.started)
            self.fail("%s did not end within %d s:\n%s\n%s" % (command, timeout, e.stdout, others))
        self.assertEqual(done.returncode, 0, "%s:\n%s" % (command, done.stdout[-3000:]))
        for pattern in expect:
            self.assertRegex(done.stdout, pattern, command)


if __name__ == "__main__":
    if "--text" in sys.argv:
        unittest.main(argv=[sys.argv[0]], verbosity=2)
    else:
        import rosunit
        rosunit.unitrun("physics_mapper", "adapters_tutorial", TutorialTest)
