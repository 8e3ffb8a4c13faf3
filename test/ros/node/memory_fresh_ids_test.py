#!/usr/bin/python3
"""rostest: each new object id must not cost memory for ever.

Every request carries `ids_per_request` cubes with ids never used before (as a tracker that
numbers its tracks would send). The node's tf bookkeeping and tf2 buffer kept every frame ever
seen: about 1.7 KB per id. After a warm-up, RSS may grow by less than `max_growth_mb` over all
`requests`.
"""
import time
import unittest

import rospy
import rostest

import node_process
import scenes
from physics_mapper.msg import ConfigurationResult
from physics_mapper.srv import ValidateConfiguration, ValidateConfigurationRequest

NODE = '/physics_mapper'
SERVICE = NODE + '/validate_configuration'


class MemoryFreshIdsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('memory_fresh_ids_test')
        rospy.wait_for_service(SERVICE, timeout=30.0)
        cls.proxy = rospy.ServiceProxy(SERVICE, ValidateConfiguration, persistent=True)
        cls.pid = node_process.node_pid(NODE)
        cls.next_id = 0

    def request(self, count):
        objects = []
        for k in range(count):
            # Far apart (1 m grid), one hypothesis each: one cheap search per cube.
            objects.append(scenes.obj('track_%06d' % self.next_id, 'cube_20cm',
                                      [((float(k % 10), float(k // 10), 0.1), 1.0)]))
            self.next_id += 1
        result = self.proxy(ValidateConfigurationRequest(scene=scenes.scene(objects))).result
        self.assertEqual(result.status, ConfigurationResult.SUCCESS, result.message)

    def test_rss_after_fresh_ids(self):
        requests = rospy.get_param('~requests', 500)
        per_request = rospy.get_param('~ids_per_request', 20)
        max_growth_mb = rospy.get_param('~max_growth_mb', 5.0)
        for _ in range(max(50, requests // 10)):  # warm-up: allocator pools, buffers, first frames
            self.request(per_request)
        before = node_process.memory_kb(self.pid)
        start = time.time()
        for _ in range(requests):
            self.request(per_request)
        after = node_process.memory_kb(self.pid)
        growth_mb = (after - before) / 1024.0
        rospy.loginfo('memory_fresh_ids: %d requests x %d fresh ids in %.1f s: RSS %d -> %d kB (%+.2f MB, '
                      '%.0f bytes per id)', requests, per_request, time.time() - start, before, after, growth_mb,
                      (after - before) * 1024.0 / (requests * per_request))
        print('memory_fresh_ids: %d requests x %d fresh ids: RSS %d -> %d kB (%+.2f MB)' %
              (requests, per_request, before, after, growth_mb))
        self.assertLess(growth_mb, max_growth_mb)


if __name__ == '__main__':
    rostest.rosrun('physics_mapper', 'memory_fresh_ids', MemoryFreshIdsTest)
