"""Shared checks of the demo's rostests: well-formed results and hypotheses."""

import math
import threading


from physics_mapper.msg import ConfigurationResult  # noqa: E402

#: Statuses a well-formed input may give: a valid selection, or the documented fallback.
SEARCH_STATUSES = (ConfigurationResult.SUCCESS, ConfigurationResult.NO_VALID_CONFIGURATION)


def finite_pose(pose):
    values = [pose.position.x, pose.position.y, pose.position.z, pose.orientation.x, pose.orientation.y,
              pose.orientation.z, pose.orientation.w]
    return all(math.isfinite(v) for v in values)


def quaternion_norm_error(pose):
    q = pose.orientation
    return abs(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w - 1.0)


class Collector(object):
    """Thread-safe list of received messages with a wall-clock wait (simulated time may stop)."""

    def __init__(self):
        self.lock = threading.Lock()
        self.condition = threading.Condition(self.lock)
        self.messages = []

    def __call__(self, msg):
        with self.condition:
            self.messages.append(msg)
            self.condition.notify_all()

    def wait_for(self, predicate, timeout):
        """Wait (wall time) until predicate(messages) is true; return it."""
        with self.condition:
            self.condition.wait_for(lambda: predicate(self.messages), timeout)
            return predicate(self.messages)

    def snapshot(self):
        with self.lock:
            return list(self.messages)


def check_result(test, result, scene_ids, num_hypotheses, world_frame="map"):
    """Assert that a result of the node is a well-formed answer for (a subset of) the scene."""
    where = "result (stamp %s, status %d, message '%s')" % (result.header.stamp, result.status, result.message)
    test.assertIn(result.status, SEARCH_STATUSES, where)
    test.assertEqual(result.valid, result.status == ConfigurationResult.SUCCESS, where)
    test.assertEqual(result.header.frame_id, world_frame, where)
    test.assertFalse(result.header.stamp.is_zero(), where)
    n = len(result.object_ids)
    test.assertGreater(n, 0, where)
    test.assertTrue(set(result.object_ids) <= set(scene_ids), where)
    test.assertEqual(len(set(result.object_ids)), n, where)
    for name in ("selected", "selected_ranks", "poses", "settled_poses"):
        test.assertEqual(len(getattr(result, name)), n, "%s: %s" % (where, name))
    for rank, index in zip(result.selected_ranks, result.selected):
        test.assertTrue(0 <= rank < num_hypotheses, where)
        test.assertTrue(0 <= index < num_hypotheses, where)
    for pose in list(result.poses) + list(result.settled_poses):
        test.assertTrue(finite_pose(pose), where)
        test.assertLess(quaternion_norm_error(pose), 0.01, where)
    test.assertGreaterEqual(result.configurations_tested, 1, where)
    test.assertGreaterEqual(result.probability, 0.0, where)
    test.assertGreaterEqual(result.jitter, 0.0, where)
    test.assertGreaterEqual(result.elapsed_sec, 0.0, where)
