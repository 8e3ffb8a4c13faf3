#!/usr/bin/python3
"""The install space works on its own: the demo and a replay run from it.

Installs the workspace's build tree (`catkin_make install`'s install step, the build's
cmake_install.cmake, with DESTDIR set to a fresh temporary directory so nothing outside it is
written), then, in a clean environment with only that install space's setup.bash sourced (and
/opt/ros/<distro>/setup.bash first, where ROS lives there, as on Ubuntu), runs

    roslaunch physics_mapper demo.launch duration:=10
    roslaunch physics_mapper demo.launch input:=detections duration:=10
    roslaunch physics_mapper replay.launch exit_at_end:=true

each with its own master on a free port, and checks that they end by themselves and print
searches. It also checks that the package, its Python modules and the demo bag resolve into the
install space, not into the source tree or the devel space, and that the installed headers are
the core's public API: none includes ODE or a core internal, and the exported CMake config does
not name ODE.

With PHYSICS_MAPPER_INSTALL_TEST_FRESH=1 it instead copies the source tree (without .git) into a
fresh temporary workspace and runs `catkin_make install` there from a clean environment, as a
fresh clone would; that builds everything again (several minutes on 2 cores), so CI uses the
default.

Usage: install_space_test.py --build-dir WORKSPACE/build [--gtest_output=xml:PATH] [--text]
"""

import os
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import unittest

BUILD_DIR = None  # set from --build-dir
SOURCE_DIR = os.path.dirname(os.path.dirname(os.path.dirname(os.path.realpath(__file__))))
FRESH = os.environ.get("PHYSICS_MAPPER_INSTALL_TEST_FRESH", "") == "1"
#: Generous bounds for each step; hitting one is a failure.
INSTALL_WITHIN_SEC = 300
LAUNCH_WITHIN_SEC = 150


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def install_prefix(build_dir):
    with open(os.path.join(build_dir, "CMakeCache.txt")) as f:
        for line in f:
            if line.startswith("CMAKE_INSTALL_PREFIX:"):
                return line.split("=", 1)[1].strip()
    raise RuntimeError("no CMAKE_INSTALL_PREFIX in %s/CMakeCache.txt" % build_dir)


def system_ros_setup():
    """/opt/ros/<distro>/setup.bash where ROS is installed there (Ubuntu), else None (Debian)."""
    distro = os.environ.get("ROS_DISTRO", "")
    candidates = ["/opt/ros/%s/setup.bash" % distro] if distro else []
    if os.path.isdir("/opt/ros"):
        candidates += sorted(os.path.join("/opt/ros", d, "setup.bash") for d in os.listdir("/opt/ros"))
    for path in candidates:
        if os.path.isfile(path):
            return path
    return None


class InstallSpaceTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="physics_mapper_install_test.")
        if FRESH:
            cls.fresh_workspace()
            return
        env = dict(os.environ, DESTDIR=cls.tmp)
        done = subprocess.run(["cmake", "-P", os.path.join(BUILD_DIR, "cmake_install.cmake")], cwd=BUILD_DIR, env=env,
                              stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                              universal_newlines=True, timeout=INSTALL_WITHIN_SEC)
        cls.install_output = done.stdout
        cls.install_ok = done.returncode == 0
        cls.install = cls.tmp + install_prefix(BUILD_DIR)

    @classmethod
    def fresh_workspace(cls):
        ws = os.path.join(cls.tmp, "ws")
        shutil.copytree(SOURCE_DIR, os.path.join(ws, "src", "physics_mapper"), symlinks=True,
                        ignore=shutil.ignore_patterns(".git"))
        env = {"HOME": os.environ.get("HOME", "/root"), "PATH": "/usr/local/bin:/usr/bin:/bin",
               "LANG": os.environ.get("LANG", "C.UTF-8")}
        system = system_ros_setup()
        script = "set -e\n%scd '%s'\ncatkin_make install -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 " \
                 "-DCMAKE_BUILD_TYPE=Release -DCATKIN_ENABLE_TESTING=OFF -j2\n" % (
                     "source '%s'\n" % system if system else "", ws)
        done = subprocess.run(["bash", "-c", script], env=env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, universal_newlines=True, timeout=3600)
        cls.install_output = done.stdout
        cls.install_ok = done.returncode == 0
        cls.install = os.path.join(ws, "install")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def run_in_install_space(self, command, timeout):
        """Runs a bash command with only the install space sourced; returns (code, output, ended)."""
        self.assertTrue(self.install_ok, self.install_output[-3000:])
        port = free_port()
        # A clean environment: nothing of the caller's ROS workspaces (devel space, source tree).
        env = {"HOME": os.environ.get("HOME", "/root"), "PATH": "/usr/local/bin:/usr/bin:/bin",
               "LANG": os.environ.get("LANG", "C.UTF-8"), "ROS_MASTER_URI": "http://127.0.0.1:%d" % port,
               "ROS_IP": "127.0.0.1", "ROS_LOG_DIR": os.path.join(self.tmp, "log")}
        system = system_ros_setup()
        # --extend keeps the system ROS; --local: this install space alone, none of the
        # workspaces that were sourced when the build was configured.
        script = "set -e\n%ssource '%s/setup.bash' --extend --local\n%s\n" % (
            "source '%s'\n" % system if system else "", self.install, command.replace("PORT", str(port)))
        try:
            done = subprocess.run(["bash", "-c", script], env=env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                  stderr=subprocess.STDOUT, universal_newlines=True, timeout=timeout)
            return done.returncode, done.stdout, True
        except subprocess.TimeoutExpired as e:
            out = e.stdout.decode() if isinstance(e.stdout, bytes) else (e.stdout or "")
            return None, out, False

    def test_package_resolves_into_the_install_space(self):
        code, out, _ = self.run_in_install_space(
            "rospack find physics_mapper\n"
            "python3 -c 'import physics_mapper_adapters, physics_mapper_demo, physics_mapper_eval; "
            "import physics_mapper.msg as m; print(physics_mapper_adapters.__file__); "
            "print(physics_mapper_demo.__file__); "
            "print(physics_mapper_eval.__file__); print(m.__file__)'\n"
            "ls \"$(rospack find physics_mapper)/data/pyramid_hypotheses.bag\"", 60)
        self.assertEqual(code, 0, out)
        lines = [line for line in out.splitlines() if line.startswith("/")]
        self.assertEqual(len(lines), 6, out)
        for line in lines:
            self.assertTrue(line.startswith(self.install + "/"), "%s is not in the install space %s" % (line, self.install))

    def test_installed_headers_are_the_public_api_without_ode(self):
        """No installed header includes ODE or a core internal (include/physics_mapper/core/*/internal), the installed
        core headers compile on their own, and the exported CMake config does not name ODE."""
        self.assertTrue(self.install_ok, self.install_output[-3000:])
        include = os.path.join(self.install, "include")
        headers = []
        for root, _, files in os.walk(os.path.join(include, "physics_mapper")):
            headers += [os.path.join(root, f) for f in files if f.endswith((".h", ".hpp"))]
        core = sorted(h for h in headers if os.sep + "core" + os.sep in h)
        self.assertGreater(len(core), 10, "core headers not installed under %s" % include)
        ode = re.compile(r'^\s*#\s*include\s*[<"]ode/')
        offenders = []
        for header in headers:
            with open(header) as f:
                offenders += ["%s:%d: %s" % (header, n + 1, line.strip())
                              for n, line in enumerate(f) if ode.match(line)]
        self.assertEqual(offenders, [], "installed headers include ODE")
        self.assertEqual([h for h in core if os.sep + "internal" + os.sep in h], [], "core internals installed")
        internal = re.compile(r'^\s*#\s*include\s*[<"][^>"]*/internal/')
        for header in core:
            with open(header) as f:
                self.assertFalse(any(internal.match(line) for line in f), "%s includes a core internal" % header)
        source = "".join('#include "%s"\n' % os.path.relpath(h, include) for h in core)
        done = subprocess.run(["g++", "-std=c++14", "-fsyntax-only", "-I", include, "-isystem", "/usr/include/eigen3",
                               "-x", "c++", "-"], input=source, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                              universal_newlines=True, timeout=300)
        self.assertEqual(done.returncode, 0,
                         "the installed core headers do not compile alone:\n" + done.stdout[-3000:])
        config = os.path.join(self.install, "share", "physics_mapper", "cmake", "physics_mapperConfig.cmake")
        with open(config) as f:
            exported = f.read()
        self.assertNotRegex(exported, r"libode|ODE_", "ODE is exported by %s" % config)

    def test_demo_runs_from_the_install_space(self):
        code, out, ended = self.run_in_install_space(
            "exec roslaunch -p PORT physics_mapper demo.launch duration:=10", LAUNCH_WITHIN_SEC)
        self.assertTrue(ended, "the demo did not end within %d s:\n%s" % (LAUNCH_WITHIN_SEC, out[-3000:]))
        self.assertEqual(code, 0, out[-3000:])
        searches = re.findall(r"^\[search (\d+)\] (SUCCESS|NO_VALID_CONFIGURATION)", out, re.M)
        self.assertGreaterEqual(len(searches), 3, out[-3000:])

    def test_demo_with_the_detection_adapter_runs_from_the_install_space(self):
        code, out, ended = self.run_in_install_space(
            "exec roslaunch -p PORT physics_mapper demo.launch input:=detections duration:=10", LAUNCH_WITHIN_SEC)
        self.assertTrue(ended, "the demo did not end within %d s:\n%s" % (LAUNCH_WITHIN_SEC, out[-3000:]))
        self.assertEqual(code, 0, out[-3000:])
        self.assertGreaterEqual(len(re.findall(r"^  cube_20cm_[123] ", out, re.M)), 3, out[-3000:])

    def test_replay_of_the_installed_bag_runs_from_the_install_space(self):
        code, out, ended = self.run_in_install_space(
            "exec roslaunch -p PORT physics_mapper replay.launch exit_at_end:=true", LAUNCH_WITHIN_SEC)
        self.assertTrue(ended, "the replay did not end within %d s:\n%s" % (LAUNCH_WITHIN_SEC, out[-3000:]))
        self.assertEqual(code, 0, out[-3000:])
        searches = re.findall(r"^\[search (\d+)\] (SUCCESS|NO_VALID_CONFIGURATION)", out, re.M)
        self.assertGreaterEqual(len(searches), 3, out[-3000:])
        self.assertNotIn("TF_REPEATED_DATA", out)


def main():
    global BUILD_DIR
    argv = list(sys.argv)
    for arg in list(argv):
        if arg.startswith("--build-dir="):
            BUILD_DIR = arg.split("=", 1)[1]
            argv.remove(arg)
    if "--build-dir" in argv:
        k = argv.index("--build-dir")
        BUILD_DIR = argv[k + 1]
        del argv[k:k + 2]
    if BUILD_DIR is None:
        sys.exit("usage: install_space_test.py --build-dir WORKSPACE/build [--text]")
    BUILD_DIR = os.path.abspath(BUILD_DIR)
    if "--text" in argv:
        unittest.main(argv=[argv[0]], verbosity=2)
    else:
        sys.argv = argv
        import rosunit
        rosunit.unitrun("physics_mapper", "install_space", InstallSpaceTest)


if __name__ == "__main__":
    main()
