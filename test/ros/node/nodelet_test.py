#!/usr/bin/python3
"""rostest: physics_mapper/PhysicsMapperNodelet in a manager answers the service and searches
topic input, under the same names as the node."""
import threading
import time
import unittest

import rosnode
import rospy
import rostest

import scenes
from physics_mapper.msg import ConfigurationResult, SceneHypotheses
from physics_mapper.srv import ValidateConfiguration, ValidateConfigurationRequest

NODE = '/physics_mapper'


class NodeletTest(unittest.TestCase):
    def test_the_nodelet_searches(self):
        rospy.init_node('nodelet_test')
        results = []
        condition = threading.Condition()

        def on_result(msg):
            with condition:
                results.append(msg)
                condition.notify_all()

        rospy.Subscriber(NODE + '/result', ConfigurationResult, on_result, queue_size=10)
        rospy.wait_for_service(NODE + '/validate_configuration', 60.0)
        # The service is served by the manager's process: no physics_mapper_node is running.
        self.assertIn('/physics_mapper_manager', rosnode.get_node_names())
        proxy = rospy.ServiceProxy(NODE + '/validate_configuration', ValidateConfiguration)
        result = proxy(ValidateConfigurationRequest(scene=scenes.stack())).result
        self.assertEqual(result.status, ConfigurationResult.SUCCESS, result.message)
        self.assertEqual(list(result.selected), scenes.STACK_SELECTED)

        pub = rospy.Publisher(NODE + '/scene_hypotheses', SceneHypotheses, queue_size=1)
        deadline = time.time() + 30.0
        while pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.05)
        scene = scenes.pyramid()
        scene.header.stamp = rospy.Time.now()
        pub.publish(scene)
        with condition:
            condition.wait_for(lambda: results, 20.0)
        self.assertTrue(results, 'no result on ~result')
        self.assertEqual(results[-1].status, ConfigurationResult.SUCCESS, results[-1].message)
        self.assertEqual(list(results[-1].selected), scenes.PYRAMID_SELECTED)


if __name__ == '__main__':
    rostest.rosrun('physics_mapper', 'nodelet', NodeletTest)
