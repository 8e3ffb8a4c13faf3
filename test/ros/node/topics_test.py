#!/usr/bin/python3
"""rostest: physics_mapper_node driven through its topics only.

Hypotheses go in on the per-object topics and on ~scene_hypotheses (in a camera frame); the
test reads ~result, ~map_markers, ~hypothesis_markers, the selected frames on tf and
/diagnostics. Inputs are republished until the expected result arrives, as a perception
pipeline keeps publishing, so that no assertion depends on timing.
"""
import math
import threading
import unittest

import rospy
import rostest
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from visualization_msgs.msg import Marker, MarkerArray

import scenes
from physics_mapper.msg import ConfigurationResult, ObjectHypotheses, SceneHypotheses
from physics_mapper.srv import ValidateConfiguration, ValidateConfigurationRequest

NODE = '/physics_mapper'
WAIT_SEC = 60.0


class Latest(object):
    """Keeps every message of a topic; wait() returns the first one satisfying a predicate."""

    def __init__(self, topic, msg_type):
        self.messages = []
        self.condition = threading.Condition()
        self.subscriber = rospy.Subscriber(topic, msg_type, self.callback, queue_size=50)

    def callback(self, msg):
        with self.condition:
            self.messages.append(msg)
            self.condition.notify_all()

    def find(self, predicate):
        with self.condition:
            for msg in reversed(self.messages):
                if predicate(msg):
                    return msg
        return None

    def wait(self, predicate, timeout=1.0):
        deadline = rospy.get_time() + timeout
        with self.condition:
            while not rospy.is_shutdown():
                for msg in reversed(self.messages):
                    if predicate(msg):
                        return msg
                remaining = deadline - rospy.get_time()
                if remaining <= 0:
                    return None
                self.condition.wait(min(remaining, 0.1))
        return None


def publish_until(publish, latest, predicate, attempts=int(WAIT_SEC)):
    """Publishes, waits up to a second for a matching message; repeats."""
    for _ in range(attempts):
        publish()
        msg = latest.wait(predicate, timeout=1.0)
        if msg is not None:
            return msg
    return None


def has_ids(ids, status=ConfigurationResult.SUCCESS):
    return lambda r: r.status == status and set(ids) <= set(r.object_ids)


class TopicsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('topics_test')
        cls.tf_buffer = tf2_ros.Buffer()
        cls.tf_listener = tf2_ros.TransformListener(cls.tf_buffer)
        cls.results = Latest(NODE + '/result', ConfigurationResult)
        cls.map_markers = Latest(NODE + '/map_markers', MarkerArray)
        cls.hypothesis_markers = Latest(NODE + '/hypothesis_markers', MarkerArray)
        cls.diagnostics = Latest('/diagnostics', DiagnosticArray)
        cls.object_pubs = [rospy.Publisher('/perception/cube_%d' % i, ObjectHypotheses, queue_size=5)
                           for i in range(3)]
        cls.scene_pub = rospy.Publisher(NODE + '/scene_hypotheses', SceneHypotheses, queue_size=5)

    def test_1_per_object_topics_give_result_markers_and_tf(self):
        stack = scenes.stack()

        def publish():
            for pub, o in zip(self.object_pubs, stack.objects):
                o.header.frame_id = 'map'
                o.header.stamp = rospy.Time.now()
                pub.publish(o)

        ids = ['cube_0', 'cube_1', 'cube_2']
        result = publish_until(publish, self.results, has_ids(ids))
        self.assertIsNotNone(result, 'no SUCCESS result with %s' % ids)
        index = {object_id: k for k, object_id in enumerate(result.object_ids)}
        self.assertEqual([result.selected[index[i]] for i in ids], scenes.STACK_SELECTED, result.message)
        self.assertEqual(result.header.frame_id, 'map')

        # Map markers: DELETEALL first, then each cube in its model colour and a label.
        markers = self.map_markers.wait(lambda a: any(m.ns == 'cube_2' for m in a.markers), WAIT_SEC)
        self.assertIsNotNone(markers)
        self.assertEqual(markers.markers[0].action, Marker.DELETEALL)
        by_key = {(m.ns, m.id): m for m in markers.markers[1:]}
        for object_id, z in zip(ids, (0.1, 0.3, 0.5)):
            cube = by_key[(object_id, 0)]
            self.assertEqual(cube.type, Marker.CUBE)
            self.assertAlmostEqual(cube.pose.position.z, z, places=6)
            self.assertAlmostEqual(cube.scale.x, 0.2)
            self.assertAlmostEqual(cube.color.b, 0.9, places=5)  # cube_20cm's colour
            self.assertIn(object_id, by_key[(object_id + '/label', 0)].text)

        # Hypothesis markers: all 2 + 3 + 3 hypotheses, translucent.
        hypotheses = self.hypothesis_markers.wait(
            lambda a: sum(1 for m in a.markers if m.ns.startswith('cube_')) == 8, WAIT_SEC)
        self.assertIsNotNone(hypotheses)
        self.assertEqual(hypotheses.markers[0].action, Marker.DELETEALL)
        for m in hypotheses.markers[1:]:
            self.assertLess(m.color.a, 0.5)

        # tf: world_frame -> object_id at the selected pose, stamped at or after the input stamp.
        # Not looked up at the result's own stamp: the scene's stamp is its newest object's, so
        # when cube_2 of the first round arrives before cube_1 (separate topics, no order), the
        # search of cube_0 and cube_2 alone sends cube_2's fallback (0.55) at the same stamp as
        # the full search after it, whose pose then goes out at a later stamp (test_8).
        deadline = rospy.Time.now() + rospy.Duration(WAIT_SEC)
        while True:
            transform = self.tf_buffer.lookup_transform('map', 'cube_2', rospy.Time(0), rospy.Duration(WAIT_SEC))
            if abs(transform.transform.translation.z - 0.5) < 1e-6 or rospy.Time.now() > deadline:
                break
            rospy.sleep(0.05)
        self.assertGreaterEqual(transform.header.stamp, result.header.stamp)
        self.assertAlmostEqual(transform.transform.translation.z, 0.5, places=6)
        self.assertAlmostEqual(transform.transform.translation.x, 0.0, places=6)

    def test_2_scene_in_camera_frame_is_transformed(self):
        # A second stack at map x = 3, given in the camera frame: p_camera = (y, 0.5 - x, z - 1)
        # and the orientation yawed by -90 degrees (see topics.test).
        self.tf_buffer.lookup_transform('map', 'camera', rospy.Time(0), rospy.Duration(WAIT_SEC))
        scene = scenes.stack(frame='camera', offset=(3.0, 0.0, 0.0))
        s = math.sqrt(0.5)
        for o in scene.objects:
            o.object_id = 'cam_' + o.object_id
            for h in o.hypotheses:
                x, y, z = h.pose.position.x, h.pose.position.y, h.pose.position.z
                h.pose.position.x, h.pose.position.y, h.pose.position.z = y, 0.5 - x, z - 1.0
                h.pose.orientation.z, h.pose.orientation.w = -s, s

        def publish():
            scene.header.stamp = rospy.Time.now()
            self.scene_pub.publish(scene)

        ids = ['cam_cube_0', 'cam_cube_1', 'cam_cube_2']
        result = publish_until(publish, self.results, has_ids(ids))
        self.assertIsNotNone(result, 'no SUCCESS result with %s' % ids)
        index = {object_id: k for k, object_id in enumerate(result.object_ids)}
        self.assertEqual([result.selected[index[i]] for i in ids], scenes.STACK_SELECTED, result.message)
        for object_id, z in zip(ids, (0.1, 0.3, 0.5)):
            p = result.poses[index[object_id]]
            self.assertAlmostEqual(p.position.x, 3.0, places=6)
            self.assertAlmostEqual(p.position.y, 0.0, places=6)
            self.assertAlmostEqual(p.position.z, z, places=6)
            self.assertAlmostEqual(abs(p.orientation.w), 1.0, places=6)
        transform = self.tf_buffer.lookup_transform('map', 'cam_cube_1', result.header.stamp,
                                                    rospy.Duration(WAIT_SEC))
        self.assertAlmostEqual(transform.transform.translation.x, 3.0, places=6)
        self.assertAlmostEqual(transform.transform.translation.z, 0.3, places=6)

    def test_3_stale_hypotheses_are_dropped(self):
        fresh = scenes.obj('fresh_cube', 'cube_20cm', [((-3.0, 0.0, 0.1), 1.0)], frame='map')
        stale = scenes.obj('stale_cube', 'cube_20cm', [((-3.0, 2.0, 0.1), 1.0)], frame='map')
        scene = scenes.scene([fresh, stale])

        def publish():
            now = rospy.Time.now()
            fresh.header.stamp = now
            stale.header.stamp = now - rospy.Duration(1000.0)  # beyond max_hypothesis_age_sec
            scene.header.stamp = now
            self.scene_pub.publish(scene)

        result = publish_until(publish, self.results, has_ids(['fresh_cube']))
        self.assertIsNotNone(result)
        self.assertNotIn('stale_cube', result.object_ids)

    def test_4_diagnostics(self):
        # Arrays published before the tests above ran do not report them: wait for one that
        # reports a search and test_3's stale array.
        def value(status, key):
            return next((kv.value for kv in status.values if kv.key == key), None)

        def ours(array):
            return (any(s.name.endswith(': search') and s.hardware_id == 'none' and value(s, 'last status')
                        for s in array.status) and
                    any(s.name.endswith(': input') and int(value(s, 'hypothesis arrays dropped as stale') or 0) >= 1
                        for s in array.status))

        array = self.diagnostics.wait(ours, WAIT_SEC)
        self.assertIsNotNone(array, '%d arrays, none reports a search' % len(self.diagnostics.messages))
        by_name = {s.name.split(': ', 1)[-1]: s for s in array.status}
        self.assertIn('input', by_name)
        # expected_input_rate_hz is 1000 Hz in topics.yaml, far above the test's inputs.
        self.assertIn('input rate', by_name)
        self.assertIn(by_name['input rate'].level, (DiagnosticStatus.WARN, DiagnosticStatus.ERROR),
                      by_name['input rate'].message)
        inputs = {kv.key: kv.value for kv in by_name['input'].values}
        self.assertIn('inputs skipped (superseded, latest wins)', inputs)
        self.assertGreaterEqual(int(inputs['inputs received']), 3)
        self.assertGreaterEqual(int(inputs['hypothesis arrays dropped as stale']), 1)  # test_3's
        search = {kv.key: kv.value for kv in by_name['search'].values}
        self.assertEqual(search['last status'], 'SUCCESS')
        self.assertGreater(int(search['configurations tested']), 0)

    def test_5_service_without_objects_uses_the_topics(self):
        # An empty request searches the scene assembled from the topics (tests 1-3), plus the
        # request's static objects.
        rospy.wait_for_service(NODE + '/validate_configuration', timeout=WAIT_SEC)
        proxy = rospy.ServiceProxy(NODE + '/validate_configuration', ValidateConfiguration)
        request = ValidateConfigurationRequest(publish=True)
        request.scene.header.frame_id = 'map'
        request.scene.static_objects = [scenes.static('far_block', 'cube_20cm', (10.0, 0.0, 0.1))]
        result = proxy(request).result
        self.assertEqual(result.status, ConfigurationResult.SUCCESS, result.message)
        for object_id in ('cube_0', 'cube_1', 'cube_2', 'cam_cube_0', 'fresh_cube'):
            self.assertIn(object_id, result.object_ids)
        self.assertNotIn('stale_cube', result.object_ids)
        markers = self.map_markers.wait(lambda a: any(m.ns == 'static/far_block' for m in a.markers), WAIT_SEC)
        self.assertIsNotNone(markers)

    def test_6_bad_topic_input_keeps_the_previous_array(self):
        # A NaN on cube_1's topic is rejected and reported; cube_1's last good array (test_1)
        # stays in the assembled scene, so the next search still finds the stack.
        bad = scenes.stack().objects[1]
        bad.header.frame_id = 'map'
        bad.hypotheses[0].pose.position.z = float('nan')

        sent = []

        def publish_bad():
            bad.header.stamp = rospy.Time.now()
            sent.append(bad.header.stamp)
            self.object_pubs[1].publish(bad)

        rejected = publish_until(publish_bad, self.results,
                                 lambda r: r.status == ConfigurationResult.INVALID_INPUT and 'rejected' in r.message)
        self.assertIsNotNone(rejected)
        self.assertIn("'cube_1'", rejected.message)
        self.assertIn('hypothesis 0', rejected.message)
        self.assertIn('position.z', rejected.message)
        # Stamped with the rejected input's stamp, in world_frame.
        self.assertIn(rejected.header.stamp, sent)
        self.assertEqual(rejected.header.frame_id, 'map')

        good = scenes.stack().objects[0]
        good.header.frame_id = 'map'

        def publish_good():
            good.header.stamp = rospy.Time.now()
            self.object_pubs[0].publish(good)

        after = rejected.header.stamp
        result = publish_until(publish_good, self.results,
                               lambda r: r.header.stamp > after and has_ids(['cube_0', 'cube_1', 'cube_2'])(r))
        self.assertIsNotNone(result)
        index = {object_id: k for k, object_id in enumerate(result.object_ids)}
        self.assertEqual(result.selected[index['cube_1']], scenes.STACK_SELECTED[1])
        self.assertAlmostEqual(result.poses[index['cube_1']].position.z, 0.3, places=6)

    def test_7_arrays_only_the_core_rejects_do_not_block_later_searches(self):
        # These pass the message checks and failed only inside the search (or at its tf lookup):
        # stored, they made every later search fail until they aged out.
        def too_light(o):
            o.mass = 1e-7  # below the core's 1e-6 kg

        def named_ground(o):
            o.object_id = 'ground'

        def named_as_its_frame(o):
            o.object_id = o.header.frame_id = 'cube_2_frame'

        stack = scenes.stack()
        for o in stack.objects:
            o.header.frame_id = 'map'

        def publish(indices):
            def send():
                for i in indices:
                    stack.objects[i].header.stamp = rospy.Time.now()
                    self.object_pubs[i].publish(stack.objects[i])
            return send

        ids = ['cube_0', 'cube_1', 'cube_2']
        for spoil, words in ((too_light, ["'cube_2'", 'mass']), (named_ground, ["'ground'", 'reserved']),
                             (named_as_its_frame, ["'cube_2_frame'", 'second parent'])):
            fresh = publish_until(publish([0, 1, 2]), self.results, has_ids(ids))
            self.assertIsNotNone(fresh)
            bad = scenes.stack().objects[2]
            bad.header.frame_id = 'map'
            spoil(bad)

            def publish_bad():
                bad.header.stamp = rospy.Time.now()
                self.object_pubs[2].publish(bad)

            rejected = publish_until(publish_bad, self.results, lambda r: r.status == ConfigurationResult.INVALID_INPUT
                                     and 'rejected' in r.message and all(w in r.message for w in words))
            self.assertIsNotNone(rejected, words)
            # Only cube_0 and cube_1 are published now: cube_2's last good array must stay.
            after = rejected.header.stamp
            result = publish_until(publish([0, 1]), self.results,
                                   lambda r: r.header.stamp > after and has_ids(ids)(r))
            self.assertIsNotNone(result, 'no search succeeded after the rejected %s' % words)
            self.assertNotIn('ground', result.object_ids)
            self.assertNotIn('cube_2_frame', result.object_ids)
            index = {object_id: k for k, object_id in enumerate(result.object_ids)}
            self.assertAlmostEqual(result.poses[index['cube_2']].position.z, 0.5, places=6)

    def test_8_a_new_pose_at_a_repeated_stamp_reaches_tf(self):
        # Two searches of the same stamp: tf2 drops a repeated stamp, so the second pose goes out
        # 1 us later (this Python listener sees stamps through a double) and the frame does not
        # stay at the first one.
        rospy.wait_for_service(NODE + '/validate_configuration', timeout=WAIT_SEC)
        proxy = rospy.ServiceProxy(NODE + '/validate_configuration', ValidateConfiguration)
        stamp = rospy.Time.now()
        for y in (0.0, 0.5):
            cube = scenes.obj('tf_repeat_cube', 'cube_20cm', [((-6.0, y, 0.1), 1.0)], frame='map')
            request = ValidateConfigurationRequest(scene=scenes.scene([cube]), publish=True)
            request.scene.header.stamp = stamp
            result = proxy(request).result
            self.assertEqual(result.status, ConfigurationResult.SUCCESS, result.message)
            self.assertEqual(result.header.stamp, stamp)
        deadline = rospy.get_time() + WAIT_SEC
        y = None
        while rospy.get_time() < deadline:
            try:
                transform = self.tf_buffer.lookup_transform('map', 'tf_repeat_cube', rospy.Time(0))
                y = transform.transform.translation.y
                if abs(y - 0.5) < 1e-9:
                    break
            except tf2_ros.TransformException:
                pass
            rospy.sleep(0.1)
        self.assertIsNotNone(y, 'no tf frame tf_repeat_cube')
        self.assertAlmostEqual(y, 0.5, places=9)
        self.assertGreater(transform.header.stamp, stamp)  # 1 us, as far as a double shows it


if __name__ == '__main__':
    rostest.rosrun('physics_mapper', 'topics', TopicsTest)
