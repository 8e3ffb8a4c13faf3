"""Beyond the report: does the benefit grow with the number of objects? (Sec. IV-B claims it
"accumulate[s] as the number of objects in the scene increase" but shows only three.)

Scenes of 3, 6, 10 and 20 objects (:mod:`.scene_generators`: stacks, pyramids, cluttered
tables), each mapped by the demo's particle filters; after the last iteration we compare the
total configuration error of C_1 (each filter's best particle) with the physics selection, per
run, and count how often C_1 itself is physically impossible (the root of Algorithm 1 is
rejected). Large scenes cannot be enumerated (M^N configurations): the anytime search stops at
its node limit or time budget, both reported.
"""

import time

import numpy as np

from physics_mapper_demo.errors import configuration_error

from .perception_rounds import last_round
from .problem import result_positions, scene_problem
from .scene_generators import scaling_scenes
from .statistics import mean_ci, share_ci, wilcoxon


def problems(scenes, models, settings, records):
    index = 0
    for n, scene_list in sorted(scenes.items()):
        for scene in scene_list:
            index += 1
            for run in range(settings["runs"]):
                seed = settings["seed"] + 100 * index + run  # one stream per scene and run
                _, _, hypotheses = last_round(scene, settings, seed)
                search = dict(settings["search"])
                search.update(settings["search_by_size"].get(n, {}))
                problem_id = "scaling/%s/run%02d" % (scene.name, run)
                records[problem_id] = {"n": n, "scene": scene, "run": run, "hypotheses": hypotheses}
                yield scene_problem(problem_id, scene, models, hypotheses, search, trace=True,
                                    physics={"penetration_threshold_m": settings["penetration_threshold_m"]})


def total_cm(positions, orientations, scene):
    e = configuration_error(positions, orientations, scene.true_positions(), scene.true_orientations())
    return 100.0 * e.total


def run(solver, models, settings):
    scenes = scaling_scenes()
    started = time.time()
    records = {}
    rows = []
    for problem, result in solver.solve_many(problems(scenes, models, settings, records)):
        record = records.pop(problem["id"])
        scene = record["scene"]
        hyps = record["hypotheses"]
        c1 = (np.array([h[0][0] for h in hyps]), np.array([h[1][0] for h in hyps]))
        # A search cut by its wall-clock budget before its first test (possible on a loaded
        # machine) has an empty trace: C_1's verdict is then unknown, counted as neither.
        root = result["trace"][0] if result["trace"] else {"outcome": "unknown"}
        rows.append({"n": record["n"], "scene": scene.name, "run": record["run"],
                     "c1_total": total_cm(c1[0], c1[1], scene),
                     "physics_total": total_cm(*result_positions(result, "poses"), scene=scene),
                     "settled_total": total_cm(*result_positions(result, "settled_poses"), scene=scene),
                     "c1_impossible": root["outcome"] not in ("valid", "unknown"), "c1_collision": root["outcome"] == "collision",
                     "valid": result["valid"], "fallback": result["fallback"],
                     "tested": result["configurations_tested"], "elapsed_sec": result["elapsed_sec"],
                     "timed_out": result["timed_out"], "node_limit": result["node_limit_reached"]})
    return summarise(rows, settings, time.time() - started)


def summarise(rows, settings, wall):
    groups = []
    keys = sorted({(r["n"], r["scene"]) for r in rows}) + sorted({(r["n"], "all") for r in rows})
    for n, name in keys:
        sel = [r for r in rows if r["n"] == n and (name == "all" or r["scene"] == name)]
        c1 = np.array([r["c1_total"] for r in sel])
        ph = np.array([r["physics_total"] for r in sel])
        st = np.array([r["settled_total"] for r in sel])
        impossible = sum(r["c1_impossible"] for r in sel)
        groups.append({
            "n": n, "scene": name, "runs": len(sel),
            "c1_ci": mean_ci(c1), "physics_ci": mean_ci(ph), "settled_ci": mean_ci(st),
            "gain_ci": mean_ci(c1 - ph), "gain_settled_ci": mean_ci(c1 - st),
            "gain_per_object_ci": mean_ci((c1 - ph) / n),
            # Where the gain comes from: runs with a valid selection and runs left with the fallback.
            "gain_valid_ci": mean_ci([r["c1_total"] - r["physics_total"] for r in sel if r["valid"]]),
            "gain_fallback_ci": mean_ci([r["c1_total"] - r["physics_total"] for r in sel if not r["valid"]]),
            "wilcoxon": wilcoxon(c1 - ph),
            "c1_impossible": share_ci(impossible, len(sel)),
            "c1_collision_share": float(np.mean([r["c1_collision"] for r in sel])),
            "valid_share": float(np.mean([r["valid"] for r in sel])),
            "better_share": float(np.mean(c1 - ph > 1e-9)), "worse_share": float(np.mean(c1 - ph < -1e-9)),
            "tested_mean": float(np.mean([r["tested"] for r in sel])),
            "search_ms_mean": 1000.0 * float(np.mean([r["elapsed_sec"] for r in sel])),
            "search_ms_max": 1000.0 * float(np.max([r["elapsed_sec"] for r in sel])),
            "timed_out": int(sum(r["timed_out"] for r in sel)), "node_limit": int(sum(r["node_limit"] for r in sel)),
        })
    return {"settings": settings, "rows": rows, "groups": groups, "wall_sec": wall}


def plot(summary, path):
    """Total error of C_1 and of the physics selection (95% CI) against N, and C_1's share of
    physically impossible configurations."""
    import matplotlib.pyplot as plt

    overall = [g for g in summary["groups"] if g["scene"] == "all"]
    ns = [g["n"] for g in overall]
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.4))
    for key, style, name in (("c1_ci", "b-o", "C_1"), ("physics_ci", "k-s", "physics selection"),
                             ("settled_ci", "g-^", "selection, settled")):
        axes[0].errorbar(ns, [g[key][0] for g in overall], yerr=[g[key][1] for g in overall], fmt=style, ms=4,
                         capsize=3, label=name)
    axes[0].set_ylabel("total configuration error (cm)")
    axes[0].legend(fontsize=8)
    axes[1].errorbar(ns, [g["gain_ci"][0] for g in overall], yerr=[g["gain_ci"][1] for g in overall], fmt="k-s",
                     ms=4, capsize=3, label="total")
    axes[1].errorbar(ns, [g["gain_per_object_ci"][0] for g in overall],
                     yerr=[g["gain_per_object_ci"][1] for g in overall], fmt="m-d", ms=4, capsize=3, label="per object")
    axes[1].axhline(0, color="0.5", lw=0.8)
    axes[1].set_ylabel("C_1 error - physics error (cm)")
    axes[1].legend(fontsize=8)
    share = [g["c1_impossible"] for g in overall]
    below = [max(0.0, 100 * (s[0] - s[1])) for s in share]  # Wilson bounds, clipped against rounding
    above = [max(0.0, 100 * (s[2] - s[0])) for s in share]
    axes[2].errorbar(ns, [100 * s[0] for s in share], yerr=[below, above], fmt="r-o", capsize=3)
    axes[2].set_ylim(0, 105)
    axes[2].set_ylabel("C_1 physically impossible (%)")
    for ax in axes:
        ax.set_xlabel("objects in the scene")
        ax.set_xticks(ns)
        ax.grid(alpha=0.3)
    fig.suptitle("Beyond the report: %d runs per scene, 3 scenes per size, 95%% CIs" % summary["settings"]["runs"],
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)
