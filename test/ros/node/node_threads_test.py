#!/usr/bin/python3
"""rostest: a long topic search blocks nothing.

One cube with 5000 hypotheses, each falling 0.9 m (never valid), searched with the `paper`
strategy and a 30 s budget, keeps the node's search thread busy for 30 s. During it:
dynamic_reconfigure, /diagnostics and ~validate_configuration answer within 2 s; a newer topic
input stops the search (its anytime result is published, then the new input's); SIGINT ends
a node of its own (started by this test) within 2 s (the node's promise is 1 s; the margin is
for a loaded CI machine); and a second service call is answered during a long one.
"""
import os
import signal
import subprocess
import threading
import time
import unittest

import dynamic_reconfigure.client
import rosgraph
import roslib.packages
import rospy
import rostest
import yaml
from diagnostic_msgs.msg import DiagnosticArray

import scenes
from physics_mapper.msg import ConfigurationResult, SceneHypotheses
from physics_mapper.srv import ValidateConfiguration, ValidateConfigurationRequest

NODE = '/physics_mapper'
ANSWER_SEC = 2.0
LONG_ID = 'falling_cube'


def long_scene():
    hypotheses = [((0.001 * k, 0.0, 1.0), 1.0 / (k + 1)) for k in range(5000)]
    s = scenes.scene([scenes.obj(LONG_ID, 'cube_20cm', hypotheses)])
    s.header.stamp = rospy.Time.now()
    return s


class Recorder(object):
    def __init__(self, topic, msg_type):
        self.messages = []
        self.condition = threading.Condition()
        rospy.Subscriber(topic, msg_type, self.callback, queue_size=100)

    def callback(self, msg):
        with self.condition:
            self.messages.append((time.time(), msg))
            self.condition.notify_all()

    def wait(self, predicate, timeout, since=0.0):
        """First message received after `since` (time.time()) satisfying predicate, else None."""
        deadline = time.time() + timeout
        with self.condition:
            while not rospy.is_shutdown():
                for stamp, msg in self.messages:
                    if stamp >= since and predicate(msg):
                        return msg
                remaining = deadline - time.time()
                if remaining <= 0:
                    return None
                self.condition.wait(min(remaining, 0.05))
        return None


def search_status(node, key):
    """Predicate on a DiagnosticArray: `node`'s search task has `key` == 'true'."""
    def predicate(array):
        for status in array.status:
            if status.name == node.lstrip('/') + ': search':
                return any(v.key == key and v.value == 'true' for v in status.values)
        return False
    return predicate


def running(node=NODE):
    return search_status(node, 'topic search running')


class NodeThreadsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('node_threads_test')
        cls.results = Recorder(NODE + '/result', ConfigurationResult)
        cls.diagnostics = Recorder('/diagnostics', DiagnosticArray)
        cls.scene_pub = rospy.Publisher(NODE + '/scene_hypotheses', SceneHypotheses, queue_size=1)
        rospy.wait_for_service(NODE + '/validate_configuration', 60.0)
        cls.client = dynamic_reconfigure.client.Client(NODE, timeout=30.0)
        cls.validate = rospy.ServiceProxy(NODE + '/validate_configuration', ValidateConfiguration)
        deadline = time.time() + 30.0
        while cls.scene_pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.05)

    def start_long_search(self):
        self.scene_pub.publish(long_scene())
        self.assertIsNotNone(self.diagnostics.wait(running(), 30.0, since=time.time()),
                             'no diagnostics saying the long search runs')

    def test_1_the_node_answers_during_a_long_search(self):
        self.start_long_search()

        start = time.time()
        self.assertIsNotNone(self.diagnostics.wait(running(), ANSWER_SEC, since=start),
                             'no diagnostics within %.1f s during the search' % ANSWER_SEC)

        start = time.time()
        request = ValidateConfigurationRequest(scene=scenes.stack(), strategy='fast', settle_time_sec=0.5)
        result = self.validate(request).result
        elapsed = time.time() - start
        self.assertEqual(result.status, ConfigurationResult.SUCCESS, result.message)
        self.assertEqual(list(result.selected), scenes.STACK_SELECTED)
        self.assertLess(elapsed, ANSWER_SEC, 'the service answered after %.1f s' % elapsed)

        start = time.time()
        config = self.client.update_configuration({'probability_threshold': 1e-9})
        elapsed = time.time() - start
        self.assertAlmostEqual(config['probability_threshold'], 1e-9)
        self.assertLess(elapsed, ANSWER_SEC, 'dynamic_reconfigure answered after %.1f s' % elapsed)
        # The reconfiguration restarted the search with the new value; it still runs.
        self.assertIsNotNone(self.diagnostics.wait(running(), ANSWER_SEC, since=time.time()))
        # No result of the long scene: the stopped search was discarded, not published.
        self.assertIsNone(self.results.wait(lambda r: LONG_ID in r.object_ids, 0.5, since=start))

    def test_2_a_newer_input_stops_the_running_search(self):
        self.assertIsNotNone(self.diagnostics.wait(running(), 30.0), 'the long search does not run')
        start = time.time()
        stack = scenes.stack()
        stack.header.stamp = rospy.Time.now()
        self.scene_pub.publish(stack)
        # The rate limit (max_rate_hz 2) may hold the newer input back for 0.5 s.
        stopped = self.results.wait(lambda r: LONG_ID in r.object_ids, ANSWER_SEC + 0.5, since=start)
        self.assertIsNotNone(stopped, 'the long search was not stopped by the newer input')
        self.assertTrue(stopped.cancelled)
        self.assertFalse(stopped.timed_out)
        self.assertIn('newer input', stopped.message)
        self.assertLess(stopped.elapsed_sec, 29.0)
        fresh = self.results.wait(lambda r: 'cube_2' in r.object_ids, 10.0, since=start)
        self.assertIsNotNone(fresh, 'no result of the newer input')
        self.assertEqual(fresh.status, ConfigurationResult.SUCCESS, fresh.message)

    def test_3_sigint_ends_the_node_during_a_long_search(self):
        name = '/sigint_mapper'
        for overlay in ('config/default.yaml', 'test/ros/node/config/node_threads.yaml'):
            path = os.path.join(roslib.packages.get_pkg_dir('physics_mapper'), overlay)
            with open(path) as stream:
                for key, value in yaml.safe_load(stream).items():
                    rospy.set_param(name + '/' + key, value)
        binary = roslib.packages.find_node('physics_mapper', 'physics_mapper_node')[0]
        process = subprocess.Popen([binary, '__name:=' + name.lstrip('/')])
        try:
            rospy.wait_for_service(name + '/validate_configuration', 30.0)
            pub = rospy.Publisher(name + '/scene_hypotheses', SceneHypotheses, queue_size=1)
            deadline = time.time() + 30.0
            while pub.get_num_connections() == 0 and time.time() < deadline:
                time.sleep(0.05)
            since = time.time()
            pub.publish(long_scene())
            self.assertIsNotNone(self.diagnostics.wait(running(name), 30.0, since=since),
                                 'the long search of %s did not start' % name)
            time.sleep(0.5)
            start = time.time()
            process.send_signal(signal.SIGINT)
            code = process.wait(timeout=30.0)
            elapsed = time.time() - start
            rospy.loginfo('SIGINT to exit during a long search: %.3f s', elapsed)
            self.assertEqual(code, 0)
            self.assertLess(elapsed, 2.0, 'the node took %.1f s to end after SIGINT' % elapsed)
        finally:
            if process.poll() is None:
                process.kill()
                process.wait()

    def test_4_a_second_service_call_answers_during_a_long_one(self):
        def long_call():
            try:
                self.validate(ValidateConfigurationRequest(scene=long_scene()))
            except rospy.ServiceException:
                pass  # the node ends before this call's 30 s search does

        since = time.time()
        threading.Thread(target=long_call, daemon=True).start()
        self.assertIsNotNone(
            self.diagnostics.wait(lambda a: any(v.key == 'service searches running' and v.value != '0'
                                                for s in a.status for v in s.values), 30.0, since=since),
            'the long service search did not start')
        start = time.time()
        request = ValidateConfigurationRequest(scene=scenes.stack(), strategy='fast', settle_time_sec=0.5)
        result = self.validate(request).result
        elapsed = time.time() - start
        self.assertEqual(result.status, ConfigurationResult.SUCCESS, result.message)
        self.assertLess(elapsed, ANSWER_SEC, 'the second call answered after %.1f s' % elapsed)


if __name__ == '__main__':
    rostest.rosrun('physics_mapper', 'node_threads', NodeThreadsTest)
