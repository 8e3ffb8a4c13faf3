"""Figs. 7-8 (Sec. IV-C): a 5 cm sphere at the minimum of a V-groove, mapped by a particle
filter with large noise, 20 runs. Without the simulator the map is C_1 (the filter's best
particle); with it, the search's selection at its settled pose: a sphere on a slope is never
stable, so the search falls back to the most probable collision-free hypothesis and reports
where the simulator lets it come to rest (``settled_poses``, the damped rest pose), which is
the report's "the valid configuration ... is the sphere resting at the groove's minima"."""

import time

import numpy as np

from physics_mapper_demo.scene import load_scene

from .perception_rounds import rounds
from .problem import result_positions, scene_problem
from .statistics import kruskal, mean_ci, wilcoxon


def problems(scene, models, settings, variant, records):
    for run in range(settings["runs"]):
        for iteration, _, hypotheses in rounds(scene, settings, settings["seed"] + run, sigma_m=variant["sigma_m"],
                                               rotation_sigma_rad=0.0):
            problem_id = "sphere/%s/run%02d/it%02d" % (variant["name"], run, iteration)
            records[problem_id] = {"run": run, "iteration": iteration, "hypotheses": hypotheses}
            problem = scene_problem(problem_id, scene, models, hypotheses, settings["search"],
                                    physics={"penetration_threshold_m": variant["penetration_threshold_m"]})
            lengthen_groove(problem, settings["groove_length_m"])
            yield problem


def lengthen_groove(problem, length):
    """The groove of config/default.yaml is 0.3 m long (along x); Fig. 7 draws its cross-section,
    a groove without ends. With sigma = 10 cm a sphere mapped past an end would fall off it onto
    the ground, which is not the report's situation, so the evaluation lengthens it."""
    for entry in problem["static_world"]["objects"]:
        if entry.get("generator") == "v_groove":
            entry["width"] = float(length)


def run_variant(solver, scene, models, settings, variant):
    truth = scene.true_positions()[0]
    records = {}
    rows = []
    for problem, result in solver.solve_many(problems(scene, models, settings, variant, records)):
        record = records.pop(problem["id"])
        c1 = record["hypotheses"][0][0][0]
        settled = result_positions(result, "settled_poses")[0][0]
        chosen = result_positions(result, "poses")[0][0]
        rows.append({"run": record["run"], "iteration": record["iteration"],
                     "c1": 100.0 * float(np.linalg.norm(c1 - truth)),
                     "selected": 100.0 * float(np.linalg.norm(chosen - truth)),
                     "settled": 100.0 * float(np.linalg.norm(settled - truth)),
                     "settled_lateral": 100.0 * float(np.linalg.norm((settled - truth)[1:])),
                     "c1_lateral": 100.0 * float(np.linalg.norm((c1 - truth)[1:])),
                     "valid": result["valid"], "fallback": result["fallback"],
                     "all_collide": result["rejected_collision"] == result["configurations_tested"],
                     "elapsed_sec": result["elapsed_sec"]})
    last = [r for r in rows if r["iteration"] == settings["iterations"]]
    per_iteration = []
    for it in range(1, settings["iterations"] + 1):
        sel = [r for r in rows if r["iteration"] == it]
        per_iteration.append({"iteration": it, "c1": float(np.mean([r["c1"] for r in sel])),
                              "settled": float(np.mean([r["settled"] for r in sel])),
                              "all_collide": float(np.mean([r["all_collide"] for r in sel]))})
    c1 = [r["c1"] for r in rows]
    settled = [r["settled"] for r in rows]
    return {"variant": variant, "rows": rows, "per_iteration": per_iteration,
            "c1_ci": mean_ci(c1), "settled_ci": mean_ci(settled),
            "last_c1_ci": mean_ci([r["c1"] for r in last]), "last_settled_ci": mean_ci([r["settled"] for r in last]),
            "last_c1_lateral": float(np.mean([r["c1_lateral"] for r in last])),
            "last_settled_lateral": float(np.mean([r["settled_lateral"] for r in last])),
            "kruskal_last": kruskal([r["c1"] for r in last], [r["settled"] for r in last]),
            "wilcoxon_all": wilcoxon(np.subtract(c1, settled)),
            "better_share": float(np.mean(np.subtract(c1, settled) > 1e-9)),
            "valid_share": float(np.mean([r["valid"] for r in rows])),
            "all_collide_share": float(np.mean([r["all_collide"] for r in rows])),
            "search_ms": 1000.0 * float(np.mean([r["elapsed_sec"] for r in rows])),
            "searches": len(rows)}


def run(solver, models, settings):
    """Each variant of ``settings['variants']``: {name, sigma_m, penetration_threshold_m}."""
    scene = load_scene("sphere_groove", models)
    started = time.time()
    variants = [run_variant(solver, scene, models, settings, v) for v in settings["variants"]]
    return {"settings": settings, "variants": variants, "wall_sec": time.time() - started,
            "truth": scene.true_positions()[0].tolist()}


def plot(summary, path):
    """Fig. 8: error with and without the simulator, per iteration and at the last iteration."""
    import matplotlib.pyplot as plt

    main = summary["variants"][0]
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6))
    its = [p["iteration"] for p in main["per_iteration"]]
    axes[0].plot(its, [p["c1"] for p in main["per_iteration"]], "b-o", ms=3, label="without (C_1)")
    axes[0].plot(its, [p["settled"] for p in main["per_iteration"]], "k-s", ms=3, label="with (settled selection)")
    axes[0].set_xlabel("particle filter iteration")
    axes[0].set_ylabel("sphere centre error (cm)")
    axes[0].set_title("mean over %d runs" % summary["settings"]["runs"], fontsize=10)
    axes[0].grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    last = [r for r in main["rows"] if r["iteration"] == summary["settings"]["iterations"]]
    axes[1].boxplot([[r["c1"] for r in last], [r["settled"] for r in last]])
    axes[1].set_xticks([1, 2])
    axes[1].set_xticklabels(["without (C_1)", "with (settled)"])
    axes[1].set_ylabel("error (cm)")
    axes[1].set_title("iteration %d, %d runs" % (summary["settings"]["iterations"], len(last)), fontsize=10)
    fig.suptitle("5 cm sphere in a V-groove, sigma = %.0f cm (Fig. 8)" % (100 * main["variant"]["sigma_m"]),
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)
