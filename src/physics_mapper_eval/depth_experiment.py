"""Beyond the report: visual validation with a depth image (docs/design.md, "Depth fit").

The same hypotheses are searched twice, without the depth term (the report's ``min_jitter``)
and with it (``best_fit`` against an image of the true scene from the demo's simulated depth
camera, physics_mapper_demo.depth_camera: its own numpy ray casting, noise 1.5 mm * z^2, missing
pixels at edges and grazing angles; a new noise draw per search). Refinement is on in both, so
each row compares C_111, the filters' weighted means, the selection and the refined map.

- ``pyramid`` and ``stack``: the pyramid protocol (Figs. 5-6: sigma 3 cm, 3 degrees, M = 10 top
  particles, 2 cm penetration threshold), every iteration of every run.
- ``table``: the scaling protocol on config/scenes/table.yaml (10 objects, M = 5 spread
  particles, 10 s budget), one search after the last iteration.
- ``flips``: the demo as it runs (demo.launch, 2 Hz for 60 s: the demo's perception, the node's
  defaults and the scene file's overrides), one search per cycle, and how often the selection
  flips between consecutive cycles (physics_mapper_demo.selection_flips).
"""

import copy
import time

import numpy as np

from physics_mapper_demo.depth_camera import DepthCameraSettings, SimulatedDepthCamera
from physics_mapper_demo.perception import PerceptionSettings, SimulatedPerception
from physics_mapper_demo.scene import load_scene
from physics_mapper_demo.selection_flips import count_flips

from .perception_rounds import rounds
from .problem import result_positions, scene_problem
from .refinement_experiment import REFINE_TIME_LIMIT_SEC, total_cm
from .statistics import mean_ci

#: Runs per protocol (full, quick) and the demo replica's cycles.
RUNS = {"full": {"pyramid": 10, "stack": 10, "table": 10, "flip_cycles": 120, "flip_seeds": 2},
        "quick": {"pyramid": 2, "stack": 2, "table": 1, "flip_cycles": 20, "flip_seeds": 1}}
#: The node's defaults (config/default.yaml) for the demo replica.
NODE_SEARCH = {"time_budget_sec": 1.0, "max_configurations": 10000, "probability_threshold": 0.0,
               "normalise_probabilities": False, "refine": True, "refine_time_limit_sec": 0.5}
#: The maps of each row, in the page's order.
MAPS = (("c1", "C_111 (best particles)"), ("mean", "filters' weighted means"),
        ("selection", "selection, no depth"), ("refined", "refined map, no depth"),
        ("selection_depth", "selection, depth (best_fit)"), ("refined_depth", "refined map, depth"))


def depth_json(camera, image):
    """The solver's "depth" of one image (NaN, no return, as 0; 0.1 mm steps keep lines short)."""
    values = np.where(np.isfinite(image), np.round(image.astype(float), 4), 0.0)
    return {"camera": {"fx": camera.fx, "fy": camera.fy, "cx": camera.cx, "cy": camera.cy,
                       "width": camera.settings.width, "height": camera.settings.height,
                       "pose": {"position": camera.position.tolist(), "orientation": camera.orientation.tolist()}},
            "image": values.ravel().tolist()}


def paired(problem_id, scene, models, hypotheses, search, physics, depth):
    """The problem without and with the depth term (same hypotheses)."""
    plain = scene_problem(problem_id + "/plain", scene, models, hypotheses, search, physics=physics)
    with_depth = scene_problem(problem_id + "/depth", scene, models, hypotheses, dict(search, selection="best_fit"),
                               physics=physics)
    with_depth["depth"] = depth
    return [plain, with_depth]


def refined_search(search, time_limit=REFINE_TIME_LIMIT_SEC):
    out = dict(search)
    out.update({"refine": True, "refine_time_limit_sec": time_limit})
    return out


def camera_for(scene, models, seed):
    parameters = scene.node_parameters
    return SimulatedDepthCamera(scene, models, DepthCameraSettings(seed=seed),
                                bool(parameters.get("ground_plane", True)), float(parameters.get("ground_height_m", 0.0)))


def protocol_problems(scene, models, settings, runs, every_iteration, records):
    """Pairs of problems of the pyramid (every_iteration) or scaling protocol on ``scene``."""
    search = refined_search(settings["search"])
    physics = {"penetration_threshold_m": settings["penetration_threshold_m"]}
    for run in range(runs):
        seed = settings["seed"] + run
        camera = camera_for(scene, models, seed)
        for iteration, perception, hypotheses in rounds(scene, settings, seed, last_only=not every_iteration):
            problem_id = "depth/%s/run%02d/it%02d" % (scene.name, run, iteration)
            records[problem_id] = {"run": run, "iteration": iteration, "hypotheses": hypotheses,
                                   "means": [pf.mean() for pf in perception.filters]}
            for problem in paired(problem_id, scene, models, hypotheses, search, physics,
                                  depth_json(camera, camera.capture())):
                yield problem


def shown(result):
    """The map the node shows: the refined poses when they pass both tests, else the selection."""
    return result_positions(result, "refined_poses") if result["refined_poses"] and result["refined_valid"] \
        else result_positions(result)


def protocol_rows(solver, generator, records, scene):
    rows, pending = [], {}
    for problem, result in solver.solve_many(generator):
        base, kind = problem["id"].rsplit("/", 1)
        pending.setdefault(base, {})[kind] = result
        if len(pending[base]) < 2:
            continue
        record, pair = records.pop(base), pending.pop(base)
        hyps = record["hypotheses"]
        c1 = (np.array([h[0][0] for h in hyps]), np.array([h[1][0] for h in hyps]))
        means = (np.array([m[0] for m in record["means"]]), np.array([m[1] for m in record["means"]]))
        plain, depth = pair["plain"], pair["depth"]
        rows.append({"run": record["run"], "iteration": record["iteration"],
                     "c1": total_cm(c1[0], c1[1], scene), "mean": total_cm(means[0], means[1], scene),
                     "selection": total_cm(*result_positions(plain), scene=scene),
                     "refined": total_cm(*shown(plain), scene=scene),
                     "selection_depth": total_cm(*result_positions(depth), scene=scene),
                     "refined_depth": total_cm(*shown(depth), scene=scene),
                     "valid": bool(plain["valid"]), "valid_depth": bool(depth["valid"]),
                     "same": plain["selected"] == depth["selected"], "depth_fit": depth["depth_fit"],
                     "search_ms": 1000.0 * (plain["elapsed_sec"] - plain["refine_elapsed_sec"]),
                     "search_ms_depth": 1000.0 * (depth["elapsed_sec"] - depth["refine_elapsed_sec"]),
                     "timed_out": int(plain["timed_out"]) + int(depth["timed_out"])})
    return rows


def summarise(rows):
    out = {"searches": len(rows)}
    for key, _ in MAPS:
        out[key] = mean_ci([r[key] for r in rows])
    out["difference_selection"] = mean_ci([r["selection"] - r["selection_depth"] for r in rows])
    out["difference_refined"] = mean_ci([r["refined"] - r["refined_depth"] for r in rows])
    out["valid"] = float(np.mean([r["valid"] for r in rows]))
    out["valid_depth"] = float(np.mean([r["valid_depth"] for r in rows]))
    out["same"] = float(np.mean([r["same"] for r in rows]))
    fits = [r["depth_fit"] for r in rows if r["depth_fit"] >= 0.0]
    out["depth_fit"] = float(np.mean(fits)) if fits else -1.0
    out["search_ms"] = float(np.mean([r["search_ms"] for r in rows]))
    out["search_ms_depth"] = float(np.mean([r["search_ms_depth"] for r in rows]))
    out["timed_out"] = int(sum(r["timed_out"] for r in rows))
    return out


def flip_problems(scene, models, cycles, seed, records):
    """The demo replica: the demo's perception (scene overrides, M = 5 best particles), one pair
    of searches per cycle with the node's defaults and the scene file's overrides."""
    settings = PerceptionSettings()
    settings.update(scene.perception_overrides)
    settings.seed = seed
    perception = SimulatedPerception(scene, settings.validate())
    camera = camera_for(scene, models, seed)
    search = dict(NODE_SEARCH)
    physics = {k: scene.node_parameters[k] for k in ("penetration_threshold_m", "jitter_threshold", "settle_time_sec")
               if k in scene.node_parameters}
    for cycle in range(cycles):
        estimates = perception.step()
        hypotheses = [(e.positions, e.orientations, e.probabilities) for e in estimates]
        problem_id = "flips/%s/seed%d/cycle%03d" % (scene.name, seed, cycle)
        records[problem_id] = {"cycle": cycle, "c1": ([e.positions[0] for e in estimates],
                                                      [e.orientations[0] for e in estimates])}
        for problem in paired(problem_id, scene, models, hypotheses, search, physics,
                              depth_json(camera, camera.capture())):
            yield problem


def flip_run(solver, scene, models, cycles, seed):
    records, pending = {}, {}
    maps = {"plain": [], "depth": [], "c1": []}
    for problem, result in solver.solve_many(flip_problems(scene, models, cycles, seed, records)):
        base, kind = problem["id"].rsplit("/", 1)
        pending.setdefault(base, {})[kind] = result
        if len(pending[base]) == 2:
            # The perception alone: how far each filter's best particle moves between cycles.
            maps["c1"].append((True,) + records.pop(base)["c1"])
            for k, r in pending.pop(base).items():
                positions, orientations = result_positions(r)  # the selection, as the node counts it
                maps[k].append((bool(r["valid"]), positions, orientations))
    return {k: count_flips(v) for k, v in maps.items()}


def run(solver, models, settings, profile_name=None):
    """settings: the profile's whole dict (this experiment reuses the pyramid and scaling protocols);
    profile_name: full or quick (default: quick when the pyramid has fewer runs than full's)."""
    from .settings import FULL
    if profile_name is None:
        profile_name = "quick" if settings["pyramid"]["runs"] < FULL["pyramid"]["runs"] else "full"
    runs = RUNS[profile_name]
    started = time.time()
    out = {"experiments": {}, "flips": {}, "runs": runs}
    for name in ("pyramid", "stack"):
        scene = load_scene(name, models)
        records = {}
        rows = protocol_rows(solver, protocol_problems(scene, models, settings["pyramid"], runs[name], True, records),
                             records, scene)
        out["experiments"][name] = summarise(rows)
    table = load_scene("table", models)
    scaling = copy.deepcopy(settings["scaling"])
    records = {}
    rows = protocol_rows(solver, protocol_problems(table, models, scaling, runs["table"], False, records), records,
                         table)
    out["experiments"]["table"] = summarise(rows)
    for name in ("pyramid", "stack", "table"):
        scene = load_scene(name, models)
        # The 10-object table takes the whole 1 s budget per search: one seed.
        seeds = 1 if name == "table" else runs["flip_seeds"]
        out["flips"][name] = [dict(flip_run(solver, scene, models, runs["flip_cycles"], seed), seed=seed)
                              for seed in range(seeds)]
    out["wall_sec"] = time.time() - started
    out["settings"] = {"pyramid": {k: settings["pyramid"][k] for k in ("sigma_m", "hypotheses", "hypothesis_mode",
                                                                      "penetration_threshold_m", "iterations")},
                       "table": {k: scaling[k] for k in ("sigma_m", "hypotheses", "hypothesis_mode",
                                                         "penetration_threshold_m", "iterations")}}
    return out
