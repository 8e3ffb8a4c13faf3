#!/usr/bin/python3
"""Counts how often the live map's selection flips between consecutive cycles.

Listens to physics_mapper_node's ~result for a while and counts, between consecutive valid maps,
those where an object's selected pose moved more than the threshold (position + 0.1 m per
radian, the node's hysteresis measure; physics_mapper_demo.selection_flips). On a static scene
every flip is the map jumping between interpretations. Prints one JSON line; with --append FILE
also appends it (with --label) to a JSON list there.

Usage (with the demo or a real robot running):
    /usr/bin/python3 scripts/count_selection_flips.py --duration 60 [--label pyramid/depth]
        [--threshold 0.05] [--append docs/depth_demo_flips.json]
"""

import argparse
import json
import os
import sys
import threading
import time

import rospy

from physics_mapper.msg import ConfigurationResult
from physics_mapper_demo.selection_flips import DEFAULT_THRESHOLD_M, count_flips


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--duration", type=float, default=60.0, help="seconds of results (wall time)")
    parser.add_argument("--topic", default="/physics_mapper/result")
    parser.add_argument("--threshold", type=float, default=DEFAULT_THRESHOLD_M, help="flip distance (m)")
    parser.add_argument("--label", default="")
    parser.add_argument("--append", help="JSON list file to append the figures to")
    args = parser.parse_args(rospy.myargv()[1:])
    rospy.init_node("count_selection_flips", anonymous=True)
    results, lock = [], threading.Lock()

    def on_result(msg):
        with lock:
            results.append(msg)

    rospy.Subscriber(args.topic, ConfigurationResult, on_result, queue_size=100)
    # From the first complete result on, duration seconds.
    while not rospy.is_shutdown():
        with lock:
            if any(r.object_ids and len(r.poses) == len(r.object_ids) for r in results):
                del results[:]
                break
        time.sleep(0.1)
    time.sleep(args.duration)
    with lock:
        run = [r for r in results if r.object_ids and len(r.poses) == len(r.object_ids)]
    maps = [(r.valid, [[p.position.x, p.position.y, p.position.z] for p in r.poses],
             [[p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w] for p in r.poses]) for r in run]
    out = count_flips(maps, args.threshold)
    scored = [r.depth_fit for r in run if r.depth_fit >= 0.0]
    out.update({"label": args.label, "duration_sec": args.duration, "threshold_m": args.threshold,
                "depth_scored": len(scored), "mean_depth_fit": sum(scored) / len(scored) if scored else -1.0,
                "timed_out": sum(1 for r in run if r.timed_out),
                "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())})
    print(json.dumps(out))
    if args.append:
        entries = []
        if os.path.exists(args.append):
            with open(args.append) as f:
                entries = json.load(f)
        entries = [e for e in entries if e.get("label") != args.label or not args.label] + [out]
        with open(args.append, "w") as f:
            json.dump(entries, f, indent=1)
            f.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
