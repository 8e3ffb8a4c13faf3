#!/usr/bin/python3
"""rostest: prefer_previous through ~scene_hypotheses, ~result and /diagnostics.

Cycle 1: one cube, resting at x = 0.5 only. Cycle 2: resting at x = 0 (more probable, less
jitter: min_jitter's choice) or hovering 3 mm at x = 0.5: the previous map is kept (index 1).
Cycle 3: only x = 1.0: the selection changes. Diagnostics: 1 kept, 1 change over 3 maps.
"""
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray

import scenes
from physics_mapper.msg import ConfigurationResult, SceneHypotheses

NODE = '/physics_mapper'


class HysteresisTest(unittest.TestCase):
    def test_previous_selection_is_kept(self):
        rospy.init_node('hysteresis_test')
        results, diagnostics = [], []
        condition = threading.Condition()

        def keep(store):
            def callback(msg):
                with condition:
                    store.append(msg)
                    condition.notify_all()
            return callback

        rospy.Subscriber(NODE + '/result', ConfigurationResult, keep(results), queue_size=10)
        rospy.Subscriber('/diagnostics', DiagnosticArray, keep(diagnostics), queue_size=10)
        pub = rospy.Publisher(NODE + '/scene_hypotheses', SceneHypotheses, queue_size=5)
        deadline = time.time() + 30.0
        while pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.05)

        def cycle(hypotheses):
            count = len(results)
            scene = scenes.scene([scenes.obj('cube', 'cube_20cm', hypotheses)])
            scene.header.stamp = rospy.Time.now()
            pub.publish(scene)
            with condition:
                condition.wait_for(lambda: len(results) > count, 20.0)
            self.assertGreater(len(results), count, 'no result')
            result = results[-1]
            self.assertEqual(result.status, ConfigurationResult.SUCCESS, result.message)
            return result

        first = cycle([((0.5, 0.0, 0.1), 1.0)])
        self.assertAlmostEqual(first.poses[0].position.x, 0.5)
        kept = cycle([((0.0, 0.0, 0.1), 0.6), ((0.5, 0.0, 0.103), 0.4)])
        self.assertEqual(list(kept.selected), [1], kept.message)
        self.assertIn('prefer_previous', kept.message)
        moved = cycle([((1.0, 0.0, 0.1), 1.0)])
        self.assertAlmostEqual(moved.poses[0].position.x, 1.0)

        def search_values():
            with condition:
                for array in reversed(diagnostics):
                    for status in array.status:
                        if status.name.endswith(': search'):
                            return {v.key: v.value for v in status.values}
            return {}

        deadline = time.time() + 10.0
        values = {}
        while time.time() < deadline:
            values = search_values()
            if values.get('live valid maps') == '3':
                break
            time.sleep(0.1)
        self.assertEqual(values.get('live valid maps'), '3', values)
        self.assertEqual(values.get('previous selection kept (prefer_previous)'), '1', values)
        self.assertEqual(values.get('selection changes (an object moved more than prefer_previous_distance_m)'), '1',
                         values)


if __name__ == '__main__':
    rostest.rosrun('physics_mapper', 'hysteresis', HysteresisTest)
