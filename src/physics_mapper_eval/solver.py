"""The batch solver process (src/tools/physics_mapper_solve.cpp, docs/evaluation_protocol.md).

One process serves a whole evaluation: problems are written on its stdin by a thread while the
results are read from its stdout, so that building the next problems (particle filters, in
Python) overlaps with searching (in C++) on a 2-core machine.
"""

import json
import os
import shutil
import subprocess
import threading

SOLVER_NAME = "physics_mapper_solve"


class SolverError(RuntimeError):
    """The solver could not be found, died, or rejected a problem."""


def find_solver(explicit=None):
    """Path of physics_mapper_solve: ``explicit``, else ``$PHYSICS_MAPPER_SOLVE``, else
    ``catkin_find`` in the sourced workspace, else the devel spaces of the usual workspaces."""
    candidates = [explicit, os.environ.get("PHYSICS_MAPPER_SOLVE")]
    for path in candidates:
        if path:
            if not os.access(path, os.X_OK):
                raise SolverError("%s is not an executable solver" % path)
            return path
    if shutil.which("catkin_find"):
        try:
            out = subprocess.run(["catkin_find", "--first-only", "physics_mapper", SOLVER_NAME],
                                 stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, universal_newlines=True,
                                 timeout=30).stdout.strip()
            if out and os.access(out, os.X_OK):
                return out
        except (OSError, subprocess.SubprocessError):
            pass
    for workspace in (os.path.expanduser("~/.cache/physics_mapper_ws"), "/work/ws_eval"):
        path = os.path.join(workspace, "devel", "lib", "physics_mapper", SOLVER_NAME)
        if os.access(path, os.X_OK):
            return path
    raise SolverError("cannot find %s: build the package (catkin_make) and source devel/setup.bash, "
                      "or pass --solver PATH or set PHYSICS_MAPPER_SOLVE" % SOLVER_NAME)


class Solver(object):
    """A running physics_mapper_solve. Use as a context manager."""

    def __init__(self, path=None):
        self.path = find_solver(path)
        self.process = subprocess.Popen([self.path], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                        universal_newlines=True, bufsize=1)
        self.solved = 0

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self):
        if self.process.poll() is None:
            self.process.stdin.close()
            self.process.wait(timeout=60)

    def solve_many(self, problems):
        """Solve an iterable of problem dicts; yields (problem, result) in order.

        Problems are produced and written by a thread while results are read here.
        @raise SolverError when a result is not ok (the message names the problem and field)
        """
        pending = []
        lock = threading.Condition()
        failure = []

        def write():
            try:
                for problem in problems:
                    line = json.dumps(problem, separators=(",", ":"))
                    with lock:
                        pending.append(problem)
                        lock.notify()
                    self.process.stdin.write(line + "\n")
                    self.process.stdin.flush()
            except Exception as error:  # reported to the reader below
                failure.append(error)
            finally:
                with lock:
                    pending.append(None)
                    lock.notify()

        writer = threading.Thread(target=write, daemon=True)
        writer.start()
        while True:
            with lock:
                while not pending:
                    lock.wait()
                problem = pending.pop(0)
            if problem is None:
                break
            line = self.process.stdout.readline()
            if not line:
                raise SolverError("%s exited (status %s) while solving %s" %
                                  (self.path, self.process.poll(), problem.get("id")))
            result = json.loads(line)
            if not result.get("ok"):
                raise SolverError("problem %s: %s" % (problem.get("id"), result.get("error")))
            self.solved += 1
            yield problem, result
        writer.join()
        if failure:
            raise failure[0]

    def solve(self, problem):
        """Solve one problem dict and return its result dict."""
        return next(iter(self.solve_many([problem])))[1]
