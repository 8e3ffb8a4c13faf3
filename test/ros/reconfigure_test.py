#!/usr/bin/python3
"""rostest: dynamic_reconfigure of physics_mapper_node through the Python client.

A value the node refuses comes back in the reply as the value in force, and the warning on
/rosout names the parameter that was set with its value; a value the node accepts at start-up
(time_budget_sec 1000) is not clamped; a value beyond the range is clamped by dynamic_reconfigure
and the node says so.
"""
import threading
import time
import unittest

import dynamic_reconfigure.client
import rospy
import rostest
from rosgraph_msgs.msg import Log

NODE = '/physics_mapper'


class ReconfigureTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('reconfigure_test')
        cls.logs = []
        cls.condition = threading.Condition()
        rospy.Subscriber('/rosout', Log, cls.on_log, queue_size=100)
        cls.client = dynamic_reconfigure.client.Client(NODE, timeout=30.0)

    @classmethod
    def on_log(cls, msg):
        if msg.name == NODE:
            with cls.condition:
                cls.logs.append(msg)
                cls.condition.notify_all()

    def wait_log(self, level, *texts):
        deadline = time.time() + 10.0
        with self.condition:
            while time.time() < deadline:
                for msg in self.logs:
                    if msg.level == level and all(t in msg.msg for t in texts):
                        return msg
                self.condition.wait(0.1)
        return None

    def test_a_refused_value_is_handed_back_and_named(self):
        before = self.client.get_configuration(timeout=10.0)
        self.assertEqual(before['settle_time_sec'], 0.5)
        # Below the 2 ms integration step: refused by the node's checks.
        reply = self.client.update_configuration({'settle_time_sec': 0.001})
        self.assertEqual(reply['settle_time_sec'], 0.5)
        warning = self.wait_log(Log.WARN, 'refused', 'settle_time_sec = 0.001', 'kept settle_time_sec = 0.5')
        self.assertIsNotNone(warning, 'no warning naming settle_time_sec = 0.001: %s' % [m.msg for m in self.logs])
        # The published configuration (what rqt_reconfigure and dynparam get show) is the same.
        self.assertEqual(self.client.get_configuration(timeout=10.0)['settle_time_sec'], 0.5)

    def test_b_a_budget_the_node_accepts_is_not_clamped(self):
        reply = self.client.update_configuration({'time_budget_sec': 1000.0})
        self.assertEqual(reply['time_budget_sec'], 1000.0)
        self.assertIsNotNone(self.wait_log(Log.INFO, 'reconfigured', 'time_budget_sec = 1000'))

    def test_c_a_clamped_value_is_said(self):
        reply = self.client.update_configuration({'time_budget_sec': 5000.0})
        self.assertEqual(reply['time_budget_sec'], 3600.0)
        warning = self.wait_log(Log.WARN, 'time_budget_sec = 3600', 'clamps a value beyond it')
        self.assertIsNotNone(warning, 'no warning about the clamp: %s' % [m.msg for m in self.logs])
        self.client.update_configuration({'time_budget_sec': 1.0})


if __name__ == '__main__':
    rostest.rosrun('physics_mapper', 'reconfigure', ReconfigureTest)
