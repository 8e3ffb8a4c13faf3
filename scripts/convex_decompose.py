#!/usr/bin/python3
"""Approximate convex decomposition of a mesh into a multi-part OBJ for physics_mapper.

physics_mapper turns every part of a mesh (an OBJ object) into one convex hull, so a non-convex
object (a mug, a bowl, an L-shaped bracket) must come as several convex parts. This script runs
CoACD (approximate convex decomposition, https://github.com/SarahWeiii/CoACD) on any mesh
trimesh can read (STL, OBJ, PLY, DAE, ...) and writes one `o part_<k>` per convex part.

CoACD and trimesh come from PyPI: on first use the script creates its own virtual environment
(default ~/.cache/physics_mapper/convex_decompose_venv, or --venv DIR) and re-runs itself there.
Nothing else on the system is changed; the build and the tests of physics_mapper do not need it.

Usage: convex_decompose.py INPUT OUTPUT.obj [--threshold 0.05] [--max-parts 32]
                           [--max-part-vertices 64] [--venv DIR]
"""

import argparse
import os
import sys

# physics_mapper_demo from a sourced workspace, else from this source tree's src/.
sys.path.append(os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "src"))
from physics_mapper_demo.private_venv import default_venv, ensure_environment  # noqa: E402

DEFAULT_VENV = default_venv("convex_decompose")
MODULES = ["coacd", "trimesh"]
PACKAGES = ["coacd", "trimesh"]


def decompose(args):
    import coacd
    import numpy as np
    import trimesh

    mesh = trimesh.load(args.input, force="mesh")
    if mesh.is_empty:
        sys.exit("convex_decompose: %s has no triangles" % args.input)
    parts = coacd.run_coacd(coacd.Mesh(np.asarray(mesh.vertices), np.asarray(mesh.faces)),
                            threshold=args.threshold, max_convex_hull=args.max_parts,
                            max_ch_vertex=args.max_part_vertices)
    with open(args.output, "w") as out:
        out.write("# %d convex parts of %s (CoACD, threshold %g)\n" % (len(parts), os.path.basename(args.input),
                                                                    args.threshold))
        base = 1
        for k, (vertices, faces) in enumerate(parts):
            out.write("o part_%d\n" % k)
            for v in vertices:
                out.write("v %.6f %.6f %.6f\n" % tuple(v))
            for f in faces:
                out.write("f %d %d %d\n" % tuple(int(i) + base for i in f))
            base += len(vertices)
    print("%s: %d convex parts" % (args.output, len(parts)))
    return len(parts)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("input")
    parser.add_argument("output")
    parser.add_argument("--threshold", type=float, default=0.05,
                        help="CoACD concavity threshold in (0, 1]: lower gives more, tighter parts (default 0.05)")
    parser.add_argument("--max-parts", type=int, default=32,
                        help="at most this many parts (physics_mapper accepts 256; default 32)")
    parser.add_argument("--max-part-vertices", type=int, default=64,
                        help="at most this many hull vertices per part (physics_mapper accepts 1024; default 64)")
    parser.add_argument("--venv", default=DEFAULT_VENV, help="virtual environment for CoACD (default %(default)s)")
    args = parser.parse_args()
    ensure_environment("convex_decompose", args.venv, MODULES, PACKAGES, __file__, sys.argv[1:])
    decompose(args)


if __name__ == "__main__":
    main()
