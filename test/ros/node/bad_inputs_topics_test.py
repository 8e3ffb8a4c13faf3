#!/usr/bin/python3
"""rostest: inputs that crashed physics_mapper_node, poisoned its later topic searches or were
answered unclearly. Each test sends the bad input, checks the answer names the field, and then
checks that good input still gives the right result, the node still running.
"""
import math
import threading
import time
import unittest

import rosnode
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import TransformStamped
from tf2_msgs.msg import TFMessage

import scenes
from physics_mapper.msg import ConfigurationResult, ObjectHypotheses, SceneHypotheses
from physics_mapper.srv import ValidateConfiguration, ValidateConfigurationRequest
from topics_test import Latest, publish_until

NODE = '/physics_mapper'
SERVICE = NODE + '/validate_configuration'
IDS = ['cube_0', 'cube_1', 'cube_2']
END_OF_TIME = 4294967295
WAIT_SEC = 30.0


def rejected(status, *words):
    return lambda r: r.status == status and 'rejected' in r.message and all(w in r.message for w in words)


def stack_success(after):
    return lambda r: (r.status == ConfigurationResult.SUCCESS and r.header.stamp > after and
                      sorted(r.object_ids) == IDS)


def diagnostic_value(array, task, key):
    for status in array.status:
        if status.name.endswith(': ' + task):
            for kv in status.values:
                if kv.key == key:
                    return kv.value
    return None


class BadInputsTopicsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('bad_inputs_topics_test')
        cls.results = Latest(NODE + '/result', ConfigurationResult)
        cls.diagnostics = Latest('/diagnostics', DiagnosticArray)
        cls.object_pubs = [rospy.Publisher('/perception/cube_%d' % i, ObjectHypotheses, queue_size=1000)
                           for i in range(3)]
        cls.scene_pub = rospy.Publisher(NODE + '/scene_hypotheses', SceneHypotheses, queue_size=5)
        cls.tf_pub = rospy.Publisher('/tf', TFMessage, queue_size=5)
        rospy.wait_for_service(SERVICE, timeout=WAIT_SEC)
        cls.proxy = rospy.ServiceProxy(SERVICE, ValidateConfiguration)
        # No tf listener in this process: test_end_of_ros_time_on_topics_and_tf publishes a
        # transform that aborts every plain tf2 listener (as it did the node's).

    def publish_stack(self, indices=(0, 1, 2)):
        stack = scenes.stack()
        for i in indices:
            o = stack.objects[i]
            o.header.frame_id = 'map'
            o.header.stamp = rospy.Time.now()
            self.object_pubs[i].publish(o)

    def good_topics_give_the_stack(self, indices=(0, 1, 2)):
        after = rospy.Time.now()
        result = publish_until(lambda: self.publish_stack(indices), self.results, stack_success(after),
                               attempts=int(WAIT_SEC))
        self.assertIsNotNone(result, 'no SUCCESS with %s after the bad input' % IDS)
        index = {object_id: k for k, object_id in enumerate(result.object_ids)}
        self.assertEqual([result.selected[index[i]] for i in IDS], scenes.STACK_SELECTED, result.message)
        return result

    def good_call_succeeds(self):
        result = self.proxy(ValidateConfigurationRequest(scene=scenes.stack())).result
        self.assertEqual(result.status, ConfigurationResult.SUCCESS, result.message)

    def node_alive(self):
        self.assertTrue(rosnode.rosnode_ping(NODE, max_count=1), 'physics_mapper_node died')

    def test_end_of_ros_time_on_the_service(self):
        # Answered SUCCESS, then the node aborted about 1 s later in its own tf listener.
        request = ValidateConfigurationRequest(scene=scenes.stack())
        request.scene.header.stamp = rospy.Time(END_OF_TIME, 0)
        result = self.proxy(request).result
        self.assertEqual(result.status, ConfigurationResult.INVALID_INPUT, result.message)
        self.assertIn('scene.header.stamp', result.message)
        self.assertIn(str(END_OF_TIME), result.message)
        request = ValidateConfigurationRequest(scene=scenes.stack())
        request.scene.objects[1].header.stamp = rospy.Time(4294967286, 0)
        result = self.proxy(request).result
        self.assertEqual(result.status, ConfigurationResult.INVALID_INPUT, result.message)
        self.assertIn("'cube_1'", result.message)
        self.assertIn('header.stamp', result.message)
        time.sleep(2.0)  # past tf2's pruning of the (not) broadcast frame
        self.node_alive()
        self.good_call_succeeds()

    def test_end_of_ros_time_on_topics_and_tf(self):
        bad = scenes.stack().objects[2]
        bad.header.frame_id = 'map'
        bad.header.stamp = rospy.Time(END_OF_TIME, 0)
        result = publish_until(lambda: self.object_pubs[2].publish(bad), self.results,
                               rejected(ConfigurationResult.INVALID_INPUT, "'cube_2'", 'header.stamp'),
                               attempts=int(WAIT_SEC))
        self.assertIsNotNone(result, 'no rejection of a stamp at the end of ROS time')
        # Another node's transform so stamped aborted every tf2 listener, the node's own too.
        transform = TransformStamped()
        transform.header.frame_id = 'map'
        transform.header.stamp = rospy.Time(END_OF_TIME, 0)
        transform.child_frame_id = 'doomed_frame'
        transform.transform.rotation.w = 1.0
        for _ in range(3):
            self.tf_pub.publish(TFMessage(transforms=[transform]))
            time.sleep(0.5)
        time.sleep(1.5)
        self.node_alive()
        self.good_topics_give_the_stack()

    def test_unknown_frame_on_a_topic_does_not_poison_later_searches(self):
        # Stored, it made every topic search TRANSFORM_FAILED for max_hypothesis_age_sec.
        self.good_topics_give_the_stack()
        bad = scenes.stack().objects[1]
        bad.header.frame_id = 'nowhere'

        def publish_bad():
            bad.header.stamp = rospy.Time.now()
            self.object_pubs[1].publish(bad)

        result = publish_until(publish_bad, self.results,
                               rejected(ConfigurationResult.TRANSFORM_FAILED, "'cube_1'", 'nowhere'),
                               attempts=int(WAIT_SEC))
        self.assertIsNotNone(result, 'no rejection of the unknown frame')
        # cube_1's last good array is kept; the other two keep arriving.
        self.good_topics_give_the_stack(indices=(0, 2))

    def test_stamp_far_ahead_does_not_make_the_real_objects_stale(self):
        # Stored, an object 1e6 s ahead made every later result contain only that object.
        ahead = scenes.obj('future_cube', 'cube_20cm', [((-3.0, 0.0, 0.1), 1.0)], frame='map')
        good = scenes.stack()
        for o in good.objects:
            o.header.frame_id = 'map'
        scene = scenes.scene(list(good.objects) + [ahead])

        def publish_scene():
            now = rospy.Time.now()
            scene.header.stamp = now
            for o in scene.objects:
                o.header.stamp = now
            ahead.header.stamp = now + rospy.Duration(1e6)
            self.scene_pub.publish(scene)

        result = publish_until(publish_scene, self.results,
                               rejected(ConfigurationResult.INVALID_INPUT, "'future_cube'", 'header.stamp',
                                        'objects[3]'), attempts=int(WAIT_SEC))
        self.assertIsNotNone(result, 'no rejection of the stamp far ahead')
        # The rest of that scene message was kept, and later input is not stale against it.
        after = result.header.stamp
        result = publish_until(publish_scene, self.results,
                               lambda r: r.status == ConfigurationResult.SUCCESS and set(IDS) <= set(r.object_ids),
                               attempts=int(WAIT_SEC))
        self.assertIsNotNone(result, 'the real objects of the scene message were lost')
        self.assertNotIn('future_cube', result.object_ids)
        self.good_topics_give_the_stack()

    def test_duplicate_ids_on_scene_hypotheses_are_refused(self):
        # A NaN copy of cube_left placed first simply vanished; the service refuses the scene.
        scene = scenes.pyramid()
        nan_copy = scenes.pyramid().objects[0]
        nan_copy.hypotheses[0].pose.position.x = float('nan')
        scene.objects.insert(0, nan_copy)

        def publish():
            scene.header.stamp = rospy.Time.now()
            self.scene_pub.publish(scene)

        result = publish_until(publish, self.results,
                               rejected(ConfigurationResult.INVALID_INPUT, "'cube_left'", 'duplicated',
                                        'objects[0] and objects[1]'), attempts=int(WAIT_SEC))
        self.assertIsNotNone(result, 'duplicate ids on ~scene_hypotheses were not refused')
        service = self.proxy(ValidateConfigurationRequest(scene=scene)).result
        self.assertEqual(service.status, ConfigurationResult.INVALID_INPUT)
        self.assertIn('duplicated', service.message)

    def test_objects_are_counted_in_the_order_sent(self):
        # The assembler orders objects by id; objects[2] must be the third object sent.
        scene = scenes.scene([scenes.obj('zz_cube', 'cube_20cm', [((-5.0, 0.0, 0.1), 1.0)]),
                              scenes.obj('yy_cube', 'cube_20cm', [((-5.0, 1.0, 0.1), 1.0)]),
                              scenes.obj('', 'cube_20cm', [((-5.0, 2.0, 0.1), 1.0)])])

        def publish():
            scene.header.stamp = rospy.Time.now()
            self.scene_pub.publish(scene)

        result = publish_until(publish, self.results,
                               rejected(ConfigurationResult.INVALID_INPUT, 'objects[2]', 'object_id', 'empty'),
                               attempts=int(WAIT_SEC))
        self.assertIsNotNone(result, 'no rejection naming objects[2]: %s' %
                             [r.message for r in self.results.messages[-3:]])

    def test_nul_byte_in_an_id_is_escaped(self):
        request = ValidateConfigurationRequest(scene=scenes.stack())
        request.scene.objects[1].object_id = 'cube\x00_1'
        result = self.proxy(request).result
        self.assertEqual(result.status, ConfigurationResult.INVALID_INPUT, result.message)
        self.assertNotIn('\x00', result.message)
        self.assertIn('cube\\x00_1', result.message)
        self.assertIn('control character', result.message)  # the text goes on past the NUL

    def test_log_probability_where_p_overflows(self):
        cube = scenes.obj('huge_p', 'cube_20cm', [((-7.0, 0.0, 0.1), 1e300)], frame='map')
        cube2 = scenes.obj('huge_p2', 'cube_20cm', [((-7.0, 1.0, 0.1), 1e300)], frame='map')
        tiny = scenes.obj('tiny_p', 'cube_20cm', [((-7.0, 2.0, 0.1), 1e-300)], frame='map')
        result = self.proxy(ValidateConfigurationRequest(scene=scenes.scene([cube, cube2]), return_trace=True)).result
        self.assertEqual(result.status, ConfigurationResult.SUCCESS, result.message)
        self.assertTrue(math.isinf(result.probability))
        self.assertAlmostEqual(result.log_probability, 600 * math.log(10.0), places=6)
        # Two separate cubes, two clusters: each trace entry is one cube's p = 1e300.
        self.assertAlmostEqual(result.trace[-1].log_probability, 300 * math.log(10.0), places=6)
        result = self.proxy(ValidateConfigurationRequest(scene=scenes.scene([tiny, tiny]))).result
        self.assertEqual(result.status, ConfigurationResult.INVALID_INPUT)  # duplicate ids
        tiny2 = scenes.obj('tiny_p2', 'cube_20cm', [((-7.0, 3.0, 0.1), 1e-300)], frame='map')
        result = self.proxy(ValidateConfigurationRequest(scene=scenes.scene([tiny, tiny2]))).result
        self.assertEqual(result.status, ConfigurationResult.SUCCESS, result.message)
        self.assertEqual(result.probability, 0.0)
        self.assertAlmostEqual(result.log_probability, -600 * math.log(10.0), places=6)

    def test_z_messages_dropped_by_a_full_queue_are_counted(self):
        # object_queue_size is 2: a burst overflows it, and the losses used to show nowhere.
        def counters(array):
            received = diagnostic_value(array, 'input', 'inputs received')
            lost = diagnostic_value(array, 'input', 'messages lost before read (header.seq gaps)')
            return None if received is None or lost is None else (int(received), int(lost))

        def latest_counters():
            return self.diagnostics.wait(lambda a: counters(a) is not None, WAIT_SEC)

        self.good_topics_give_the_stack()
        time.sleep(1.5)
        before = counters(latest_counters())
        cube = scenes.stack().objects[0]
        cube.header.frame_id = 'map'
        sent = 500
        for _ in range(sent):
            cube.header.stamp = rospy.Time.now()
            self.object_pubs[0].publish(cube)
        # Every message sent is either read or counted as lost.
        deadline = time.time() + WAIT_SEC
        now = before
        while time.time() < deadline:
            array = self.diagnostics.wait(lambda a: counters(a) is not None and counters(a) != now, 2.0)
            if array is not None:
                now = counters(array)
                if now[0] - before[0] + now[1] - before[1] >= sent:
                    break
        received, lost = now[0] - before[0], now[1] - before[1]
        self.assertGreater(lost, 0, 'no loss counted (received %d of %d)' % (received, sent))
        self.assertEqual(received + lost, sent, 'received %d + lost %d != sent %d' % (received, lost, sent))
        self.node_alive()


if __name__ == '__main__':
    rostest.rosrun('physics_mapper', 'bad_inputs_topics', BadInputsTopicsTest)
