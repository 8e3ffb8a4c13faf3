#!/usr/bin/python3
"""Reproduces the report's experiments (Wagle and Correll, Sec. IV: Figs. 3-9) and one step
beyond, and writes results.md and its PNG plots into an output directory.

Usage (from anywhere, after catkin_make; the solver is found with catkin_find, or give it):
    /usr/bin/python3 scripts/evaluate.py [--profile full|quick] [--output-dir DIR]
        [--solver PATH] [--only tree,pyramid,sphere,peg,scaling,refine,depth] [--json PATH] [--from-json PATH]

The output directory defaults to ./physics_mapper_evaluation (the current directory's); the
package's own page is rewritten only when asked: ``--output-dir docs`` from the package root
(the whole page), or ``--update-page docs/results.md`` with ``--only refine`` or ``--only depth``.

Seeded: the same command gives the same page (up to the few time-budgeted searches of the
largest scenes, which the page counts). ``--profile quick`` is the regression test's few runs.
"""

import argparse
import json
import os
import subprocess
import sys
import time

import matplotlib

matplotlib.use("Agg")

# physics_mapper_eval and physics_mapper_demo are the package's Python modules (src/, setup.py):
# importable once the workspace's devel/setup.bash (or install/setup.bash) is sourced.

from physics_mapper_eval import (peg_experiment, pyramid_experiment, refinement_experiment,  # noqa: E402
                                 results_page, scaling_experiment, sphere_experiment, tree_experiment)
from physics_mapper_eval import depth_experiment  # noqa: E402
from physics_mapper_eval.problem import default_models  # noqa: E402
from physics_mapper_eval.settings import MATCHED_PENETRATION_M, profile  # noqa: E402
from physics_mapper_eval.solver import Solver  # noqa: E402

PACKAGE_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
#: Where the page and plots go without --output-dir (relative to the current directory).
DEFAULT_OUTPUT_DIR = "physics_mapper_evaluation"
EXPERIMENTS = ("tree", "pyramid", "sphere", "peg", "scaling", "refine", "depth")


def parse_args(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--profile", default="full", choices=("full", "quick"))
    parser.add_argument("--output-dir", default=DEFAULT_OUTPUT_DIR,
                        help="where results.md and the PNGs go (default: ./%(default)s; --output-dir docs from "
                        "the package root rewrites the package's page)")
    parser.add_argument("--solver", help="path of physics_mapper_solve (default: catkin_find)")
    parser.add_argument("--only", default=",".join(EXPERIMENTS), help="comma-separated subset of " + ", ".join(EXPERIMENTS))
    parser.add_argument("--json", help="also dump every number to this JSON file")
    parser.add_argument("--from-json", help="only re-draw the page and plots from an earlier --json dump")
    parser.add_argument("--update-page", help="with --only refine (or --only depth): put its section into this existing "
                        "page (and its plot beside it) instead of a new page in --output-dir")
    args = parser.parse_args(argv)
    args.output_dir = os.path.abspath(args.output_dir)
    args.only = [e for e in args.only.split(",") if e]
    unknown = set(args.only) - set(EXPERIMENTS)
    if unknown:
        parser.error("unknown experiment(s): %s" % ", ".join(sorted(unknown)))
    return args


def log(message):
    sys.stderr.write("[evaluate %s] %s\n" % (time.strftime("%H:%M:%S"), message))
    sys.stderr.flush()


def run_experiments(settings, models, solver, only):
    """Runs the experiments in ``only`` (in the page's order); returns their results."""
    modules = {"tree": tree_experiment, "pyramid": pyramid_experiment, "sphere": sphere_experiment,
               "peg": peg_experiment, "scaling": scaling_experiment, "refine": refinement_experiment,
               "depth": depth_experiment}
    titles = {"tree": "Fig. 4: tree", "pyramid": "Figs. 5-6: pyramid", "sphere": "Figs. 7-8: sphere",
              "peg": "Figs. 3, 9: peg", "scaling": "beyond the report: 3-20 objects",
              "refine": "beyond selection: posterior and refined poses",
              "depth": "beyond physics: the depth term"}
    results = {}
    for name in EXPERIMENTS:
        if name in only:
            log(titles[name])
            module = modules[name]
            runner = module.run_all if hasattr(module, "run_all") else module.run
            # The refinement experiment reruns the others' protocols: it reads all the settings.
            results[name] = runner(solver, models, settings if name in ("refine", "depth") else settings[name])
    return results


def plot_all(results, models, output_dir):
    """Draws every plot of ``results``; returns their file names (relative to ``output_dir``)."""
    plots = {}

    def out(key, name):
        plots[key] = name
        return os.path.join(output_dir, name)

    if "tree" in results:
        tree_experiment.plot(results["tree"], out("tree", "fig4_tree.png"), os.path.join(output_dir, "fig4_tree.dot"))
    if "pyramid" in results:
        pyramid_experiment.plot(results["pyramid"]["main"], out("pyramid", "fig6_pyramid_errors.png"),
                                out("pyramid_times", "fig6_pyramid_search_times.png"))
    if "sphere" in results:
        sphere_experiment.plot(results["sphere"], out("sphere", "fig8_sphere_errors.png"))
    if "peg" in results:
        peg_experiment.plot(results["peg"], models, out("peg", "fig3_fig9_peg.png"))
    if "scaling" in results:
        scaling_experiment.plot(results["scaling"], out("scaling", "scaling_errors.png"))
    if "refine" in results:
        refinement_experiment.plot(results["refine"], out("refine", "refined_errors.png"))
    return plots


def source_version():
    """Commit of the package source, marked when the core or the evaluation has local changes."""
    try:
        commit = subprocess.run(["git", "-C", PACKAGE_DIR, "rev-parse", "--short", "HEAD"], stdout=subprocess.PIPE,
                                stderr=subprocess.DEVNULL, universal_newlines=True, timeout=30).stdout.strip()
        dirty = subprocess.run(["git", "-C", PACKAGE_DIR, "status", "--porcelain", "--", "src/core",
                                "include/physics_mapper/core", "src/tools", "src/physics_mapper_eval",
                                "src/physics_mapper_demo", "config"], stdout=subprocess.PIPE,
                               stderr=subprocess.DEVNULL, universal_newlines=True, timeout=30).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return (commit or "unknown") + (" with local changes" if dirty else "")


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    models = default_models()
    os.makedirs(args.output_dir, exist_ok=True)
    if args.from_json:
        # Re-draw the page and plots of an earlier run from its --json dump (no search runs).
        with open(args.from_json) as f:
            dump = json.load(f)
        meta, results = dump["meta"], dump["results"]
    else:
        started = time.time()
        source = source_version()  # at the start: others may commit while it runs
        with Solver(args.solver) as solver:
            log("solver %s" % solver.path)
            results = run_experiments(profile(args.profile), models, solver, args.only)
            searches, solver_path = solver.solved, solver.path
        meta = {"profile": args.profile, "wall_sec": time.time() - started, "searches": searches,
                "cores": os.cpu_count(), "solver": solver_path, "source": source,
                "solver_built": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime(os.path.getmtime(solver_path))),
                "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
                "matched_penetration_m": MATCHED_PENETRATION_M}
        if args.json:
            with open(args.json, "w") as f:
                json.dump({"meta": meta, "results": results}, f, default=str)
    if args.update_page and set(results) == {"depth"}:
        live_path = os.path.join(os.path.dirname(os.path.abspath(args.update_page)), "depth_demo_flips.json")
        live = json.load(open(live_path)) if os.path.exists(live_path) else None
        results_page.replace_section(args.update_page, results_page.DEPTH_HEADING,
                                     results_page.depth_section(results["depth"], live), meta, "depth")
        log("updated %s" % args.update_page)
        return 0
    if args.update_page:
        if set(results) != {"refine"}:
            raise SystemExit("--update-page works with --only refine")
        page_dir = os.path.dirname(os.path.abspath(args.update_page))
        plots = plot_all(results, models, page_dir)
        results_page.update_section(args.update_page, results_page.refine_section(results["refine"], plots["refine"]),
                                    meta)
        log("updated %s" % args.update_page)
        return 0
    plots = plot_all(results, models, args.output_dir)
    results_page.write(os.path.join(args.output_dir, "results.md"), meta, results, plots)
    log("%.1f min, %d searches: %s" % (meta["wall_sec"] / 60.0, meta["searches"],
                                      os.path.join(args.output_dir, "results.md")))
    return 0


if __name__ == "__main__":
    sys.exit(main())
