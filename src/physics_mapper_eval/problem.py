"""Scene problems for the batch solver (docs/evaluation_protocol.md) from the demo's scenes.

Object models come from ``config/default.yaml`` (plus a scene's own ``object_models``) and the
static world from the scene file; both are passed to the solver unchanged, where the core's one
schema parser (core::ModelSchema, the node's) reads them. Nothing here knows the schema's rules.
Hypotheses are the best particles of the demo's per-object particle filters (Sec. III-A: the
robot's beliefs ``(h_k, p_k)``).
"""

import copy

import numpy as np

from physics_mapper_demo.scene import load_object_models

#: The core's defaults (docs/design.md), written out so that every problem states them.
PHYSICS = {
    "penetration_threshold_m": 0.005,
    "jitter_threshold": 0.02,
    "settle_time_sec": 0.5,
    "time_step_sec": 0.002,
    "rest_time_sec": 3.0,
    "seed": 0,
}


def default_models():
    """The ``object_models`` of config/default.yaml."""
    return load_object_models()


def used_models(scene, models):
    """The entries of ``models`` that the scene's objects and static world name, unchanged (the
    others need not be loadable by the solver, e.g. meshes given as package:// URIs)."""
    names = [obj.model for obj in scene.objects] + [e["model"] for e in scene.static_world if "model" in e]
    missing = sorted(set(n for n in names if n not in models))
    if missing:
        raise ValueError("models %s are not in object_models" % ", ".join(missing))
    return {name: copy.deepcopy(models[name]) for name in sorted(set(names))}


def hypotheses_json(positions, orientations, probabilities):
    """Hypothesis list from arrays (M x 3 m, M x 4 [x, y, z, w], M)."""
    return [{"position": [float(v) for v in p], "orientation": [float(v) for v in q], "probability": float(w)}
            for p, q, w in zip(np.asarray(positions), np.asarray(orientations), np.asarray(probabilities))]


def estimate_json(position, orientation, covariance):
    """An object's ``estimate`` list (geometry_msgs/PoseWithCovariance: 36 values row-major,
    REP-103 order) from a filter's mean position, mean quaternion [x, y, z, w] and 6x6 covariance."""
    return [{"position": [float(v) for v in position], "orientation": [float(v) for v in orientation],
             "covariance": [float(v) for v in np.asarray(covariance, dtype=float).reshape(36)]}]


def scene_problem(problem_id, scene, models, hypotheses, search, physics=None, trace=False, estimates=None):
    """One problem: ``hypotheses`` is a list, per scene object, of (positions, orientations,
    probabilities); ``search`` the SearchParameters fields to set; ``estimates`` optionally, per
    object, the filter's (mean position, mean quaternion, 6x6 covariance)."""
    if len(hypotheses) != len(scene.objects):
        raise ValueError("%d hypothesis sets for %d objects" % (len(hypotheses), len(scene.objects)))
    if estimates is not None and len(estimates) != len(scene.objects):
        raise ValueError("%d estimates for %d objects" % (len(estimates), len(scene.objects)))
    objects = []
    for i, (obj, (positions, orientations, probabilities)) in enumerate(zip(scene.objects, hypotheses)):
        objects.append({"id": obj.object_id, "model": obj.model,
                        "hypotheses": hypotheses_json(positions, orientations, probabilities)})
        if estimates is not None:
            objects[-1]["estimate"] = estimate_json(*estimates[i])
    merged = dict(PHYSICS)
    merged.update(physics or {})
    static_world = {"ground_plane": True, "ground_height_m": 0.0, "objects": copy.deepcopy(list(scene.static_world))}
    return {"id": problem_id, "object_models": used_models(scene, models), "objects": objects,
            "static_world": static_world, "physics": merged, "search": dict(search), "trace": bool(trace)}


def estimates_hypotheses(estimates):
    """The (positions, orientations, probabilities) of the demo's ObjectEstimate list."""
    return [(e.positions, e.orientations, e.probabilities) for e in estimates]


def result_positions(result, key="poses"):
    """N x 3 positions and N x 4 quaternions of a result's ``poses`` or ``settled_poses``."""
    poses = result[key]
    return (np.array([p["position"] for p in poses], dtype=float),
            np.array([p["orientation"] for p in poses], dtype=float))
