"""Figs. 5-6 (Sec. IV-B): the pyramid of three 20 cm cubes mapped by one 1000-particle filter
per cube over 10 iterations, 20 runs. At every iteration the best M particles of each filter are
the hypotheses; we compare C_111 (each filter's best particle) with the configuration the
physics search selects, by the per-object and total centre errors (cm), and test the two error
sets with Kruskal-Wallis (the report: p = 0.0307)."""

import time

import numpy as np

from physics_mapper_demo.errors import configuration_error
from physics_mapper_demo.scene import load_scene

from .perception_rounds import rounds
from .problem import result_positions, scene_problem
from .statistics import kruskal, mean_ci


def problems(scene, models, settings, records):
    """Yields one problem per run and iteration; ``records`` receives what errors need."""
    for run in range(settings["runs"]):
        for iteration, perception, hypotheses in rounds(scene, settings, settings["seed"] + run):
            problem_id = "pyramid/%s/%g/%g/run%02d/it%02d" % (settings["hypothesis_mode"],
                                                               settings["penetration_threshold_m"],
                                                               settings["rotation_sigma_rad"], run, iteration)
            means = [pf.mean() for pf in perception.filters]  # the filters' weighted means, for reference
            resamples = float(np.mean([pf.resamples for pf in perception.filters]))
            records[problem_id] = {"run": run, "iteration": iteration, "hypotheses": hypotheses, "means": means,
                                   "resamples": resamples}
            # With send_estimate, each filter's own mean and covariance go with its hypotheses.
            estimates = [pf.estimate() for pf in perception.filters] if settings.get("send_estimate") else None
            yield scene_problem(problem_id, scene, models, hypotheses, settings["search"],
                                physics={"penetration_threshold_m": settings["penetration_threshold_m"]},
                                estimates=estimates)


def errors_cm(positions, orientations, scene):
    e = configuration_error(positions, orientations, scene.true_positions(), scene.true_orientations())
    return 100.0 * e.mean, 100.0 * e.total


def run(solver, models, settings):
    """@return dict of per-(run, iteration) errors, statistics and timings."""
    scene = load_scene("pyramid", models)
    records = {}  # problem id -> what the errors need (filled by the writer thread)
    started = time.time()
    rows = []
    for problem, result in solver.solve_many(problems(scene, models, settings, records)):
        record = records.pop(problem["id"])
        hypotheses = record["hypotheses"]
        c1 = (np.array([h[0][0] for h in hypotheses]), np.array([h[1][0] for h in hypotheses]))
        chosen = result_positions(result)
        c1_mean, c1_total = errors_cm(c1[0], c1[1], scene)
        ph_mean, ph_total = errors_cm(chosen[0], chosen[1], scene)
        _, filter_mean_total = errors_cm(np.array([m[0] for m in record["means"]]),
                                         np.array([m[1] for m in record["means"]]), scene)
        rows.append({"run": record["run"], "iteration": record["iteration"], "c1_mean": c1_mean,
                     "c1_total": c1_total, "physics_mean": ph_mean, "physics_total": ph_total,
                     "filter_mean_total": filter_mean_total, "resamples": record["resamples"],
                     "valid": result["valid"], "code": "".join(str(r + 1) for r in result["selected_ranks"]),
                     "tested": result["configurations_tested"], "simulated": result["configurations_simulated"],
                     "elapsed_sec": result["elapsed_sec"], "timed_out": result["timed_out"]})
    wall = time.time() - started
    return summarise(rows, settings, wall)


def summarise(rows, settings, wall):
    iterations = range(1, settings["iterations"] + 1)
    per_iteration = []
    for it in iterations:
        sel = [r for r in rows if r["iteration"] == it]
        per_iteration.append({
            "iteration": it,
            "c1_mean": float(np.mean([r["c1_mean"] for r in sel])),
            "physics_mean": float(np.mean([r["physics_mean"] for r in sel])),
            "c1_total": float(np.mean([r["c1_total"] for r in sel])),
            "physics_total": float(np.mean([r["physics_total"] for r in sel])),
            "filter_mean_total": float(np.mean([r["filter_mean_total"] for r in sel])),
            "valid_share": float(np.mean([r["valid"] for r in sel])),
            "changed_share": float(np.mean([r["code"] != "111" for r in sel])),
            "kruskal_total": kruskal([r["c1_total"] for r in sel], [r["physics_total"] for r in sel]),
        })
    c1_total = [r["c1_total"] for r in rows]
    ph_total = [r["physics_total"] for r in rows]
    c1_mean = [r["c1_mean"] for r in rows]
    ph_mean = [r["physics_mean"] for r in rows]
    elapsed = np.array([r["elapsed_sec"] for r in rows])
    return {
        "settings": {k: v for k, v in settings.items()},
        "rows": rows,
        "per_iteration": per_iteration,
        "kruskal_total": kruskal(c1_total, ph_total),
        "kruskal_mean": kruskal(c1_mean, ph_mean),
        # The report's plotted lines are per-iteration means: the test on those 2 x 10 values.
        "kruskal_iteration_means": kruskal([p["c1_total"] for p in per_iteration],
                                           [p["physics_total"] for p in per_iteration]),
        "c1_total_ci": mean_ci(c1_total),
        "physics_total_ci": mean_ci(ph_total),
        "filter_mean_total_ci": mean_ci([r["filter_mean_total"] for r in rows]),
        # Resampling steps per filter by the last iteration (the first update only initialises).
        "resamples_last": float(np.mean([r["resamples"] for r in rows if r["iteration"] == settings["iterations"]])),
        "difference_total_ci": mean_ci(np.subtract(c1_total, ph_total)),
        "better_share": float(np.mean(np.subtract(c1_total, ph_total) > 1e-9)),
        "worse_share": float(np.mean(np.subtract(c1_total, ph_total) < -1e-9)),
        "valid_share": float(np.mean([r["valid"] for r in rows])),
        "changed_share": float(np.mean([r["code"] != "111" for r in rows])),
        "search_ms": {"mean": 1000 * float(np.mean(elapsed)), "median": 1000 * float(np.median(elapsed)),
                      "max": 1000 * float(np.max(elapsed))},
        "tested_mean": float(np.mean([r["tested"] for r in rows])),
        "simulated_mean": float(np.mean([r["simulated"] for r in rows])),
        "timed_out": int(sum(r["timed_out"] for r in rows)),
        "searches": len(rows),
        "wall_sec": wall,
    }


def plot(summary, path_errors, path_times):
    """Fig. 6 (per-iteration mean errors, C_111 blue, physics black) and the search times."""
    import matplotlib.pyplot as plt

    its = [p["iteration"] for p in summary["per_iteration"]]
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6))
    for ax, key, title in ((axes[0], "total", "total configuration error"), (axes[1], "mean", "average object error")):
        ax.plot(its, [p["c1_" + key] for p in summary["per_iteration"]], "b-o", ms=3, label="C_111 (best particles)")
        ax.plot(its, [p["physics_" + key] for p in summary["per_iteration"]], "k-s", ms=3, label="physics selection")
        ax.set_xlabel("particle filter iteration")
        ax.set_ylabel("error (cm)")
        ax.set_title(title)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle("Pyramid of three 20 cm cubes, mean over %d runs (Fig. 6)" % summary["settings"]["runs"], fontsize=10)
    fig.tight_layout()
    fig.savefig(path_errors, dpi=80)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(5, 3))
    ax.hist([1000 * r["elapsed_sec"] for r in summary["rows"]], bins=30, color="0.4")
    ax.set_xlabel("search time (ms)")
    ax.set_ylabel("searches")
    ax.set_title("Pyramid: time per search (%d searches)" % summary["searches"], fontsize=10)
    fig.tight_layout()
    fig.savefig(path_times, dpi=80)
    plt.close(fig)


def run_all(solver, models, settings):
    """The main setting and its sensitivity variants (hypothesis mode, penetration threshold)."""
    main = run(solver, models, settings)
    variants = []
    for mode, threshold, rotation_sigma in settings.get("variants", []):
        variant = dict(settings)
        variant.update({"hypothesis_mode": mode, "penetration_threshold_m": threshold,
                        "rotation_sigma_rad": rotation_sigma})
        variants.append(run(solver, models, variant))
    return {"main": main, "variants": variants}
