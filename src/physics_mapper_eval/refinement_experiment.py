"""Beyond selection: the physics posterior and the refined poses (docs/design.md, "Physics
posterior and refined poses"). The same protocols and seeds as the report's experiments (the
pyramid's, the same on the stack, the sphere's main variant, the scaling scenes), now with the
core's refinement on; per search we compare the total error of C_1, the filters' weighted
means, the physics selection, the physics-posterior mean and the refined map, and count how
often the map output passes both tests."""

import time

import numpy as np

from physics_mapper_demo.errors import configuration_error
from physics_mapper_demo.perception import PerceptionSettings, SimulatedPerception
from physics_mapper_demo.scene import load_scene

from . import pyramid_experiment, sphere_experiment
from .hypothesis_sets import scene_hypotheses
from .problem import result_positions, scene_problem
from .scene_generators import scaling_scenes
from .statistics import mean_ci

#: The maps compared, in the page's order: (row key, label).
MAPS = (("c1", "C_1 (best particles)"), ("mean", "filters' weighted means"), ("selection", "physics selection"),
        ("posterior", "physics-posterior mean"), ("refined", "refined map"))


def total_cm(positions, orientations, scene):
    e = configuration_error(positions, orientations, scene.true_positions(), scene.true_orientations())
    return 100.0 * e.total


#: Refinement's own wall-time limit here (the node's default is 0.5 s): generous, so that the
#: iteration limit, not the machine's load, ends it and a rerun gives the same numbers.
REFINE_TIME_LIMIT_SEC = 5.0


def refine_search(search):
    out = dict(search)
    out["refine"] = True
    out["refine_time_limit_sec"] = REFINE_TIME_LIMIT_SEC
    return out


def sphere_problems(scene, models, settings, variant, records):
    """The sphere protocol (sphere_experiment) with the filter's mean recorded too."""
    for run in range(settings["runs"]):
        seed = settings["seed"] + run
        perception = SimulatedPerception(scene, PerceptionSettings(
            seed=seed, num_particles=settings["particles"], num_hypotheses=settings["hypotheses"],
            position_sigma_m=[variant["sigma_m"]] * 3, rotation_sigma_rad=[0.0] * 3))
        pick = np.random.default_rng([seed, 1])
        for iteration in range(settings["iterations"]):
            perception.step()
            hypotheses = scene_hypotheses(perception, settings["hypotheses"], settings["hypothesis_mode"], pick)
            problem_id = "refine/sphere/run%02d/it%02d" % (run, iteration + 1)
            records[problem_id] = {"run": run, "iteration": iteration + 1, "hypotheses": hypotheses,
                                   "means": [pf.mean() for pf in perception.filters], "scene": scene}
            problem = scene_problem(problem_id, scene, models, hypotheses, refine_search(settings["search"]),
                                    physics={"penetration_threshold_m": variant["penetration_threshold_m"]})
            sphere_experiment.lengthen_groove(problem, settings["groove_length_m"])
            yield problem


def scaling_problems(models, settings, records):
    """The scaling protocol (scaling_experiment): one search after the last iteration."""
    index = 0
    for n, scene_list in sorted(scaling_scenes().items()):
        for scene in scene_list:
            index += 1
            for run in range(settings["runs"]):
                seed = settings["seed"] + 100 * index + run
                perception = SimulatedPerception(scene, PerceptionSettings(
                    seed=seed, num_particles=settings["particles"], num_hypotheses=settings["hypotheses"],
                    position_sigma_m=[settings["sigma_m"]] * 3, rotation_sigma_rad=[settings["rotation_sigma_rad"]] * 3))
                for _ in range(settings["iterations"]):
                    perception.step()
                hypotheses = scene_hypotheses(perception, settings["hypotheses"], settings["hypothesis_mode"],
                                              np.random.default_rng([seed, 1]))
                search = refine_search(settings["search"])
                search.update(settings["search_by_size"].get(n, {}))
                problem_id = "refine/scaling/%s/run%02d" % (scene.name, run)
                records[problem_id] = {"n": n, "run": run, "iteration": settings["iterations"], "hypotheses": hypotheses,
                                       "means": [pf.mean() for pf in perception.filters], "scene": scene}
                yield scene_problem(problem_id, scene, models, hypotheses, search,
                                    physics={"penetration_threshold_m": settings["penetration_threshold_m"]})


def pyramid_problems(scene, models, settings, records):
    """The pyramid protocol (pyramid_experiment) on `scene`, with refinement on."""
    s = dict(settings)
    s["search"] = refine_search(settings["search"])
    for problem in pyramid_experiment.problems(scene, models, s, records):
        records[problem["id"]]["scene"] = scene
        yield problem


def row(record, result):
    scene = record["scene"]
    hyps = record["hypotheses"]
    c1 = (np.array([h[0][0] for h in hyps]), np.array([h[1][0] for h in hyps]))
    means = (np.array([m[0] for m in record["means"]]), np.array([m[1] for m in record["means"]]))
    # The refined map as the node shows it: the refined poses when they pass both tests, else the
    # selection (or fallback).
    shown = result["refined_poses"] and result["refined_valid"]
    refined = result_positions(result, "refined_poses") if shown else result_positions(result)
    return {"run": record["run"], "iteration": record["iteration"], "n": record.get("n", len(scene.objects)),
            "c1": total_cm(c1[0], c1[1], scene), "mean": total_cm(means[0], means[1], scene),
            "selection": total_cm(*result_positions(result), scene=scene),
            "posterior": total_cm(*result_positions(result, "posterior_means"), scene=scene),
            "refined": total_cm(refined[0], refined[1], scene),
            "valid": bool(result["valid"]), "refined_valid": bool(result["refined_valid"]),
            "posterior_defined": all(len(p) > 0 for p in result["posterior_probabilities"]),
            "refine_ms": 1000.0 * result["refine_elapsed_sec"],
            "search_ms": 1000.0 * (result["elapsed_sec"] - result["refine_elapsed_sec"]),
            "outcome": result["refine_outcome"], "timed_out": bool(result["timed_out"])}


def summarise(rows):
    out = {"searches": len(rows)}
    for key, _ in MAPS:
        out[key] = mean_ci([r[key] for r in rows])
    out["difference_mean"] = mean_ci([r["mean"] - r["refined"] for r in rows])
    out["difference_c1"] = mean_ci([r["c1"] - r["refined"] for r in rows])
    out["selection_valid"] = float(np.mean([r["valid"] for r in rows]))
    out["refined_valid"] = float(np.mean([r["refined_valid"] for r in rows]))
    out["posterior_defined"] = float(np.mean([r["posterior_defined"] for r in rows]))
    out["refine_ms"] = float(np.mean([r["refine_ms"] for r in rows]))
    out["search_ms"] = float(np.mean([r["search_ms"] for r in rows]))
    out["refine_ms_max"] = float(np.max([r["refine_ms"] for r in rows]))
    out["timed_out"] = int(sum(r["timed_out"] for r in rows))
    outcomes = {}
    for r in rows:
        outcomes[r["outcome"]] = outcomes.get(r["outcome"], 0) + 1
    out["outcomes"] = outcomes
    return out


def run_rows(solver, generator, records):
    rows = []
    for problem, result in solver.solve_many(generator):
        rows.append(row(records.pop(problem["id"]), result))
    return rows


def run(solver, models, settings):
    """settings: the profile's whole dict (this experiment reuses the others' protocols)."""
    started = time.time()
    out = {"experiments": {}}
    for name in ("pyramid", "stack"):
        records = {}
        scene = load_scene(name, models)
        rows = run_rows(solver, pyramid_problems(scene, models, settings["pyramid"], records), records)
        its = sorted({r["iteration"] for r in rows})
        out["experiments"][name] = {"overall": summarise(rows),
                                    "per_iteration": [dict(summarise([r for r in rows if r["iteration"] == it]),
                                                           iteration=it) for it in its]}
    sphere = settings["sphere"]
    records = {}
    rows = run_rows(solver, sphere_problems(load_scene("sphere_groove", models), models, sphere, sphere["variants"][0],
                                            records), records)
    out["experiments"]["sphere_groove"] = {"overall": summarise(rows), "variant": sphere["variants"][0]["name"]}
    records = {}
    rows = run_rows(solver, scaling_problems(models, settings["scaling"], records), records)
    out["experiments"]["scaling"] = {"by_n": [dict(summarise([r for r in rows if r["n"] == n]), n=n)
                                              for n in sorted({r["n"] for r in rows})]}
    out["wall_sec"] = time.time() - started
    out["settings"] = {"pyramid_runs": settings["pyramid"]["runs"], "scaling_runs": settings["scaling"]["runs"]}
    return out


def plot(summary, path):
    """Fig. 6's style: per-iteration mean total error of each map on the pyramid and the stack."""
    import matplotlib.pyplot as plt

    styles = {"c1": "b-o", "mean": "g-^", "selection": "k-s", "posterior": "m-d", "refined": "r-*"}
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6))
    for ax, name in zip(axes, ("pyramid", "stack")):
        per = summary["experiments"][name]["per_iteration"]
        its = [p["iteration"] for p in per]
        for key, label in MAPS:
            ax.plot(its, [p[key][0] for p in per], styles[key], ms=3, label=label)
        ax.set_xlabel("particle filter iteration")
        ax.set_ylabel("total error (cm)")
        ax.set_title(name)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle("Total configuration error of each map, mean over the runs (as Fig. 6)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)
