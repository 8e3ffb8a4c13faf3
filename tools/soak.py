#!/usr/bin/python3
"""Load generator and meter of the soak test (tools/soak.sh, tools/soak.launch).

Publishes a stack of three cubes (3 m away from the bag's pyramid) on three object topics at
100 Hz each and calls the service from two client threads in a loop, for ~duration_sec of wall
time, while rosbag plays the pyramid bag in a loop at 10x. Reports (stdout, and ~report_file
when set) as a Markdown table:
  - service latency percentiles (wall time per call),
  - topic latency percentiles: wall time from publishing a live input to the first ~result
    stamped with it,
  - topic messages sent and, from the node's diagnostics, received, lost before read
    (header.seq gaps) and skipped (superseded, latest wins),
  - RSS of the node at start and end and its growth per hour (least-squares slope of the
    samples after the first minute).
"""
import math
import sys
import threading
import time
import xmlrpc.client

import rosgraph
import rospy
from diagnostic_msgs.msg import DiagnosticArray

from physics_mapper.msg import ConfigurationResult, ObjectHypotheses, PoseHypothesis, SceneHypotheses
from physics_mapper.srv import ValidateConfiguration, ValidateConfigurationRequest
from geometry_msgs.msg import Pose

NODE = '/physics_mapper'


def cube(object_id, hypotheses):
    o = ObjectHypotheses()
    o.header.frame_id = 'map'
    o.object_id = object_id
    o.model = 'cube_20cm'
    for (x, y, z), p in hypotheses:
        h = PoseHypothesis()
        h.pose = Pose()
        h.pose.position.x, h.pose.position.y, h.pose.position.z = x, y, z
        h.pose.orientation.w = 1.0
        h.probability = p
        o.hypotheses.append(h)
    return o


def stack(dx):
    return [cube('soak_0', [((dx, 0, 0.1), 0.6), ((dx, 0, 0.15), 0.4)]),
            cube('soak_1', [((dx, 0, 0.27), 0.5), ((dx, 0, 0.3), 0.3), ((dx, 0, 0.4), 0.2)]),
            cube('soak_2', [((dx, 0, 0.55), 0.5), ((dx, 0, 0.5), 0.3), ((dx + 0.15, 0, 0.5), 0.2)])]


def percentiles(values):
    if not values:
        return 'none'
    v = sorted(values)

    def at(q):
        return v[min(len(v) - 1, int(math.ceil(q * len(v))) - 1)]

    return '%.1f / %.1f / %.1f / %.1f ms (n = %d)' % (at(0.5) * 1e3, at(0.9) * 1e3, at(0.99) * 1e3, v[-1] * 1e3,
                                                       len(v))


def rss_kb(pid):
    with open('/proc/%d/status' % pid) as status:
        for line in status:
            if line.startswith('VmRSS:'):
                return int(line.split()[1])
    return -1


def slope_per_hour(samples):
    if len(samples) < 3:
        return float('nan')
    n = len(samples)
    mt = sum(t for t, _ in samples) / n
    mv = sum(v for _, v in samples) / n
    den = sum((t - mt) ** 2 for t, _ in samples)
    return sum((t - mt) * (v - mv) for t, v in samples) / den * 3600.0 if den > 0 else float('nan')


class Soak(object):
    def __init__(self):
        self.lock = threading.Lock()
        self.sent_at = {}  # input stamp (ns) -> wall time sent
        self.topic_latency = []
        self.service_latency = []
        self.service_failures = 0
        self.results = {}
        self.diagnostics = {}
        self.sent = 0
        self.stop = False
        rospy.Subscriber(NODE + '/result', ConfigurationResult, self.on_result, queue_size=1000)
        rospy.Subscriber('/diagnostics', DiagnosticArray, self.on_diagnostics, queue_size=100)

    def on_result(self, msg):
        now = time.time()
        with self.lock:
            self.results[msg.status] = self.results.get(msg.status, 0) + 1
            sent = self.sent_at.pop(msg.header.stamp.to_nsec(), None)
            if sent is not None:
                self.topic_latency.append(now - sent)

    def on_diagnostics(self, array):
        for status in array.status:
            if status.name.endswith(': input'):
                with self.lock:
                    self.diagnostics = {kv.key: kv.value for kv in status.values}

    def publish_loop(self, rate_hz):
        pubs = [rospy.Publisher('/soak/cube_%d' % i, ObjectHypotheses, queue_size=100) for i in range(3)]
        objects = stack(3.0)
        period = 1.0 / rate_hz
        next_time = time.time()
        while not self.stop and not rospy.is_shutdown():
            stamp = rospy.Time.now()
            wall = time.time()
            with self.lock:
                self.sent_at[stamp.to_nsec()] = wall
                if len(self.sent_at) > 100000:
                    self.sent_at.clear()
            for pub, o in zip(pubs, objects):
                o.header.stamp = stamp
                pub.publish(o)
                self.sent += 1
            next_time += period
            time.sleep(max(0.0, next_time - time.time()))

    def service_loop(self):
        proxy = rospy.ServiceProxy(NODE + '/validate_configuration', ValidateConfiguration, persistent=True)
        scene = SceneHypotheses()
        scene.header.frame_id = 'map'
        scene.objects = stack(-3.0)
        while not self.stop and not rospy.is_shutdown():
            start = time.time()
            try:
                result = proxy(ValidateConfigurationRequest(scene=scene)).result
                ok = result.status == ConfigurationResult.SUCCESS
            except rospy.ServiceException:
                ok = False
                proxy = rospy.ServiceProxy(NODE + '/validate_configuration', ValidateConfiguration, persistent=True)
            with self.lock:
                self.service_latency.append(time.time() - start)
                self.service_failures += 0 if ok else 1
            time.sleep(0.05)


def main():
    rospy.init_node('soak')
    duration = rospy.get_param('~duration_sec', 600.0)
    report_file = rospy.get_param('~report_file', '')
    rospy.wait_for_service(NODE + '/validate_configuration', timeout=60.0)
    api = rosgraph.Master(rospy.get_name()).lookupNode(NODE)
    pid = xmlrpc.client.ServerProxy(api).getPid(rospy.get_name())[2]
    soak = Soak()
    threads = [threading.Thread(target=soak.publish_loop, args=(100.0,))]
    threads += [threading.Thread(target=soak.service_loop) for _ in range(2)]
    for t in threads:
        t.daemon = True
        t.start()
    start = time.time()
    samples = [(0.0, rss_kb(pid))]
    while time.time() - start < duration and not rospy.is_shutdown():
        time.sleep(10.0)
        samples.append((time.time() - start, rss_kb(pid)))
        rospy.loginfo('soak: %.0f s, RSS %d kB, %d results', samples[-1][0], samples[-1][1],
                      sum(soak.results.values()))
    soak.stop = True
    time.sleep(2.0)  # the last diagnostics
    elapsed = time.time() - start
    late = [s for s in samples if s[0] >= 60.0]
    with soak.lock:
        d = dict(soak.diagnostics)
        rows = [
            ('wall time', '%.0f s' % elapsed),
            ('service calls (2 clients)', '%d, %d not SUCCESS' % (len(soak.service_latency), soak.service_failures)),
            ('service latency p50 / p90 / p99 / max', percentiles(soak.service_latency)),
            ('topic input -> ~result latency p50 / p90 / p99 / max', percentiles(soak.topic_latency)),
            ('live topic messages sent (3 x 100 Hz)', '%d' % soak.sent),
            ('inputs received (live + bag + ...)', d.get('inputs received', '?')),
            ('messages lost before read (header.seq gaps)', d.get('messages lost before read (header.seq gaps)', '?')),
            ('inputs skipped (superseded, latest wins)', d.get('inputs skipped (superseded, latest wins)', '?')),
            ('clock jumps back (bag loops)', d.get('clock jumps back (stored input cleared)', '?')),
            ('results by status', ', '.join('%d: %d' % kv for kv in sorted(soak.results.items()))),
            ('RSS start / end', '%.1f / %.1f MB' % (samples[0][1] / 1024.0, samples[-1][1] / 1024.0)),
            ('RSS growth (slope after the first minute)', '%.2f MB per hour' % (slope_per_hour(late) / 1024.0)),
        ]
    report = '| measure | value |\n| --- | --- |\n' + '\n'.join('| %s | %s |' % r for r in rows) + '\n'
    print('\nsoak report:\n' + report)
    sys.stdout.flush()
    if report_file:
        with open(report_file, 'w') as out:
            out.write(report)
    rospy.signal_shutdown('soak done')


if __name__ == '__main__':
    main()
