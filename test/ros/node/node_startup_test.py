#!/usr/bin/python3
"""rostest: physics_mapper_node started with a bad parameter exits non-zero and its output names
the parameter's full key (the message must survive roscpp's shutdown)."""
import subprocess
import unittest

import roslib.packages
import rospy
import rostest

CASES = [
    # (node name, {parameter: value}, text the output must contain)
    ('bad_frame', {'world_frame': '/map'}, '/bad_frame/world_frame'),
    ('bad_dimension_key',
     {'object_models': {'cube': {'mass': 1.0, 'primitives': [{'type': 'box', 'dimension': [0.1, 0.1, 0.1]}]}}},
     '/bad_dimension_key/object_models/cube/primitives[0]'),
    ('bad_static_model', {'static_world': [{'id': 'table', 'model': 'no_such_model'}]},
     '/bad_static_model/static_world[0]'),
]


class NodeStartupTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('node_startup_test')
        cls.binary = roslib.packages.find_node('physics_mapper', 'physics_mapper_node')[0]

    def test_bad_parameters_are_named_and_end_the_node(self):
        for name, parameters, key in CASES:
            for parameter, value in parameters.items():
                rospy.set_param('/%s/%s' % (name, parameter), value)
            process = subprocess.run([self.binary, '__name:=' + name], stdout=subprocess.PIPE,
                                     stderr=subprocess.STDOUT, timeout=60, universal_newlines=True)
            rospy.loginfo('%s: exit code %d, output: %s', name, process.returncode, process.stdout.strip())
            self.assertNotEqual(process.returncode, 0, name)
            self.assertIn(key, process.stdout, '%s: the output does not name %s' % (name, key))
            self.assertIn('FATAL', process.stdout, name)


if __name__ == '__main__':
    rostest.rosrun('physics_mapper', 'node_startup', NodeStartupTest)
