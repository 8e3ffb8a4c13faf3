#!/usr/bin/python3
"""rostest: what the node publishes, and when.

- A service call publishes only with `publish: true`; a what-if call (the default) is answered
  and leaves ~result, the markers and tf alone.
- The trace: in a service reply only with `return_trace`; on ~result only with publish_trace
  (default false).
- `models` names each object's model.
- tf is republished (tf_rate_hz, default 10 Hz): a listener started after the search sees the
  frames.
- A fallback (no valid configuration) is drawn apart: a status text and FALLBACK labels.
"""
import threading
import time
import unittest

import rospy
import rostest
import tf2_ros
from visualization_msgs.msg import MarkerArray

import scenes
from physics_mapper.msg import ConfigurationResult, SceneHypotheses
from physics_mapper.srv import ValidateConfiguration, ValidateConfigurationRequest

NODE = '/physics_mapper'


class Recorder(object):
    def __init__(self, topic, msg_type):
        self.messages = []
        self.condition = threading.Condition()
        self.subscriber = rospy.Subscriber(topic, msg_type, self.callback, queue_size=50)

    def wait_connected(self, timeout):
        """Until the node's publisher is connected, so that the first live call does not race the
        subscription's set-up (one run of this test missed the first call's markers)."""
        deadline = time.time() + timeout
        while self.subscriber.get_num_connections() < 1 and time.time() < deadline:
            time.sleep(0.05)
        return self.subscriber.get_num_connections() >= 1

    def callback(self, msg):
        with self.condition:
            self.messages.append(msg)
            self.condition.notify_all()

    def wait(self, predicate, timeout):
        deadline = time.time() + timeout
        with self.condition:
            while time.time() < deadline:
                for msg in reversed(self.messages):
                    if predicate(msg):
                        return msg
                self.condition.wait(0.05)
        return None


def cube_at(object_id, y, z=0.1):
    return scenes.scene([scenes.obj(object_id, 'cube_20cm', [((5.0, y, z), 1.0)])])


class OutputTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('output_test')
        rospy.wait_for_service(NODE + '/validate_configuration', 60.0)
        cls.proxy = rospy.ServiceProxy(NODE + '/validate_configuration', ValidateConfiguration)
        cls.results = Recorder(NODE + '/result', ConfigurationResult)
        cls.markers = Recorder(NODE + '/map_markers', MarkerArray)
        for recorder in (cls.results, cls.markers):
            assert recorder.wait_connected(20.0), 'no connection to the node\'s ' + recorder.subscriber.name

    def call(self, scene, **fields):
        result = self.proxy(ValidateConfigurationRequest(scene=scene, **fields)).result
        return result

    def test_1_what_if_calls_leave_the_live_map_alone(self):
        live = self.call(cube_at('whatif_cube', 0.0), publish=True)
        self.assertEqual(live.status, ConfigurationResult.SUCCESS, live.message)
        self.assertEqual(list(live.models), ['cube_20cm'])
        self.assertIsNotNone(self.results.wait(lambda r: 'whatif_cube' in r.object_ids, 10.0))
        self.assertIsNotNone(self.markers.wait(lambda a: any(m.ns == 'whatif_cube' for m in a.markers), 10.0))
        count_results, count_markers = len(self.results.messages), len(self.markers.messages)

        what_if = self.call(cube_at('whatif_cube', 0.5))
        self.assertEqual(what_if.status, ConfigurationResult.SUCCESS, what_if.message)
        self.assertAlmostEqual(what_if.poses[0].position.y, 0.5)
        bad = self.call(cube_at('whatif_cube', float('nan')))  # a failed what-if call neither
        self.assertEqual(bad.status, ConfigurationResult.INVALID_INPUT)
        time.sleep(1.0)
        self.assertEqual(len(self.results.messages), count_results, 'a what-if call published on ~result')
        self.assertEqual(len(self.markers.messages), count_markers, 'a what-if call published markers')

        # A listener started now (after the search): the republished frame, at the live pose.
        buffer = tf2_ros.Buffer()
        listener = tf2_ros.TransformListener(buffer)
        transform = buffer.lookup_transform('map', 'whatif_cube', rospy.Time(0), rospy.Duration(5.0))
        self.assertAlmostEqual(transform.transform.translation.y, 0.0)
        self.assertGreater(transform.header.stamp, live.header.stamp)
        del listener

    def test_2_the_trace_only_on_request(self):
        stack = scenes.stack()
        without = self.call(stack)
        self.assertEqual(without.status, ConfigurationResult.SUCCESS, without.message)
        self.assertGreater(without.configurations_tested, 0)
        self.assertEqual(len(without.trace), 0)
        with_trace = self.call(stack, return_trace=True)
        self.assertEqual(len(with_trace.trace), with_trace.configurations_tested)
        self.assertEqual(list(with_trace.models), ['cube_20cm'] * 3)

    def test_3_topic_results_carry_no_trace_by_default(self):
        pub = rospy.Publisher(NODE + '/scene_hypotheses', SceneHypotheses, queue_size=1)
        deadline = time.time() + 30.0
        while pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.05)
        scene = cube_at('topic_cube', 2.0)
        scene.header.stamp = rospy.Time.now()
        pub.publish(scene)
        result = self.results.wait(lambda r: 'topic_cube' in r.object_ids, 10.0)
        self.assertIsNotNone(result)
        self.assertGreater(result.configurations_tested, 0)
        self.assertEqual(len(result.trace), 0)
        self.assertEqual(list(result.models), ['cube_20cm'])

    def test_4_a_fallback_is_drawn_apart(self):
        hovering = cube_at('hovering_cube', -2.0, z=0.5)  # falls 0.4 m: never valid
        result = self.call(hovering, publish=True)
        self.assertEqual(result.status, ConfigurationResult.NO_VALID_CONFIGURATION, result.message)
        markers = self.markers.wait(lambda a: any(m.ns == 'hovering_cube' for m in a.markers), 10.0)
        self.assertIsNotNone(markers)
        status = [m for m in markers.markers if m.ns == 'status']
        self.assertEqual(len(status), 1)
        self.assertIn('NO VALID CONFIGURATION', status[0].text)
        label = [m for m in markers.markers if m.ns == 'hovering_cube/label'][0]
        self.assertIn('FALLBACK', label.text)


if __name__ == '__main__':
    rostest.rosrun('physics_mapper', 'output', OutputTest)
