#!/usr/bin/python3
"""Console view of the physics_mapper demo: one short summary per search.

For every ConfigurationResult it prints the hypothesis chosen for each object (rank, and the
report's configuration code such as C_544), the jitter, the search time and the error against
ground truth of the chosen configuration, of its settled poses and of the most probable
configuration C_111 (every object's rank-0 hypothesis, taken from the hypothesis topics with the
result's stamp), and of the refined map (refined_poses) when refined_valid. A search that ended
before it had tested every configuration gets a line saying what stopped it (stop_reason). After
~duration_sec (wall time) it prints a total and exits, so that a launch file can mark it required
and end by itself.

Subscribed topics
  ~result_topic (physics_mapper/ConfigurationResult, default /physics_mapper/result)
  ~ground_truth_topic (physics_mapper/SceneHypotheses, default /simulated_perception/ground_truth)
  every topic in ~object_topics (physics_mapper/ObjectHypotheses)
  ~scene_topic (physics_mapper/SceneHypotheses, when set): hypotheses of several objects at once
      (the detection_adapter's output with demo.launch input:=detections)

Parameters (the node's)
  <namespace of ~result_topic>/time_budget_sec: read once at start, named in the stop reasons.

Parameters (private)
  ~object_topics (string list, default []): the hypothesis topics (the scene file's key).
  ~scene_topic (string, default ""): see above. Objects whose ids are not the scene's (a
      detector's <model>_<n>) are compared with the true object of their model nearest their
      chosen pose (one each; gated_assignment within MATCH_GATE_M).
  ~duration_sec (double, default 0 = run until shut down, >= 0): wall time before exiting.
  ~max_searches (int, default 0 = no limit): exit after printing this many searches.
"""

import sys
import threading
import time

import numpy as np  # noqa: E402
import rospy  # noqa: E402

from physics_mapper.msg import ConfigurationResult, ObjectHypotheses, SceneHypotheses  # noqa: E402
from physics_mapper_adapters.gated_assignment import gated_assignment  # noqa: E402
from physics_mapper_demo.configuration_code import configuration_code  # noqa: E402
from physics_mapper_demo.errors import configuration_error  # noqa: E402

STATUS_NAMES = {
    ConfigurationResult.SUCCESS: "SUCCESS",
    ConfigurationResult.NO_VALID_CONFIGURATION: "NO_VALID_CONFIGURATION",
    ConfigurationResult.INVALID_INPUT: "INVALID_INPUT",
    ConfigurationResult.TRANSFORM_FAILED: "TRANSFORM_FAILED",
    ConfigurationResult.INTERNAL_ERROR: "INTERNAL_ERROR",
}
#: Hypothesis messages kept per object, to find the one a result was computed from.
HISTORY = 50
#: Largest distance (m) of a detected object from the true object it is compared with.
MATCH_GATE_M = 1.0


def stop_reason(r, budget_sec=None):
    """Why a search ended before it had tested every configuration, as (what stopped it, the line
    under its summary); ("", "") when it had. `budget_sec` is the node's time_budget_sec, if known."""
    unexplored = "unexplored p = %.2g" % r.unexplored_probability
    if r.cancelled:
        return "by a newer input", "stopped by a newer input before it finished (at most max_rate_hz searches a second)"
    if r.timed_out:
        budget = "time_budget_sec = %g s" % budget_sec if budget_sec else "time_budget_sec"
        return "by the time budget", (
            "stopped by the time budget: the search's share of %s (the refinement keeps up to a quarter) ran out "
            "after %d configurations (%d simulated), %s; the map is the best found by then. A search that "
            "finishes needs a larger budget or fewer configurations (probability_threshold; selection: "
            "max_probability stops at the first valid one)" % (budget, r.configurations_tested,
                                                               r.configurations_simulated, unexplored))
    if r.node_limit_reached:
        return "at max_configurations", "stopped at max_configurations = %d: %d collided, %d were unstable, %s" % (
            r.configurations_tested, r.rejected_collision, r.rejected_unstable, unexplored)
    if r.memory_limit_reached:
        return "at max_search_memory_mb", "stopped at max_search_memory_mb, %s" % unexplored
    return "", ""


def position(pose):
    return [pose.position.x, pose.position.y, pose.position.z]


def orientation(pose):
    return [pose.orientation.x, pose.orientation.y, pose.orientation.z, pose.orientation.w]


def same_position(a, b):
    return (abs(a.position.x - b.position.x) < 1e-9 and abs(a.position.y - b.position.y) < 1e-9
            and abs(a.position.z - b.position.z) < 1e-9)


class DemoConsole(object):
    def __init__(self):
        self.lock = threading.Lock()
        self.truth = {}  # object id -> (position, orientation)
        self.truth_models = {}  # object id -> model
        self.hypotheses = {}  # object id -> list of ObjectHypotheses, oldest first
        self.searches = 0
        self.status_counts = {}
        self.totals = []  # (chosen, C_111, settled, refined total) of searches with errors
        self.elapsed = []
        self.stops = {}  # searches that ended early, by what stopped them (stop_reason)
        self.refined_valid = 0  # searches whose refined poses pass both tests
        self.refined_fallbacks = 0  # of them, NO_VALID_CONFIGURATION ones (the map shows them)
        self.max_searches = int(rospy.get_param("~max_searches", 0))
        self.duration = float(rospy.get_param("~duration_sec", 0.0))
        if self.duration < 0 or self.max_searches < 0:
            rospy.logfatal("%s and %s must be >= 0", rospy.resolve_name("~duration_sec"),
                           rospy.resolve_name("~max_searches"))
            sys.exit(1)
        topics = rospy.get_param("~object_topics", [])
        self.subscribers = [rospy.Subscriber(t, ObjectHypotheses, self.on_hypotheses, queue_size=20) for t in topics]
        scene_topic = rospy.get_param("~scene_topic", "")
        if scene_topic:
            self.subscribers.append(rospy.Subscriber(scene_topic, SceneHypotheses, self.on_scene, queue_size=20))
            topics = topics + [scene_topic]
        self.subscribers.append(rospy.Subscriber(rospy.get_param("~ground_truth_topic", "/simulated_perception/ground_truth"),
                                                 SceneHypotheses, self.on_truth, queue_size=2))
        result_topic = rospy.get_param("~result_topic", "/physics_mapper/result")
        # The node's budget, for the stop reasons (its namespace is the result topic's).
        self.budget_sec = rospy.get_param(result_topic.rsplit("/", 1)[0] + "/time_budget_sec", None)
        self.subscribers.append(rospy.Subscriber(result_topic, ConfigurationResult, self.on_result, queue_size=10))
        self.done = threading.Event()
        self.started = time.monotonic()
        print("[demo_console] listening to %d hypothesis topics%s" %
              (len(topics), "; ends after %.0f s" % self.duration if self.duration > 0 else ""), flush=True)

    def on_truth(self, msg):
        with self.lock:
            for obj in msg.objects:
                if obj.hypotheses:
                    self.truth[obj.object_id] = (position(obj.hypotheses[0].pose), orientation(obj.hypotheses[0].pose))
                    self.truth_models[obj.object_id] = obj.model

    def on_hypotheses(self, msg):
        with self.lock:
            history = self.hypotheses.setdefault(msg.object_id, [])
            history.append(msg)
            del history[:-HISTORY]

    def on_scene(self, msg):
        for obj in msg.objects:
            self.on_hypotheses(obj)

    def true_ids(self, r):
        """The true object each of a result's objects is compared with, in object_ids order (None
        when none): itself when the scene has its id, else the nearest unmatched true object of
        its model (a detector's ids are not the scene's)."""
        ids = [i if i in self.truth else None for i in r.object_ids]
        models = list(r.models) if len(r.models) == len(ids) else [""] * len(ids)
        for model in set(models):
            mine = [k for k, i in enumerate(ids) if i is None and models[k] == model]
            free = [t for t, m in self.truth_models.items() if m == model and t not in ids]
            pairs = gated_assignment([self.truth[t][0] for t in free], [position(r.poses[k]) for k in mine],
                                     MATCH_GATE_M)
            for i, j in pairs:
                ids[mine[j]] = free[i]
        return ids

    def input_of(self, object_id, stamp, selected=None, pose=None):
        """The hypotheses message of an object that a result was computed from: the newest one
        not after the result's stamp whose hypothesis `selected` is the chosen pose (the node
        assembles each object's latest message, not always the one with the result's stamp);
        else the one with the result's stamp; else the newest not after it."""
        history = [m for m in self.hypotheses.get(object_id, []) if m.header.stamp <= stamp]
        if pose is not None and selected is not None:
            for msg in reversed(history):
                if selected < len(msg.hypotheses) and same_position(msg.hypotheses[selected].pose, pose):
                    return msg
        for msg in reversed(history):
            if msg.header.stamp == stamp:
                return msg
        return history[-1] if history else None

    def on_result(self, result):
        with self.lock:
            lines = self.summarise(result)
        print("\n".join(lines), flush=True)
        if self.max_searches and self.searches >= self.max_searches:
            self.done.set()

    def summarise(self, r):
        self.searches += 1
        status = STATUS_NAMES.get(r.status, "status %d" % r.status)
        self.status_counts[status] = self.status_counts.get(status, 0) + 1
        self.elapsed.append(r.elapsed_sec)
        if r.refined_valid:
            self.refined_valid += 1
            self.refined_fallbacks += r.status == ConfigurationResult.NO_VALID_CONFIGURATION
        head = "[search %d] %s%s: %d configurations tested (%d simulated), %.3f s%s" % (
            self.searches, status, " (valid)" if r.valid else "", r.configurations_tested, r.configurations_simulated,
            r.elapsed_sec, ", timed out" if r.timed_out else "")
        lines = [head]
        if r.message and r.status not in (ConfigurationResult.SUCCESS, ConfigurationResult.NO_VALID_CONFIGURATION):
            lines.append("  " + r.message)
        kind, reason = stop_reason(r, self.budget_sec)
        if kind:
            lines.append("  " + reason)
            self.stops[kind] = self.stops.get(kind, 0) + 1
        n = len(r.object_ids)
        if n == 0 or len(r.poses) != n or len(r.selected_ranks) != n:
            return lines
        ranks = list(r.selected_ranks)
        lines[0] += "; chosen %s, p = %.3g, jitter %.1f mm" % (configuration_code(ranks), r.probability,
                                                                 1000.0 * r.jitter)
        if r.depth_fit >= 0.0:  # scored against a depth image
            lines[0] += ", depth fit %.3f" % r.depth_fit
        true_ids = self.true_ids(r)
        have_truth = None not in true_ids
        c111 = []
        for k, object_id in enumerate(r.object_ids):
            msg = self.input_of(object_id, r.header.stamp, r.selected[k] if len(r.selected) == n else None,
                                r.poses[k])
            if msg is None or not msg.hypotheses:
                c111 = None
                break
            best = int(np.argmax([h.probability for h in msg.hypotheses]))
            c111.append(msg.hypotheses[best].pose)
        if not have_truth:
            lines.append("  (no ground truth yet: errors not shown)")
            for object_id, rank in zip(r.object_ids, ranks):
                lines.append("  %-14s rank %d" % (object_id, rank))
            return lines
        true_p = [self.truth[i][0] for i in true_ids]
        true_q = [self.truth[i][1] for i in true_ids]
        chosen = configuration_error([position(p) for p in r.poses], [orientation(p) for p in r.poses], true_p, true_q)
        settled = None
        if len(r.settled_poses) == n:
            settled = configuration_error([position(p) for p in r.settled_poses],
                                          [orientation(p) for p in r.settled_poses], true_p, true_q)
        # The refined map (the core's refined_poses), when they pass both tests (what tf then shows).
        refined = None
        if r.refined_valid and len(r.refined_poses) == n:
            refined = configuration_error([position(p) for p in r.refined_poses],
                                          [orientation(p) for p in r.refined_poses], true_p, true_q)
        best = None
        if c111 is not None:
            best = configuration_error([position(p) for p in c111], [orientation(p) for p in c111], true_p, true_q)
        jitter = list(r.object_jitter) if len(r.object_jitter) == n else [float("nan")] * n
        lines.append("  %-14s %5s %10s %12s %12s %12s %12s" % ("object", "rank", "jitter mm", "chosen cm", "settled cm",
                                                               "C_111 cm", "refined cm"))

        def cm(error, k):
            return "%12.2f" % (100.0 * error.position_errors[k]) if error is not None else "%12s" % "-"

        for k, object_id in enumerate(r.object_ids):
            lines.append("  %-14s %5d %10.1f %s %s %s %s" % (object_id, ranks[k], 1000.0 * jitter[k], cm(chosen, k),
                                                              cm(settled, k), cm(best, k), cm(refined, k)))

        def total(error):
            return "%12.2f" % (100.0 * error.total) if error is not None else "%12s" % "-"

        lines.append("  %-14s %5s %10.1f %s %s %s %s" % ("total", "", 1000.0 * r.jitter, total(chosen), total(settled),
                                                          total(best), total(refined)))
        if best is not None:
            self.totals.append((chosen.total, best.total, settled.total if settled is not None else float("nan"),
                                refined.total if refined is not None else float("nan")))
        return lines

    def final_summary(self):
        with self.lock:
            counts = ", ".join("%d %s" % (v, k) for k, v in sorted(self.status_counts.items()))
            lines = ["[demo_console] %d searches in %.0f s%s" % (self.searches, time.monotonic() - self.started,
                                                                  (": " + counts) if counts else "")]
            if self.elapsed:
                lines.append("  search time: mean %.3f s, max %.3f s" % (np.mean(self.elapsed), np.max(self.elapsed)))
                stops = "; ".join("%d %s" % (n, kind) for kind, n in sorted(self.stops.items()))
                lines.append("  searches that ended before testing every configuration: %s" % (stops or "none"))
                fallbacks = self.status_counts.get("NO_VALID_CONFIGURATION", 0)
                lines.append("  refined poses valid in %d of %d searches (%d of the %d NO_VALID_CONFIGURATION, whose "
                             "map then shows them)" % (self.refined_valid, self.searches, self.refined_fallbacks,
                                                       fallbacks))
            if self.totals:
                t = np.array(self.totals)
                def nanmean(column):
                    return 100 * np.nanmean(column) if not np.all(np.isnan(column)) else float("nan")

                lines.append("  mean total configuration error over %d searches: chosen %.2f cm, settled %.2f cm, "
                             "C_111 %.2f cm, refined %.2f cm (over the %d with valid refined poses)" % (
                                 len(t), 100 * np.mean(t[:, 0]), nanmean(t[:, 2]), 100 * np.mean(t[:, 1]),
                                 nanmean(t[:, 3]), int(np.sum(~np.isnan(t[:, 3])))))
        print("\n".join(lines), flush=True)

    def wait(self):
        while not rospy.is_shutdown() and not self.done.is_set():
            if self.duration > 0 and time.monotonic() - self.started >= self.duration:
                break
            self.done.wait(0.1)


def main():
    rospy.init_node("demo_console")
    console = DemoConsole()
    console.wait()
    console.final_summary()
    rospy.signal_shutdown("demo_console done")


if __name__ == "__main__":
    main()
