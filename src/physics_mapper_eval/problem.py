"""Scene problems for the batch solver (docs/evaluation_protocol.md) from the demo's scenes.

Object models and static compounds come from ``config/default.yaml`` (plus a scene's own
``object_models``) in the format the solver reads directly; hypotheses are the best particles
of the demo's per-object particle filters (Sec. III-A: the robot's beliefs ``(h_k, p_k)``).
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


def model_json(models, name):
    """A model of ``models`` as the solver reads it (color and display fields dropped)."""
    model = models[name]
    if "generator" in model:
        raise ValueError("model '%s' is a static generator, not a dynamic object" % name)
    return {"name": name, "mass": float(model["mass"]), "friction": float(model.get("friction", 0.8)),
            "primitives": copy.deepcopy(model["primitives"])}


def static_world_json(scene, models, ground_plane=True):
    """The scene's static world: each ``static_world`` entry as a generator or primitives."""
    objects = []
    for entry in scene.static_world:
        out = {"id": str(entry["id"]), "pose": copy.deepcopy(entry.get("pose", {"position": [0.0, 0.0, 0.0]}))}
        if "model" in entry:
            model = models[entry["model"]]
            out["friction"] = float(model.get("friction", 0.8))
            if "generator" in model:
                out.update({k: v for k, v in model.items() if k not in ("mass", "friction", "color")})
            else:
                out["primitives"] = copy.deepcopy(model["primitives"])
        else:
            out["primitives"] = copy.deepcopy(entry["primitives"])
            out["friction"] = float(entry.get("friction", 0.8))
        objects.append(out)
    return {"ground_plane": bool(ground_plane), "ground_height_m": 0.0, "objects": objects}


def hypotheses_json(positions, orientations, probabilities):
    """Hypothesis list from arrays (M x 3 m, M x 4 [x, y, z, w], M)."""
    return [{"position": [float(v) for v in p], "orientation": [float(v) for v in q], "probability": float(w)}
            for p, q, w in zip(np.asarray(positions), np.asarray(orientations), np.asarray(probabilities))]


def scene_problem(problem_id, scene, models, hypotheses, search, physics=None, trace=False):
    """One problem: ``hypotheses`` is a list, per scene object, of (positions, orientations,
    probabilities); ``search`` the SearchParameters fields to set."""
    if len(hypotheses) != len(scene.objects):
        raise ValueError("%d hypothesis sets for %d objects" % (len(hypotheses), len(scene.objects)))
    objects = []
    for obj, (positions, orientations, probabilities) in zip(scene.objects, hypotheses):
        objects.append({"id": obj.object_id, "model": model_json(models, obj.model),
                        "hypotheses": hypotheses_json(positions, orientations, probabilities)})
    merged = dict(PHYSICS)
    merged.update(physics or {})
    return {"id": problem_id, "objects": objects, "static_world": static_world_json(scene, models),
            "physics": merged, "search": dict(search), "trace": bool(trace)}


def estimates_hypotheses(estimates):
    """The (positions, orientations, probabilities) of the demo's ObjectEstimate list."""
    return [(e.positions, e.orientations, e.probabilities) for e in estimates]


def result_positions(result, key="poses"):
    """N x 3 positions and N x 4 quaternions of a result's ``poses`` or ``settled_poses``."""
    poses = result[key]
    return (np.array([p["position"] for p in poses], dtype=float),
            np.array([p["orientation"] for p in poses], dtype=float))
