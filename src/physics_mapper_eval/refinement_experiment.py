"""Beyond selection: the physics posterior and the refined poses (docs/design.md, "Physics
posterior and refined poses"). The same protocols and seeds as the report's experiments (the
pyramid's, the same on the stack, the sphere's main variant, the scaling scenes), now with the
core's refinement on; per search we compare the total error of C_1, the filters' weighted
means, the physics selection, the physics-posterior mean and the refined map, and count how
often the map output passes both tests."""

import copy
import time

import numpy as np

from physics_mapper_demo.errors import configuration_error
from physics_mapper_demo.feedback import FeedbackSettings, apply_feedback
from physics_mapper_demo.scene import load_scene

from . import pyramid_experiment, sphere_experiment
from .perception_rounds import last_round, rounds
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


def estimates_of(perception, settings):
    """Each filter's own (mean, covariance) when the protocol sends them (send_estimate), else None."""
    return [pf.estimate() for pf in perception.filters] if settings.get("send_estimate") else None


def sphere_problems(scene, models, settings, variant, records):
    """The sphere protocol (sphere_experiment) with the filter's mean recorded too."""
    for run in range(settings["runs"]):
        for iteration, perception, hypotheses in rounds(scene, settings, settings["seed"] + run,
                                                        sigma_m=variant["sigma_m"], rotation_sigma_rad=0.0):
            problem_id = "refine/sphere/run%02d/it%02d" % (run, iteration)
            records[problem_id] = {"run": run, "iteration": iteration, "hypotheses": hypotheses,
                                   "means": [pf.mean() for pf in perception.filters], "scene": scene}
            problem = scene_problem(problem_id, scene, models, hypotheses, refine_search(settings["search"]),
                                    physics={"penetration_threshold_m": variant["penetration_threshold_m"]},
                                    estimates=estimates_of(perception, settings))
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
                _, perception, hypotheses = last_round(scene, settings, seed)
                search = refine_search(settings["search"])
                search.update(settings["search_by_size"].get(n, {}))
                problem_id = "refine/scaling/%s/run%02d" % (scene.name, run)
                records[problem_id] = {"n": n, "run": run, "iteration": settings["iterations"], "hypotheses": hypotheses,
                                       "means": [pf.mean() for pf in perception.filters], "scene": scene}
                yield scene_problem(problem_id, scene, models, hypotheses, search,
                                    physics={"penetration_threshold_m": settings["penetration_threshold_m"]},
                                    estimates=estimates_of(perception, settings))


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
    # The refinement's target: each object's prior-weighted mean of the hypotheses it is given.
    target = (np.array([np.average(h[0], axis=0, weights=h[2]) for h in hyps]), means[1])
    return {"run": record["run"], "iteration": record["iteration"], "n": record.get("n", len(scene.objects)),
            "target": total_cm(target[0], target[1], scene),
            "c1": total_cm(c1[0], c1[1], scene), "mean": total_cm(means[0], means[1], scene),
            "selection": total_cm(*result_positions(result), scene=scene),
            "posterior": total_cm(*result_positions(result, "posterior_means"), scene=scene),
            "refined": total_cm(refined[0], refined[1], scene),
            "valid": bool(result["valid"]), "refined_valid": bool(result["refined_valid"]),
            "posterior_defined": all(len(p) > 0 for p in result["posterior_probabilities"]),
            "refine_ms": 1000.0 * result["refine_elapsed_sec"],
            "search_ms": 1000.0 * (result["elapsed_sec"] - result["refine_elapsed_sec"]),
            "search_simulated": int(result["configurations_simulated"]),
            "outcome": result["refine_outcome"], "timed_out": bool(result["timed_out"])}


def summarise(rows):
    out = {"searches": len(rows)}
    for key, _ in MAPS:
        out[key] = mean_ci([r[key] for r in rows])
    out["target"] = mean_ci([r["target"] for r in rows])
    out["difference_mean"] = mean_ci([r["mean"] - r["refined"] for r in rows])
    out["difference_c1"] = mean_ci([r["c1"] - r["refined"] for r in rows])
    out["selection_valid"] = float(np.mean([r["valid"] for r in rows]))
    out["refined_valid"] = float(np.mean([r["refined_valid"] for r in rows]))
    out["posterior_defined"] = float(np.mean([r["posterior_defined"] for r in rows]))
    out["refine_ms"] = float(np.mean([r["refine_ms"] for r in rows]))
    out["search_ms"] = float(np.mean([r["search_ms"] for r in rows]))
    out["refine_ms_max"] = float(np.max([r["refine_ms"] for r in rows]))
    # Searches that simulated nothing (every configuration rejected by the volume test alone).
    out["search_simulated_none"] = float(np.mean([r.get("search_simulated", 1) == 0 for r in rows]))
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


def shown_positions(result):
    """The map the node shows: the refined poses when they pass both tests, else the selection."""
    if result["refined_poses"] and result["refined_valid"]:
        return result_positions(result, "refined_poses")
    return result_positions(result)


#: The demo's feedback defaults (physics_mapper_demo.feedback), used by the closed loop here.
FEEDBACK = FeedbackSettings()


def closed_loop(solver, scene, models, settings):
    """The pyramid protocol with the loop closed: after each search the filters are reweighted by
    the physics posterior and re-seeded around the refined poses (the demo's feedback module,
    the same filters and seeds), then observe again. One search at a time: each depends on the
    previous result. @return rows (run, iteration, c1, mean, refined) in cm."""
    s = dict(settings)
    s["search"] = refine_search(settings["search"])
    rows = []
    for run in range(s["runs"]):
        seed = s["seed"] + run
        feedback_rng = np.random.default_rng([seed, 2])
        for iteration, perception, hyps in rounds(scene, s, seed):
            problem = scene_problem("refine/closed/run%02d/it%02d" % (run, iteration), scene, models, hyps,
                                    s["search"], physics={"penetration_threshold_m": s["penetration_threshold_m"]},
                                    estimates=estimates_of(perception, s))
            result = solver.solve(problem)
            means = [pf.mean() for pf in perception.filters]
            rows.append({"run": run, "iteration": iteration,
                         "c1": total_cm(np.array([h[0][0] for h in hyps]), np.array([h[1][0] for h in hyps]), scene),
                         "mean": total_cm(np.array([m[0] for m in means]), np.array([m[1] for m in means]), scene),
                         "refined": total_cm(*shown_positions(result), scene=scene),
                         "refined_valid": bool(result["refined_valid"])})
            refined = [(p["position"], p["orientation"]) for p in result["refined_poses"]]
            apply_feedback(perception.filters, [(h[0], h[2]) for h in hyps], result["posterior_probabilities"],
                           refined, bool(result["refined_valid"]), FEEDBACK, feedback_rng)
    return rows


def summarise_closed(rows):
    its = sorted({r["iteration"] for r in rows})

    def block(rs):
        return {"searches": len(rs), "c1": mean_ci([r["c1"] for r in rs]), "mean": mean_ci([r["mean"] for r in rs]),
                "refined": mean_ci([r["refined"] for r in rs]),
                "refined_valid": float(np.mean([r["refined_valid"] for r in rs]))}

    return {"overall": block(rows), "per_iteration": [dict(block([r for r in rows if r["iteration"] == it]),
                                                           iteration=it) for it in its]}


#: The proposals measured (SearchParameters::propose), on the pyramid protocol and the sphere's,
#: over their first PROPOSAL_RUNS runs (the machine's time: the settled proposals search twice).
PROPOSALS = (("mean", ["mean"]), ("settled", ["settled"]))
PROPOSAL_RUNS = 10


#: The perception sends each filter's own mean and covariance with its hypotheses (the
#: ObjectHypotheses.estimate the demo publishes); the refinement's target. The same protocols
#: without it are rerun for the comparison (``no_estimate``).
SEND_ESTIMATE = True


def run(solver, models, settings):
    """settings: the profile's whole dict (this experiment reuses the others' protocols)."""
    started = time.time()
    settings = copy.deepcopy(settings)
    for key in ("pyramid", "sphere", "scaling"):
        settings[key]["send_estimate"] = SEND_ESTIMATE
    out = {"experiments": {}, "proposal_runs": PROPOSAL_RUNS, "feedback_reseed_fraction": FEEDBACK.reseed_fraction,
           "send_estimate": SEND_ESTIMATE}
    kept = {}
    for name in ("pyramid", "stack"):
        records = {}
        scene = load_scene(name, models)
        rows = run_rows(solver, pyramid_problems(scene, models, settings["pyramid"], records), records)
        kept[name] = rows
        its = sorted({r["iteration"] for r in rows})
        out["experiments"][name] = {"overall": summarise(rows),
                                    "per_iteration": [dict(summarise([r for r in rows if r["iteration"] == it]),
                                                           iteration=it) for it in its]}
    sphere = settings["sphere"]
    records = {}
    rows = run_rows(solver, sphere_problems(load_scene("sphere_groove", models), models, sphere, sphere["variants"][0],
                                            records), records)
    out["experiments"]["sphere_groove"] = {"overall": summarise(rows), "variant": sphere["variants"][0]["name"]}
    kept["sphere_groove"] = rows
    records = {}
    rows = run_rows(solver, scaling_problems(models, settings["scaling"], records), records)
    out["experiments"]["scaling"] = {"by_n": [dict(summarise([r for r in rows if r["n"] == n]), n=n)
                                              for n in sorted({r["n"] for r in rows})]}
    # The loop closed (feedback), on the pyramid's protocol and seeds.
    out["experiments"]["closed_loop"] = summarise_closed(
        closed_loop(solver, load_scene("pyramid", models), models, settings["pyramid"]))
    # Proposed hypotheses, on the pyramid's protocol (the first proposal_runs runs) and the sphere's.
    out["experiments"]["proposals"] = {"none": {k: summarise([r for r in kept[k] if r["run"] < PROPOSAL_RUNS])
                                                for k in ("pyramid", "sphere_groove")}}
    for label, names in PROPOSALS:
        py = dict(settings["pyramid"])
        py["runs"] = min(py["runs"], PROPOSAL_RUNS)
        py["search"] = dict(py["search"], propose_hypotheses=names)
        records = {}
        rows = run_rows(solver, pyramid_problems(load_scene("pyramid", models), models, py, records), records)
        sp = dict(sphere, runs=min(sphere["runs"], PROPOSAL_RUNS))
        sp["search"] = dict(sphere["search"], propose_hypotheses=names)
        records = {}
        sphere_rows = run_rows(solver, sphere_problems(load_scene("sphere_groove", models), models, sp,
                                                       sp["variants"][0], records), records)
        out["experiments"]["proposals"][label] = {"pyramid": summarise(rows), "sphere_groove": summarise(sphere_rows)}
    # The same protocols with the hypotheses alone (no estimate): the pyramid's first
    # proposal_runs runs, the sphere's and the scaling scenes' all; beside them the runs above.
    plain = {key: dict(settings[key], send_estimate=not SEND_ESTIMATE) for key in ("pyramid", "sphere", "scaling")}
    plain["pyramid"]["runs"] = min(plain["pyramid"]["runs"], PROPOSAL_RUNS)
    records = {}
    rows = run_rows(solver, pyramid_problems(load_scene("pyramid", models), models, plain["pyramid"], records), records)
    records = {}
    sphere_rows = run_rows(solver, sphere_problems(load_scene("sphere_groove", models), models, plain["sphere"],
                                                   plain["sphere"]["variants"][0], records), records)
    records = {}
    scaling_rows = run_rows(solver, scaling_problems(models, plain["scaling"], records), records)
    out["experiments"]["no_estimate"] = {
        "pyramid": summarise(rows), "pyramid_same_runs": summarise([r for r in kept["pyramid"] if r["run"] < PROPOSAL_RUNS]),
        "sphere_groove": summarise(sphere_rows),
        "scaling": [dict(summarise([r for r in scaling_rows if r["n"] == n]), n=n)
                    for n in sorted({r["n"] for r in scaling_rows})]}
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
        if name == "pyramid" and "closed_loop" in summary["experiments"]:
            closed = summary["experiments"]["closed_loop"]["per_iteration"]
            ax.plot([p["iteration"] for p in closed], [p["refined"][0] for p in closed], "c--x", ms=3,
                    label="closed loop (refined map, feedback)")
        ax.set_xlabel("particle filter iteration")
        ax.set_ylabel("total error (cm)")
        ax.set_title(name)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle("Total configuration error of each map, mean over the runs (as Fig. 6)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)
