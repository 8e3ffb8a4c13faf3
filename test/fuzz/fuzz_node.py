#!/usr/bin/python3
"""Seeded fuzzer of physics_mapper_node: mutated service requests and topic messages, each
followed by a valid input that must succeed.

Checks, per bad input:
  crash   the node process is gone (or the service no longer answers);
  hang    the answer took longer than the time budget in force + 1 s (service), or no answer
          and no recovery within that bound (topics);
  unclear a certainly bad input answered SUCCESS or NO_VALID_CONFIGURATION (a silent
          accept), or a non-SUCCESS answer whose message is empty or lacks the field the
          mutation spoiled;
and the valid input after it must succeed (recovery), else it counts as a poisoned search.

Private parameters (also the rostest args of fuzz.test):
  ~seed (int, 1), ~service_inputs (int, 400), ~topic_inputs (int, 100),
  ~allowed_objects (int, 60), ~allowed_hypotheses (int, 300): the large counts that are
      allowed (configurable: big ones may take longer than the budget until the core bounds it),
  ~time_budget_sec (double, 1.0): the node's budget (the launch file sets the same),
  ~summary_file (string, ''): also write the summary table (Markdown) there,
  ~max_failures_listed (int, 20).
"""
import copy
import os
import random
import sys
import threading
import time
import unittest

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, '..', 'ros', 'node'))

import rospy  # noqa: E402
import rostest  # noqa: E402

import mutations  # noqa: E402
import node_process  # noqa: E402
import scenes  # noqa: E402
from physics_mapper.msg import ConfigurationResult, ObjectHypotheses, SceneHypotheses  # noqa: E402
from physics_mapper.srv import ValidateConfiguration, ValidateConfigurationRequest  # noqa: E402

NODE = '/physics_mapper'
SERVICE = NODE + '/validate_configuration'
OBJECT_TOPICS = ['/perception/cube_0', '/perception/cube_1', '/perception/cube_2']
SUCCESS = ConfigurationResult.SUCCESS
NO_VALID = ConfigurationResult.NO_VALID_CONFIGURATION
MARGIN_SEC = 1.0
# rospy's own cost of one call (serialising a 1001-object or 100,001-hypothesis request, the
# connection): not the node's time, measured separately and added to the bound.
TRANSPORT_ALLOWANCE_SEC = 1.0


def base_request(rng):
    scene = scenes.stack() if rng.random() < 0.7 else scenes.pyramid()
    for o in scene.objects:
        o.header.frame_id = 'map'
    return ValidateConfigurationRequest(scene=scene)


class Results(object):
    """Every ~result message, with the receipt order."""

    def __init__(self):
        self.lock = threading.Condition()
        self.messages = []
        rospy.Subscriber(NODE + '/result', ConfigurationResult, self.callback, queue_size=1000)

    def callback(self, msg):
        with self.lock:
            self.messages.append(msg)
            self.lock.notify_all()

    def mark(self):
        with self.lock:
            return len(self.messages)

    def wait(self, start, predicate, timeout):
        deadline = time.time() + timeout
        with self.lock:
            while True:
                for msg in self.messages[start:]:
                    if predicate(msg):
                        return msg
                remaining = deadline - time.time()
                if remaining <= 0:
                    return None
                self.lock.wait(min(remaining, 0.05))

    def trim(self):
        with self.lock:
            del self.messages[:-50]


class Stats(object):
    def __init__(self):
        self.inputs = {'service': 0, 'topics': 0}
        self.bad = {'service': 0, 'topics': 0}
        self.crashes = 0
        self.hangs = 0
        self.unclear = 0
        self.not_recovered = 0
        self.slowest = (0.0, '')
        self.failures = []

    def fail(self, kind, what, detail):
        self.failures.append('%s: %s: %s' % (kind, what, detail[:300]))


class Fuzzer(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('physics_mapper_fuzzer')
        rospy.wait_for_service(SERVICE, timeout=60.0)
        cls.pid = node_process.node_pid(NODE)
        cls.results = Results()
        cls.object_pubs = [rospy.Publisher(t, ObjectHypotheses, queue_size=100) for t in OBJECT_TOPICS]
        cls.scene_pub = rospy.Publisher(NODE + '/scene_hypotheses', SceneHypotheses, queue_size=10)
        time.sleep(1.0)  # connections

    def call(self, request, timeout):
        """(result or None, seconds)."""
        out = {}

        def run():
            try:
                proxy = rospy.ServiceProxy(SERVICE, ValidateConfiguration)
                out['result'] = proxy(request).result
            except Exception as error:  # noqa: B902 - a dead node or a refused request
                out['error'] = str(error)

        start = time.time()
        thread = threading.Thread(target=run)
        thread.daemon = True
        thread.start()
        thread.join(timeout)
        return out.get('result'), time.time() - start, out.get('error')

    def check_alive(self, stats, what):
        if not node_process.alive(self.pid):
            stats.crashes += 1
            stats.fail('CRASH', what, 'the node process %d is gone' % self.pid)
            return False
        return True

    def budget_of(self, request):
        budget = self.time_budget
        value = request.time_budget_sec
        if value == value and 0 < value <= 600:  # a valid override
            budget = value
        return budget

    def judge(self, stats, spoiled, result, what):
        if result is None:
            return
        if spoiled.bad and result.status in (SUCCESS, NO_VALID):
            stats.unclear += 1
            stats.fail('SILENT ACCEPT', what, 'status %d: %s' % (result.status, result.message))
        elif result.status not in (SUCCESS, NO_VALID):
            missing = [w for w in spoiled.words if w not in result.message]
            if not result.message or missing:
                stats.unclear += 1
                stats.fail('UNCLEAR', what, 'lacks %s: %s' % (missing, result.message))

    # --- the service ---------------------------------------------------------------------
    def service_round(self, rng, stats, limits):
        request = base_request(rng)
        spoiled = mutations.spoil(request, rng, limits)
        what = 'service: ' + spoiled.what
        stats.inputs['service'] += 1
        stats.bad['service'] += spoiled.bad
        bound = self.budget_of(request) + MARGIN_SEC + TRANSPORT_ALLOWANCE_SEC
        result, seconds, error = self.call(request, bound + 30.0)
        if seconds > stats.slowest[0]:
            stats.slowest = (seconds, what)
        if not self.check_alive(stats, what):
            return False
        if result is None and error is None:
            stats.hangs += 1
            stats.fail('HANG', what, 'no answer within %.1f s' % (bound + 30.0))
        elif seconds > bound:
            stats.hangs += 1
            stats.fail('HANG', what, 'answered after %.2f s (bound %.2f s)' % (seconds, bound))
        if error is not None:
            stats.unclear += 1
            stats.fail('UNCLEAR', what, 'the call failed: %s' % error)
        self.judge(stats, spoiled, result, what)
        good, seconds, error = self.call(base_request(rng), self.time_budget + 30.0)
        if good is None or good.status != SUCCESS:
            stats.not_recovered += 1
            stats.fail('NOT RECOVERED', what, 'next valid request: %s' %
                       (error or (good.message if good else 'no answer')))
        return self.check_alive(stats, what)

    # --- the topics ----------------------------------------------------------------------
    def publish_good(self):
        stack = scenes.stack()
        now = rospy.Time.now()
        for pub, o in zip(self.object_pubs, stack.objects):
            o.header.frame_id = 'map'
            o.header.stamp = now
            pub.publish(o)
        return now

    def topic_round(self, rng, stats, limits):
        request = base_request(rng)
        request.scene = scenes.stack()
        for o in request.scene.objects:
            o.header.frame_id = 'map'
        spoiled = mutations.spoil(request, rng, limits)
        if not spoiled.topic_ok:
            return True
        what = 'topics: ' + spoiled.what
        stats.inputs['topics'] += 1
        stats.bad['topics'] += spoiled.bad
        now = rospy.Time.now()
        # Answers to this round carry its inputs' stamps (>= now), or the node's clock for a
        # stamp it refuses to echo: later than any answer to an earlier round.
        round_start = now
        scene = request.scene
        for o in scene.objects:
            if o.header.stamp.secs == 0 and o.header.stamp.nsecs == 0:
                o.header.stamp = now
        if scene.header.stamp.secs == 0:
            scene.header.stamp = now
        mark = self.results.mark()
        as_objects = rng.random() < 0.5 and 1 <= len(scene.objects) <= 3 and not spoiled.scene_level
        if as_objects:
            for k, o in enumerate(scene.objects):  # each on its own topic, the spoiled one too
                if not o.header.frame_id:
                    o.header.frame_id = scene.header.frame_id
                self.object_pubs[k].publish(o)
        else:
            self.scene_pub.publish(scene)
        bound = self.time_budget + MARGIN_SEC
        if spoiled.bad:
            answer = self.results.wait(
                mark, lambda r: r.status not in (SUCCESS, NO_VALID) and r.header.stamp >= round_start, bound)
            if answer is None:
                accepted = self.results.wait(mark, lambda r: True, 0.0)
                stats.unclear += 1
                stats.fail('SILENT ACCEPT', what, 'no rejection on ~result within %.1f s%s' %
                           (bound, '' if accepted is None else '; got: ' + accepted.message))
            else:
                self.judge(stats, spoiled, answer, what)
        if not self.check_alive(stats, what):
            return False
        # Recovery: the valid stack on the object topics gives a SUCCESS with its three cubes.
        deadline = time.time() + 10.0
        recovered = None
        while recovered is None and time.time() < deadline:
            mark = self.results.mark()
            sent = self.publish_good()
            recovered = self.results.wait(
                mark, lambda r: (r.status == SUCCESS and r.header.stamp >= sent and
                                 {'cube_0', 'cube_1', 'cube_2'} <= set(r.object_ids)), bound)
        if recovered is None:
            stats.not_recovered += 1
            stats.fail('NOT RECOVERED', what, 'no SUCCESS with the stack within 10 s')
        self.results.trim()
        return self.check_alive(stats, what)

    def test_fuzz(self):
        seed = rospy.get_param('~seed', 1)
        service_inputs = rospy.get_param('~service_inputs', 400)
        topic_inputs = rospy.get_param('~topic_inputs', 100)
        limits = mutations.Limits(allowed_objects=rospy.get_param('~allowed_objects', 60),
                                  allowed_hypotheses=rospy.get_param('~allowed_hypotheses', 300))
        self.time_budget = rospy.get_param('~time_budget_sec', 1.0)
        rng = random.Random(seed)
        stats = Stats()
        start = time.time()
        alive = True
        # Interleaved as a real graph would see them.
        schedule = ['service'] * service_inputs + ['topics'] * topic_inputs
        rng.shuffle(schedule)
        done = 0
        for kind in schedule:
            alive = self.service_round(rng, stats, limits) if kind == 'service' else \
                self.topic_round(rng, stats, limits)
            done += 1
            if done % 500 == 0:
                # Cumulative, so that a run stopped early still says what it found.
                rospy.loginfo('fuzzer: %d of %d inputs, %.0f s: tried %d, bad %d, crashes %d, hangs %d, unclear %d, '
                              'not recovered %d, peak RSS %.1f MB', done, len(schedule), time.time() - start,
                              stats.inputs['service'] + stats.inputs['topics'], stats.bad['service'] + stats.bad['topics'],
                              stats.crashes, stats.hangs, stats.unclear, stats.not_recovered,
                              node_process.memory_kb(self.pid, 'VmHWM') / 1024.0 if node_process.alive(self.pid) else -1)
            if not alive:
                break
        peak_kb = node_process.memory_kb(self.pid, 'VmHWM') if node_process.alive(self.pid) else -1
        rss_kb = node_process.memory_kb(self.pid, 'VmRSS') if node_process.alive(self.pid) else -1
        elapsed = time.time() - start
        table = '\n'.join([
            '| seed | inputs tried (service + topics) | certainly bad | crashes | hangs past budget + 1 s | '
            'unclear answers (incl. silent accepts) | not recovered | peak RSS | RSS at end | run time |',
            '| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |',
            '| %d | %d (%d + %d) | %d | %d | %d | %d | %d | %.1f MB | %.1f MB | %.0f s |' % (
                seed, stats.inputs['service'] + stats.inputs['topics'], stats.inputs['service'],
                stats.inputs['topics'], stats.bad['service'] + stats.bad['topics'], stats.crashes, stats.hangs,
                stats.unclear, stats.not_recovered, peak_kb / 1024.0, rss_kb / 1024.0, elapsed)])
        listed = rospy.get_param('~max_failures_listed', 20)
        report = table + '\n\nslowest service answer: %.2f s (%s)\n' % stats.slowest
        if stats.failures:
            report += '\nfirst failures:\n' + '\n'.join('- ' + f for f in stats.failures[:listed]) + '\n'
        print('\n' + report)
        rospy.loginfo('fuzzer summary:\n%s', report)
        summary_file = rospy.get_param('~summary_file', '')
        if summary_file:
            with open(summary_file, 'w') as out:
                out.write(report)
        self.assertTrue(alive, report)
        self.assertEqual(stats.crashes, 0, report)
        self.assertEqual(stats.hangs, 0, report)
        self.assertEqual(stats.unclear, 0, report)
        self.assertEqual(stats.not_recovered, 0, report)


if __name__ == '__main__':
    rostest.rosrun('physics_mapper', 'fuzz', Fuzzer)
