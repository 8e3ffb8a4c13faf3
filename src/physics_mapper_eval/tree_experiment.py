"""Fig. 4 (Sec. IV-B): the branch-and-bound tree of three stacked cubes with 5 random
hypotheses per object and T = 0.0002, in expansion order, each node with its code
C = ijk (1-based ranks), p(C) and outcome or jitter; drawn with Graphviz ``dot``.

"Random hypotheses": noisy copies of the true poses (the demo's Gaussian NoiseModel) with
random weights drawn from a symmetric Dirichlet(alpha) (alpha < 1: a few likely hypotheses and
some unlikely ones, so that T = 0.0002 bounds the tree to a size like the report's), seeded. A node hangs under the first expanded
configuration taken from the queue that queued it (as src/tools/physics_mapper_tree.cpp draws
it).
"""

import shutil
import subprocess

import numpy as np

from physics_mapper_demo.particle_filter import NoiseModel
from physics_mapper_demo.scene import load_scene

from .problem import scene_problem


def hypotheses(scene, settings):
    rng = np.random.default_rng(settings["seed"])
    noise = NoiseModel(settings["sigma_m"], settings["rotation_sigma_rad"])
    out = []
    for obj in scene.objects:
        positions, orientations = noise.sample(obj.position, obj.orientation, rng, settings["hypotheses"])
        weights = rng.dirichlet(np.full(settings["hypotheses"], settings["dirichlet_alpha"]))
        out.append((positions, orientations, weights))
    return out


def parents(trace):
    """Index of each node's parent in the trace (None for the root)."""
    position = {tuple(e["ranks"]): k for k, e in enumerate(trace)}
    out = []
    for e in trace:
        best = None
        for i, r in enumerate(e["ranks"]):
            if r == 0:
                continue
            p = list(e["ranks"])
            p[i] -= 1
            k = position.get(tuple(p))
            if k is not None and trace[k]["expanded"] and (best is None or k < best):
                best = k
        out.append(best)
    return out


def label(entry):
    if entry["outcome"] == "valid":
        return "J = %.2f cm" % (100.0 * entry["jitter"])
    return "Invalid (%s)" % ("collision" if entry["outcome"] == "collision" else "unstable")


def run(solver, models, settings):
    """One full search (no node limit). The figure and table show its trace up to and including
    the selected configuration (so the first valid one and every replacement are in it), or the
    first ``figure_nodes`` when nothing is valid."""
    scene = load_scene("stack", models)
    hyps = hypotheses(scene, settings)
    search = {"probability_threshold": settings["threshold"], "max_configurations": 0, "time_budget_sec": 60.0,
              "refine": False}
    result = solver.solve(scene_problem("fig4", scene, models, hyps, search,
                                        physics={"penetration_threshold_m": settings["penetration_threshold_m"]},
                                        trace=True))
    full = result["trace"]
    # Configuration codes (C_111) as the solver writes them (core::ConfigurationCode).
    selected = result["selected_code"]
    cut = settings["figure_nodes"]
    if result["valid"]:
        cut = 1 + next(k for k, e in enumerate(full) if e["code"] == selected)
    trace = full[:cut]
    valid = [k for k, e in enumerate(full) if e["outcome"] == "valid"]
    return {"settings": settings, "result": {k: v for k, v in result.items() if k != "trace"}, "trace": trace,
            "parents": parents(trace), "selected_code": selected, "order": [e["code"] for e in trace],
            "first_valid": valid[0] if valid else None, "valid_nodes": [full[k]["code"] for k in valid],
            "tested": len(full), "expanded": sum(e["expanded"] for e in full),
            "below_threshold": sum(e["probability"] < settings["threshold"] for e in full),
            "hypotheses": [[{"position": h[0][k].tolist(), "probability": float(h[2][k])}
                            for k in np.argsort(-h[2], kind="stable")] for h in hyps]}


def dot_source(summary):
    lines = ["digraph fig4 {", '  graph [rankdir=TB, nodesep=0.15, ranksep=0.3];',
             '  node [shape=box, style="rounded,filled", fontname="Helvetica", fontsize=9, margin="0.05,0.02"];']
    selected = summary["selected_code"] if summary["result"]["valid"] else None
    lines.insert(1, '  graph [label="Fig. 4 (ours): [n] = order taken from the queue; green valid, red collision, '
                    'orange unstable, thick border selected", labelloc=t, fontname="Helvetica", fontsize=11];')
    for k, e in enumerate(summary["trace"]):
        c = e["code"]
        colour = {"valid": "#c7e9c0", "collision": "#fcbba1", "unstable": "#fdd0a2"}[e["outcome"]]
        extra = ""
        if c == selected:
            extra = ', penwidth=2.5, color="#006d2c"'
        if not e["expanded"]:
            extra += ', style="rounded,filled,dashed"'
        lines.append('  n%d [label="[%d] %s\\np = %.5f\\n%s", fillcolor="%s"%s];' %
                     (k, k + 1, c, e["probability"], label(e), colour, extra))
    for k, p in enumerate(summary["parents"]):
        if p is not None:
            lines.append("  n%d -> n%d;" % (p, k))
    lines.append("}")
    return "\n".join(lines) + "\n"


def plot(summary, path_png, path_dot):
    """Writes the dot source and renders it; returns False when dot is not installed."""
    with open(path_dot, "w") as f:
        f.write(dot_source(summary))
    if not shutil.which("dot"):
        return False
    subprocess.run(["dot", "-Tpng", "-Gdpi=70", "-o", path_png, path_dot], check=True)
    return True
