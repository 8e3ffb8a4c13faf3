#!/usr/bin/python3
"""rostest: looped fast replay must not stop the topic searches.

The bag (14.6 s) loops every 1.5 s of wall time at 10x, and the simulated clock jumps back to its
start each time. The rate limiter deferred the next search by the whole jump and its one-shot
timer never fired before the next jump: 20 results in the first 5 s, then none, and the
diagnostics froze. Every window of `window_sec` wall seconds must now bring results and
diagnostics from the node.
"""
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray

from physics_mapper.msg import ConfigurationResult

NODE = '/physics_mapper'


class Counter(object):
    def __init__(self, topic, msg_type, accept=lambda msg: True):
        self.count = 0
        self.lock = threading.Lock()
        self.accept = accept
        self.subscriber = rospy.Subscriber(topic, msg_type, self.callback, queue_size=100)

    def callback(self, msg):
        if self.accept(msg):
            with self.lock:
                self.count += 1

    def value(self):
        with self.lock:
            return self.count


def ours(array):
    return any(s.name.startswith('physics_mapper') for s in array.status)


class ReplayLoopTest(unittest.TestCase):
    def test_results_and_diagnostics_keep_coming(self):
        rospy.init_node('replay_loop_test')
        windows = rospy.get_param('~windows', 4)
        window_sec = rospy.get_param('~window_sec', 5.0)
        results = Counter(NODE + '/result', ConfigurationResult,
                          lambda r: r.status == ConfigurationResult.SUCCESS and len(r.object_ids) == 3)
        diagnostics = Counter('/diagnostics', DiagnosticArray, ours)
        deadline = time.time() + 30.0
        while results.value() == 0 and time.time() < deadline:
            time.sleep(0.1)
        self.assertGreater(results.value(), 0, 'no result at all from the replay')
        counts = []
        for _ in range(windows):
            r0, d0 = results.value(), diagnostics.value()
            time.sleep(window_sec)  # wall time: the simulated clock loops several times meanwhile
            counts.append((results.value() - r0, diagnostics.value() - d0))
        rospy.loginfo('replay_loop: (results, diagnostics) per %.0f s window: %s', window_sec, counts)
        print('replay_loop: (results, diagnostics) per window: %s' % counts)
        for k, (r, d) in enumerate(counts):
            self.assertGreater(r, 0, 'no result in window %d of %s' % (k, counts))
            self.assertGreater(d, 0, 'no diagnostics in window %d of %s' % (k, counts))


if __name__ == '__main__':
    rostest.rosrun('physics_mapper', 'replay_loop', ReplayLoopTest)
