#!/usr/bin/python3
"""rostest: `sync: stamp` runs one search per perception cycle.

Each cycle publishes the stack's three cubes on their three topics with one stamp (the last
cube 5 ms after the first, within the 10 ms slop), in a different order per cycle; a late
repeat of one cube with an old stamp follows. Exactly one result per cycle stamp must appear,
each with all three cubes, and no other.
"""
import threading
import time
import unittest

import rospy
import rostest

import scenes
from physics_mapper.msg import ConfigurationResult, ObjectHypotheses

NODE = '/physics_mapper'
CYCLES = 6
IDS = ['cube_0', 'cube_1', 'cube_2']


class SyncStampTest(unittest.TestCase):
    def test_one_search_per_cycle(self):
        rospy.init_node('sync_stamp_test')
        results = []
        lock = threading.Lock()

        def on_result(msg):
            with lock:
                results.append(msg)

        rospy.Subscriber(NODE + '/result', ConfigurationResult, on_result, queue_size=100)
        pubs = [rospy.Publisher('/perception/cube_%d' % i, ObjectHypotheses, queue_size=10) for i in range(3)]
        deadline = time.time() + 30.0
        while any(p.get_num_connections() == 0 for p in pubs) and time.time() < deadline:
            time.sleep(0.05)
        time.sleep(0.5)

        stack = scenes.stack()
        stamps = []
        orders = [(0, 1, 2), (2, 1, 0), (1, 0, 2), (0, 2, 1), (2, 0, 1), (1, 2, 0)]
        for cycle in range(CYCLES):
            stamp = rospy.Time.now()
            stamps.append(stamp)
            for k, i in enumerate(orders[cycle % len(orders)]):
                o = stack.objects[i]
                o.header.frame_id = 'map'
                o.header.stamp = stamp + rospy.Duration(0.0025 * k)
                pubs[i].publish(o)
                time.sleep(0.02)
            if cycle > 0:
                late = stack.objects[0]
                late.header.stamp = stamps[cycle - 1]  # a repeat of the previous cycle
                pubs[0].publish(late)
            time.sleep(0.6)
        time.sleep(2.0)

        with lock:
            got = list(results)
        rospy.loginfo('results: %s', [(r.header.stamp.to_sec(), len(r.object_ids)) for r in got])
        self.assertEqual(len(got), CYCLES, [(r.header.stamp.to_sec(), list(r.object_ids), r.message) for r in got])
        for stamp, result in zip(stamps, got):
            self.assertAlmostEqual(result.header.stamp.to_sec(), stamp.to_sec() + 0.005, places=4)
            self.assertEqual(sorted(result.object_ids), IDS)
            self.assertEqual(result.status, ConfigurationResult.SUCCESS, result.message)


if __name__ == '__main__':
    rostest.rosrun('physics_mapper', 'sync_stamp', SyncStampTest)
