#!/usr/bin/python3
"""Writes config/scenes/ycb.yaml: the YCB objects of data/ycb/ dropped into a pile on a table
and settled in ODE by physics_mapper_solve; the settled pile is the scene's ground truth.

Run after scripts/prepare_ycb.py:
    scripts/make_ycb_scene.py --solver <devel>/lib/physics_mapper/physics_mapper_solve
The drop is seeded (--seed): the same inputs give the same file.
"""

import argparse
import json
import math
import os
import subprocess

import numpy as np
import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
PACKAGE = os.path.dirname(HERE)
TABLE_TOP = 0.40  # m, upper face of the table top
# Perception noise of the scene (m per axis): a pose estimator refined on an RGB-D cloud of a
# pile at arm's length, a few mm (docs/demo.md, "The ycb scene", measures 1 cm against 3 mm).
PILE_POSITION_SIGMA_M = 0.003
# Display colours, roughly the objects' own.
COLORS = {
    "003_cracker_box": [0.85, 0.2, 0.15], "004_sugar_box": [0.95, 0.85, 0.4], "005_tomato_soup_can": [0.8, 0.1, 0.1],
    "006_mustard_bottle": [0.95, 0.8, 0.1], "010_potted_meat_can": [0.3, 0.4, 0.8], "011_banana": [0.95, 0.9, 0.3],
    "024_bowl": [0.75, 0.2, 0.2], "025_mug": [0.2, 0.5, 0.9],
}
TABLE = [
    {"type": "box", "dimensions": [0.8, 0.6, 0.04], "position": [0.0, 0.0, 0.38]},
    {"type": "box", "dimensions": [0.04, 0.04, 0.36], "position": [0.36, 0.26, 0.18]},
    {"type": "box", "dimensions": [0.04, 0.04, 0.36], "position": [-0.36, 0.26, 0.18]},
    {"type": "box", "dimensions": [0.04, 0.04, 0.36], "position": [0.36, -0.26, 0.18]},
    {"type": "box", "dimensions": [0.04, 0.04, 0.36], "position": [-0.36, -0.26, 0.18]},
]


def quaternion_from_rpy(r, p, y):
    cr, sr, cp, sp, cy, sy = (math.cos(r / 2), math.sin(r / 2), math.cos(p / 2), math.sin(p / 2),
                              math.cos(y / 2), math.sin(y / 2))
    return [sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy]


def short_name(name):
    return name.split("_", 1)[1]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--solver", required=True)
    parser.add_argument("--seed", type=int, default=3)
    parser.add_argument("--output", default=os.path.join(PACKAGE, "config", "scenes", "ycb.yaml"))
    args = parser.parse_args()
    with open(os.path.join(PACKAGE, "data", "ycb", "objects.json")) as f:
        index = json.load(f)
    rng = np.random.default_rng(args.seed)
    names = sorted(index)
    models = {}
    objects = []
    # Drop: one object at a time, largest first, from 25 cm above the table top at a random
    # point near its centre, each lying on its largest face with a random yaw; after each drop
    # the whole pile is settled (the solver's damped settle of its collision-free fallback).
    order = sorted(names, key=lambda n: -float(np.prod(index[n]["extents_m"])))
    solve = lambda problem: json.loads(subprocess.run([args.solver], input=json.dumps(problem) + "\n",
                                                      capture_output=True, text=True, check=True).stdout.splitlines()[0])
    problem = {"id": "ycb_drop", "trace": False, "objects": [],
               "static_world": {"ground_plane": True, "objects": [{"id": "table", "primitives": TABLE}]},
               "physics": {"rest_time_sec": 3.0}}
    for name in order:
        entry = index[name]
        extents = entry["extents_m"]
        model = "ycb_" + short_name(name)
        models[model] = {"mass": entry["mass_kg"], "friction": 0.6, "color": COLORS[name],
                         "primitives": [{"type": "mesh", "resource": "package://physics_mapper/data/ycb/%s.obj" % name}]}
        axis = int(np.argmin(extents))
        rpy = [0.0, 0.0, float(rng.uniform(-math.pi, math.pi))]
        if axis == 0:
            rpy[1] = math.pi / 2
        elif axis == 1:
            rpy[0] = math.pi / 2
        position = [float(rng.uniform(-0.12, 0.12)), float(rng.uniform(-0.08, 0.08)), TABLE_TOP + 0.25]
        local = dict(models[model])
        local["primitives"] = [{"type": "mesh", "resource": "file://%s/data/ycb/%s.obj" % (PACKAGE, name)}]
        problem["objects"].append({"id": short_name(name), "model": local,
                                   "hypotheses": [{"position": position, "orientation": quaternion_from_rpy(*rpy)}]})
        objects.append({"id": short_name(name), "model": model, "name": name})
        result = solve(problem)
        if not result.get("ok"):
            raise SystemExit("solver: %s" % result.get("error"))
        for o, pose in zip(problem["objects"], result["settled_poses"]):
            o["hypotheses"] = [{"position": pose["position"], "orientation": pose["orientation"]}]
        print("dropped %s (valid before the drop settled: %s)" % (name, result.get("valid")))
    settled = [o["hypotheses"][0] for o in problem["objects"]]
    check = solve(problem)
    print("settled pile valid: %s, jitter %.4f m" % (check.get("valid"), check.get("jitter", float("nan"))))
    names = [o["name"] for o in objects]
    truth = []
    for o, pose in zip(objects, settled):
        truth.append({"id": o["id"], "model": o["model"], "topic": "/perception/" + o["id"],
                      "pose": {"position": [round(v, 5) for v in pose["position"]],
                               "orientation": [round(v, 6) for v in pose["orientation"]]}})
    scene = {
        "object_models": models,
        "object_topics": [t["topic"] for t in truth],
        "sync": "stamp",
        "max_rate_hz": 0.5,
        "selection": "max_probability",
        "time_budget_sec": 2.0,
        "max_configurations": 40000,
        "static_world": [{"id": "table", "pose": {"position": [0.0, 0.0, 0.0]}, "primitives": TABLE}],
        "ground_truth": {
            "description": "Eight YCB objects dropped into a pile on a table and settled in ODE",
            "perception": {"position_sigma_m": [PILE_POSITION_SIGMA_M] * 3},
            "objects": truth,
        },
    }
    # The pile for the benchmark (physics_mapper_benchmark reads it without a YAML parser).
    pile = {"table": TABLE, "objects": [{"id": t["id"], "mesh": t["model"][4:], "file": n + ".obj",
                                         "mass_kg": index[n]["mass_kg"], "pose": t["pose"]}
                                        for t, n in zip(truth, names)]}
    with open(os.path.join(PACKAGE, "data", "ycb", "pile.json"), "w") as f:
        json.dump(pile, f, indent=1)
        f.write("\n")
    header = ("# Scene \"ycb\": eight YCB objects (data/ycb/, CC BY 4.0, see data/ycb/LICENSE.md) dropped into\n"
              "# a pile on a table and settled in ODE: the settled poses are the ground truth.\n"
              "# Written by scripts/make_ycb_scene.py (seed %d); the models are meshes of convex parts\n"
              "# ({type: mesh}, see config/default.yaml). Read like config/scenes/table.yaml: every\n"
              "# top-level key but ground_truth is a node parameter; ground_truth feeds the simulated\n"
              "# perception. Settled pile valid when written: %s.\n"
              "# sync: stamp: one search per perception cycle with all eight objects of that cycle;\n"
              "# selection max_probability: a search ends at its first valid configuration (the most probable\n"
              "# one, Algorithm 1's order) instead of going on for less jitter until the budget ends it;\n"
              "# time_budget_sec 2: room for the few settles of eight meshes it takes, and the refinement;\n"
              "# max_configurations 40000: the collision tests of the pile are cheap, its settles are not;\n"
              "# max_rate_hz 0.5: at most one search per 2 s, so that the 2 Hz perception does not stop one.\n"
              "# ground_truth.perception: %g m per axis, a pose estimator refined on the pile's RGB-D\n"
              "# cloud; with 1 cm almost no combination of the touching objects is valid (docs/demo.md,\n"
              "# \"The ycb scene\").\n" % (args.seed, check.get("valid"), PILE_POSITION_SIGMA_M))
    with open(args.output, "w") as f:
        f.write(header)
        yaml.safe_dump(scene, f, default_flow_style=None, sort_keys=False, width=110)
    print("wrote", args.output)


if __name__ == "__main__":
    main()
