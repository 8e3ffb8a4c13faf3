#!/usr/bin/python3
"""rostest: dynamic_reconfigure of physics_mapper_node through the Python client.

A value the node refuses comes back in the reply as the value in force, and the warning on
/rosout names the parameter that was set with its value; a value the node accepts at start-up
(time_budget_sec 1000) is not clamped; a value beyond the range is clamped by dynamic_reconfigure
and the node says so. jitter_bound can be switched off and on, and the next search obeys it.
"""
import threading
import time
import unittest

import dynamic_reconfigure.client
import rospy
import rostest
from rosgraph_msgs.msg import Log

from physics_mapper.msg import SearchNode
from physics_mapper.srv import ValidateConfiguration, ValidateConfigurationRequest

import scenes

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

    def outcomes(self):
        """Trace outcomes (configuration code -> outcome) of a two-cube stack whose second
        hypotheses hover 5 and 10 mm above their supports: valid, but jittering more than C_11,
        which rests exactly and is tested first (so the bound stops their settles)."""
        stack = scenes.scene([
            scenes.obj('bottom', 'cube_20cm', [((0.0, 0.0, 0.1), 0.6), ((0.0, 0.0, 0.105), 0.4)]),
            scenes.obj('top', 'cube_20cm', [((0.0, 0.0, 0.3), 0.6), ((0.0, 0.0, 0.31), 0.4)]),
        ])
        rospy.wait_for_service(NODE + '/validate_configuration', 30.0)
        proxy = rospy.ServiceProxy(NODE + '/validate_configuration', ValidateConfiguration)
        result = proxy(ValidateConfigurationRequest(scene=stack, return_trace=True)).result
        self.assertTrue(result.valid, result.message)
        self.assertEqual(list(result.selected), [0, 0])
        return {tuple(n.ranks): n.outcome for n in result.trace}

    def test_d_jitter_bound_is_switched_live(self):
        self.assertTrue(self.client.get_configuration(timeout=10.0)['jitter_bound'])
        bounded = self.outcomes()
        self.assertEqual(bounded[(0, 1)], SearchNode.BOUNDED, bounded)
        reply = self.client.update_configuration({'jitter_bound': False})
        self.assertFalse(reply['jitter_bound'])
        self.assertIsNotNone(self.wait_log(Log.INFO, 'reconfigured', 'jitter_bound = false'))
        full = self.outcomes()
        self.assertNotIn(SearchNode.BOUNDED, full.values(), full)
        self.assertEqual(full[(0, 1)], SearchNode.VALID, full)
        self.assertEqual(full[(1, 1)], SearchNode.VALID, full)
        self.assertTrue(self.client.update_configuration({'jitter_bound': True})['jitter_bound'])
        self.assertEqual(self.outcomes()[(0, 1)], SearchNode.BOUNDED)


if __name__ == '__main__':
    rostest.rosrun('physics_mapper', 'reconfigure', ReconfigureTest)
