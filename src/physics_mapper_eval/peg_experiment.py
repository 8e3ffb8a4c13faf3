"""Figs. 3 and 9 (Sec. IV-A, V): the peg in a square hole.

Fig. 3: noisy peg hypotheses (the report's 3 cm / 3 degree noise) around the true peg standing
in the hole. Each hypothesis is tested alone; an independent separating-axis computation
(:mod:`.box_overlap`) says which really overlap the walls, so we can count how many of those
the simulator rejects (and whether it rejects any that do not overlap).

Fig. 9: a peg released above the hole, with small lateral offsets and tilts: where the
simulator lets it come to rest (the search's fallback settled pose) and whether that is inside
the hole.
"""

import math
import time

import numpy as np

from physics_mapper_demo.particle_filter import NoiseModel
from physics_mapper_demo.scene import load_scene
from physics_mapper_demo.geometry import quaternion_from_rpy

from .box_overlap import below_plane_depth, penetration_depth
from .problem import scene_problem
from .statistics import share_ci


def wall_boxes(models, block_position):
    """The four walls of the square-hole block (as StaticObject::squareHoleBlock builds them)."""
    m = models["square_hole_block"]
    outer, hole, height = float(m["outer_size"]), float(m["hole_size"]), float(m["height"])
    wall = 0.5 * (outer - hole)
    offset = 0.5 * (hole + wall)
    z = block_position[2] + 0.5 * height
    bx, by = block_position[0], block_position[1]
    return [((bx, by + offset, z), (outer, wall, height)), ((bx, by - offset, z), (outer, wall, height)),
            ((bx + offset, by, z), (wall, hole, height)), ((bx - offset, by, z), (wall, hole, height))]


def single(problem_id, scene, models, position, orientation):
    return scene_problem(problem_id, scene, models, [([position], [orientation], [1.0])],
                         {"max_configurations": 1, "time_budget_sec": 10.0}, trace=True)


def run(solver, models, settings):
    scene = load_scene("peg_in_hole", models)
    started = time.time()
    peg = scene.objects[0]
    size = models[peg.model]["primitives"][0]["dimensions"]
    block = np.array(scene.static_world[0]["pose"]["position"], dtype=float)
    walls = wall_boxes(models, block)
    threshold = settings["penetration_threshold_m"]
    rng = np.random.default_rng(settings["seed"])
    noise = NoiseModel(settings["sigma_m"], settings["rotation_sigma_rad"])
    positions, orientations = noise.sample(peg.position, peg.orientation, rng, settings["hypotheses"])
    identity = np.array([0.0, 0.0, 0.0, 1.0])

    problems = (single("peg/h%04d" % k, scene, models, positions[k], orientations[k]) for k in range(len(positions)))
    rows = []
    for k, (problem, result) in enumerate(solver.solve_many(problems)):
        wall_depth = max(penetration_depth(positions[k], orientations[k], size, c, identity, s) for c, s in walls)
        ground_depth = below_plane_depth(positions[k], orientations[k], size)
        entry = result["trace"][0]
        rows.append({"wall_depth": wall_depth, "ground_depth": ground_depth, "outcome": entry["outcome"],
                     "detail": entry["detail"], "wall_collision": "hole_block" in entry["detail"]})
    overlapping = [r for r in rows if r["wall_depth"] > threshold]
    shallow = [r for r in rows if 0.0 < r["wall_depth"] <= threshold]
    clear = [r for r in rows if r["wall_depth"] == 0.0]
    rejected = sum(r["outcome"] == "collision" for r in overlapping)
    summary = {
        "settings": settings, "hypotheses": len(rows),
        "overlapping": len(overlapping), "overlapping_rejected": rejected,
        "overlapping_rejected_share": share_ci(rejected, len(overlapping)),
        "overlapping_rejected_by_wall": sum(r["wall_collision"] for r in overlapping),
        "shallow": len(shallow), "shallow_rejected": sum(r["outcome"] == "collision" for r in shallow),
        "shallow_rejected_by_ground": sum(r["outcome"] == "collision" and "ground" in r["detail"] for r in shallow),
        "clear": len(clear),
        "clear_rejected_collision": sum(r["outcome"] == "collision" for r in clear),
        "clear_ground_collision": sum(r["outcome"] == "collision" and r["ground_depth"] > threshold for r in clear),
        "clear_unstable": sum(r["outcome"] == "unstable" for r in clear),
        "clear_valid": sum(r["outcome"] == "valid" for r in clear),
        "valid": sum(r["outcome"] == "valid" for r in rows),
        "rows": rows,
        "samples": {"positions": positions[:60].tolist(), "orientations": orientations[:60].tolist()},
    }

    # Fig. 9: released above the hole (bottom face 2 cm above the block's top face).
    height = float(models["square_hole_block"]["height"])
    z = block[2] + height + 0.02 + 0.5 * size[2]
    releases = []
    for dx, tilt_deg in settings["releases"]:
        q = quaternion_from_rpy(math.radians(tilt_deg), 0.0, 0.0)
        releases.append({"dx": dx, "tilt_deg": tilt_deg, "start": [float(block[0] + dx), float(block[1]), z], "q": q})
    problems = (single("peg/release%02d" % k, scene, models, r["start"], r["q"]) for k, r in enumerate(releases))
    for r, (problem, result) in zip(releases, solver.solve_many(problems)):
        end = np.array(result["settled_poses"][0]["position"])
        r["q"] = r["q"].tolist()
        r["end"] = end.tolist()
        r["end_q"] = result["settled_poses"][0]["orientation"]
        r["outcome"] = result["trace"][0]["outcome"]
        half_hole = 0.5 * float(models["square_hole_block"]["hole_size"])
        inside = (abs(end[0] - block[0]) < half_hole and abs(end[1] - block[1]) < half_hole
                  and end[2] < block[2] + height)
        r["inside"] = bool(inside)
        r["depth_error_mm"] = 1000.0 * float(end[2] - peg.position[2])
    summary["releases"] = releases
    summary["truth_z"] = float(peg.position[2])
    summary["wall_sec"] = time.time() - started
    return summary


def _draw_peg(ax, position, orientation, size, **style):
    """The peg's outline in the x-z plane (a section through y = 0)."""
    from physics_mapper_demo.geometry import rotation_matrix

    r = rotation_matrix(orientation)
    h = 0.5 * np.array(size)
    corners = [np.array([sx * h[0], 0.0, sz * h[2]]) for sx, sz in ((-1, -1), (1, -1), (1, 1), (-1, 1), (-1, -1))]
    pts = np.array([np.asarray(position) + r.dot(c) for c in corners])
    ax.plot(100 * pts[:, 0], 100 * pts[:, 2], **style)


def plot(summary, models, path):
    """Fig. 3 (hypotheses, coloured by verdict) and Fig. 9 (release: start and rest)."""
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle

    m = models["square_hole_block"]
    outer, hole, height = float(m["outer_size"]), float(m["hole_size"]), float(m["height"])
    size = models["peg"]["primitives"][0]["dimensions"]
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.8))
    for ax in axes:
        for x0 in (-outer / 2, hole / 2):
            ax.add_patch(Rectangle((100 * x0, 0), 100 * (outer - hole) / 2, 100 * height, color="0.85"))
        ax.axhline(0, color="0.3", lw=1)
        ax.set_aspect("equal")
        ax.set_xlim(-14, 14)
        ax.set_ylim(-2, 30)
        ax.set_xlabel("x (cm)")
        ax.set_ylabel("z (cm)")
    colours = {"collision": "tab:red", "unstable": "tab:orange", "valid": "tab:green"}
    samples = summary["samples"]
    for k, (p, q) in enumerate(zip(samples["positions"], samples["orientations"])):
        _draw_peg(axes[0], p, q, size, color=colours[summary["rows"][k]["outcome"]], lw=0.7, alpha=0.7)
    axes[0].set_title("Fig. 3: %d of %d hypotheses (red: rejected, overlap)" %
                      (len(samples["positions"]), summary["hypotheses"]), fontsize=9)
    for r in summary["releases"]:
        _draw_peg(axes[1], r["start"], r["q"], size, color="tab:blue", lw=0.8, ls="--")
        _draw_peg(axes[1], r["end"], r["end_q"], size, color="tab:blue" if r["inside"] else "tab:red", lw=1.2)
    axes[1].set_title("Fig. 9: released (dashed) and at rest (solid)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)
