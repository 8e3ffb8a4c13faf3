#!/usr/bin/python3
"""rostest: a second publisher on the node's ~result (as `rosbag play` of a bag recorded while
the node ran) gets one warning from the node naming the topic and the publisher, and only then."""
import threading
import time
import unittest

import rospy
import rostest
from rosgraph_msgs.msg import Log

from physics_mapper.msg import ConfigurationResult

NODE = '/physics_mapper'
TOPIC = NODE + '/result'
#: The node polls the master every 2 s (OutputPublisherWatch::kPollPeriodSec).
POLL_SEC = 2.0


class Warnings(object):
    """The node's WARN lines on /rosout that mention TOPIC."""

    def __init__(self):
        self.lock = threading.Lock()
        self.lines = []
        self.subscriber = rospy.Subscriber('/rosout', Log, self.callback, queue_size=100)

    def callback(self, msg):
        if msg.name == NODE and msg.level == Log.WARN and TOPIC in msg.msg:
            with self.lock:
                self.lines.append(msg.msg)

    def count(self):
        with self.lock:
            return list(self.lines)


class OutputPublishers(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('output_publishers_test')
        rospy.wait_for_service(NODE + '/validate_configuration', timeout=60.0)

    def test_second_publisher_is_warned_once(self):
        warnings = Warnings()
        time.sleep(3 * POLL_SEC)
        self.assertEqual(warnings.count(), [], 'the node alone on its outputs')
        publisher = rospy.Publisher(TOPIC, ConfigurationResult, queue_size=1, latch=True)
        deadline = time.time() + 10 * POLL_SEC
        while not warnings.count() and time.time() < deadline:
            time.sleep(0.1)
        lines = warnings.count()
        self.assertEqual(len(lines), 1, 'no warning within %.0f s' % (10 * POLL_SEC))
        self.assertIn(rospy.get_name(), lines[0])
        time.sleep(3 * POLL_SEC)
        self.assertEqual(len(warnings.count()), 1, 'warned once: %s' % warnings.count())
        publisher.unregister()


if __name__ == '__main__':
    rostest.rosrun('physics_mapper', 'output_publishers', OutputPublishers)
