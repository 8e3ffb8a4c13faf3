"""The command line shared by the Python tests that drive physics_mapper_solve
(test/demo/ycb_scene_test.py, test/evaluation/*_test.py): ``--solver PATH`` (CMake passes the
built solver) becomes ``$PHYSICS_MAPPER_SOLVE``, which ``physics_mapper_eval.solver.find_solver``
reads; ``--text`` runs the case with plain unittest output instead of rosunit's XML."""

import os
import sys
import unittest


def main(name, case):
    """Runs the test case ``case`` as rosunit test ``name`` of physics_mapper."""
    argv = list(sys.argv)
    if "--solver" in argv:
        k = argv.index("--solver")
        os.environ["PHYSICS_MAPPER_SOLVE"] = argv[k + 1]
        del argv[k:k + 2]
    if "--text" in argv:
        unittest.main(argv=[argv[0]], verbosity=2)
        return
    import rosunit

    rosunit.unitrun("physics_mapper", name, case, sysargs=argv)
