#!/usr/bin/python3
"""Reproduces the report's experiments (Wagle and Correll, Sec. IV: Figs. 3-9) and one step
beyond, and writes docs/results.md and its PNG plots (issue 5).

Usage (from anywhere, after catkin_make; the solver is found with catkin_find, or give it):
    /usr/bin/python3 scripts/evaluate.py [--profile full|quick] [--output-dir DIR]
        [--solver PATH] [--only tree,pyramid,sphere,peg,scaling] [--json PATH]

Seeded: the same command gives the same page (up to the few time-budgeted searches of the
largest scenes, which the page counts). ``--profile quick`` is the regression test's few runs.
"""

import argparse
import json
import os
import sys
import time

import matplotlib

matplotlib.use("Agg")

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from physics_mapper_eval import (peg_experiment, pyramid_experiment, results_page, scaling_experiment,  # noqa: E402
                                 sphere_experiment, tree_experiment)
from physics_mapper_eval.problem import default_models  # noqa: E402
from physics_mapper_eval.settings import MATCHED_PENETRATION_M, profile  # noqa: E402
from physics_mapper_eval.solver import Solver  # noqa: E402

PACKAGE_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXPERIMENTS = ("tree", "pyramid", "sphere", "peg", "scaling")


def parse_args(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--profile", default="full", choices=("full", "quick"))
    parser.add_argument("--output-dir", default=os.path.join(PACKAGE_DIR, "docs"),
                        help="where results.md and the PNGs go (default: the package's docs/)")
    parser.add_argument("--solver", help="path of physics_mapper_solve (default: catkin_find)")
    parser.add_argument("--only", default=",".join(EXPERIMENTS), help="comma-separated subset of " + ", ".join(EXPERIMENTS))
    parser.add_argument("--json", help="also dump every number to this JSON file")
    args = parser.parse_args(argv)
    args.only = [e for e in args.only.split(",") if e]
    unknown = set(args.only) - set(EXPERIMENTS)
    if unknown:
        parser.error("unknown experiment(s): %s" % ", ".join(sorted(unknown)))
    return args


def log(message):
    sys.stderr.write("[evaluate %s] %s\n" % (time.strftime("%H:%M:%S"), message))
    sys.stderr.flush()


def run_experiments(settings, models, solver, only, output_dir):
    """Runs the experiments in ``only``; returns (results, plots) with plot paths relative to
    ``output_dir``."""
    results, plots = {}, {}

    def out(name):
        plots[name.split(".")[0]] = name
        return os.path.join(output_dir, name)

    if "tree" in only:
        log("Fig. 4: tree")
        results["tree"] = tree_experiment.run(solver, models, settings["tree"])
        tree_experiment.plot(results["tree"], out("fig4_tree.png"), os.path.join(output_dir, "fig4_tree.dot"))
        plots["tree"] = "fig4_tree.png"
    if "pyramid" in only:
        log("Figs. 5-6: pyramid")
        results["pyramid"] = pyramid_experiment.run_all(solver, models, settings["pyramid"])
        pyramid_experiment.plot(results["pyramid"]["main"], out("fig6_pyramid_errors.png"),
                                out("fig6_pyramid_search_times.png"))
        plots["pyramid"], plots["pyramid_times"] = "fig6_pyramid_errors.png", "fig6_pyramid_search_times.png"
    if "sphere" in only:
        log("Figs. 7-8: sphere")
        results["sphere"] = sphere_experiment.run(solver, models, settings["sphere"])
        sphere_experiment.plot(results["sphere"], out("fig8_sphere_errors.png"))
        plots["sphere"] = "fig8_sphere_errors.png"
    if "peg" in only:
        log("Figs. 3, 9: peg")
        results["peg"] = peg_experiment.run(solver, models, settings["peg"])
        peg_experiment.plot(results["peg"], models, out("fig3_fig9_peg.png"))
        plots["peg"] = "fig3_fig9_peg.png"
    if "scaling" in only:
        log("beyond the report: 3-20 objects")
        results["scaling"] = scaling_experiment.run(solver, models, settings["scaling"])
        scaling_experiment.plot(results["scaling"], out("scaling_errors.png"))
        plots["scaling"] = "scaling_errors.png"
    return results, plots


def discussion_file():
    return os.path.join(PACKAGE_DIR, "docs", "results_discussion.md")


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    started = time.time()
    settings = profile(args.profile)
    models = default_models()
    os.makedirs(args.output_dir, exist_ok=True)
    with Solver(args.solver) as solver:
        results, plots = run_experiments(settings, models, solver, args.only, args.output_dir)
        searches = solver.solved
        solver_path = solver.path
    meta = {"profile": args.profile, "wall_sec": time.time() - started, "searches": searches,
            "cores": os.cpu_count(), "solver": os.path.basename(solver_path),
            "matched_penetration_m": MATCHED_PENETRATION_M}
    discussion = []
    if os.path.exists(discussion_file()):
        with open(discussion_file()) as f:
            discussion = [""] + f.read().rstrip().split("\n")
    results_page.write(os.path.join(args.output_dir, "results.md"), meta, results, plots, discussion)
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"meta": meta, "results": results}, f, default=str)
    log("done in %.1f min, %d searches: %s" % (meta["wall_sec"] / 60.0, searches,
                                              os.path.join(args.output_dir, "results.md")))
    return 0


if __name__ == "__main__":
    sys.exit(main())
