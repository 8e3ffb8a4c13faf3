#!/usr/bin/python3
"""The core's layering, as docs/architecture.md draws it, holds in the code.

- Each core library includes only its own headers and those of the libraries it DEPENDS on
  (transitively), as declared by physics_mapper_core_library() in CMakeLists.txt: no cycles, no
  reaching up.
- No header is reached through "../".
- The ROS layer includes no core internal (include/physics_mapper/core/*/internal/).
- Each third-party library is included and linked by one core library only (its own tests
  excepted): ODE by physics, Embree by depth, qhull by geometry, assimp by mesh.
Run alone: /usr/bin/python3 test/tools/architecture_test.py --text
"""

import os
import re
import sys
import unittest

SOURCE_DIR = os.path.dirname(os.path.dirname(os.path.dirname(os.path.realpath(__file__))))
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]', re.M)
CORE_INCLUDE = re.compile(r"^physics_mapper/core/([a-z_]+)/")
LIBRARY_CALL = re.compile(r"^physics_mapper_core_library\(([a-z_]+)(?:\s+DEPENDS\s+([a-z_ ]+))?\)", re.M)
THIRD_PARTY = {
    # library: (its include prefix, its link name in CMakeLists.txt, the core library wrapping it)
    "ODE": ("ode/", "${ODE_LIBRARIES}", "physics"),
    "Embree": ("embree3/", "embree", "depth"),
    "qhull": ("libqhull_r/", "${QHULL_R_LIBRARY}", "geometry"),
    "assimp": ("assimp/", "${ASSIMP_LIBRARIES}", "mesh"),
}


def read(path):
    with open(path, encoding="utf-8") as f:
        return f.read()


def core_libraries():
    """{concern: set of concerns it may include (itself and its DEPENDS, transitively)}."""
    declared = {}
    for name, depends in LIBRARY_CALL.findall(read(os.path.join(SOURCE_DIR, "CMakeLists.txt"))):
        declared[name] = set((depends or "").split())
    allowed = {}
    for name, depends in declared.items():
        closure, todo = {name}, list(depends)
        while todo:
            d = todo.pop()
            if d not in closure:
                closure.add(d)
                todo.extend(declared.get(d, ()))
        allowed[name] = closure
    return declared, allowed


def code_files(*dirs):
    for top in dirs:
        for root, _, files in os.walk(os.path.join(SOURCE_DIR, top)):
            for name in files:
                if name.endswith((".cpp", ".h", ".hpp")):
                    yield os.path.join(root, name)


def includes(path):
    return INCLUDE.findall(read(path))


def relative(path):
    return os.path.relpath(path, SOURCE_DIR)


class ArchitectureTest(unittest.TestCase):
    def test_libraries_are_declared_in_layers_without_cycles(self):
        declared, allowed = core_libraries()
        self.assertGreaterEqual(len(declared), 8, "physics_mapper_core_library() calls not found")
        for name, depends in declared.items():
            for d in depends:
                self.assertIn(d, declared, "%s depends on an undeclared library %s" % (name, d))
                self.assertNotIn(name, allowed[d], "a cycle: %s and %s depend on each other" % (name, d))
        for concern in declared:
            self.assertTrue(os.path.isdir(os.path.join(SOURCE_DIR, "src", "core", concern)), concern)
            self.assertTrue(os.path.isdir(os.path.join(SOURCE_DIR, "include", "physics_mapper", "core", concern)))
            self.assertTrue(os.path.isdir(os.path.join(SOURCE_DIR, "test", "core", concern)), concern)

    def test_a_core_library_includes_only_what_it_depends_on(self):
        declared, allowed = core_libraries()
        bad = []
        for concern in declared:
            for path in code_files(os.path.join("src", "core", concern),
                                   os.path.join("include", "physics_mapper", "core", concern)):
                for inc in includes(path):
                    if inc.startswith("physics_mapper/") and not inc.startswith("physics_mapper/core/"):
                        bad.append("%s includes %s, outside the core" % (relative(path), inc))
                    m = CORE_INCLUDE.match(inc)
                    if m and m.group(1) not in allowed[concern]:
                        bad.append("%s (%s) includes %s of %s, which it does not depend on"
                                   % (relative(path), concern, inc, m.group(1)))
        self.assertEqual(bad, [])

    def test_no_header_is_reached_through_a_parent_directory(self):
        bad = ["%s: %s" % (relative(p), inc) for p in code_files("src", "include", "test", "tools")
               for inc in includes(p) if "../" in inc]
        self.assertEqual(bad, [])

    def test_the_ros_layer_includes_no_core_internal(self):
        bad = ["%s: %s" % (relative(p), inc)
               for p in list(code_files("src/ros", "include/physics_mapper/ros", "test/ros"))
               + [os.path.join(SOURCE_DIR, "src", "physics_mapper_node.cpp")]
               for inc in includes(p) if "/internal/" in inc]
        self.assertEqual(bad, [])

    def test_each_third_party_library_is_wrapped_by_one_core_library(self):
        cmake = read(os.path.join(SOURCE_DIR, "CMakeLists.txt"))
        links = re.findall(r"target_link_libraries\(\$\{PROJECT_NAME\}_([a-z_]+)\s([^)]*)\)", cmake)
        for name, (prefix, link, wrapper) in THIRD_PARTY.items():
            linking = sorted({target for target, args in links if link in args.split()})
            self.assertEqual([t for t in linking if t != wrapper + "_test"], [wrapper],
                             "%s is linked by %s" % (name, linking))
            including = sorted({relative(p) for p in code_files("src", "include")
                                for inc in includes(p) if inc.startswith(prefix)})
            for path in including:
                self.assertTrue(path.startswith((os.path.join("src", "core", wrapper) + os.sep,
                                                 os.path.join("include", "physics_mapper", "core", wrapper,
                                                              "internal") + os.sep)),
                                "%s includes %s; only the %s library may" % (path, name, wrapper))


if __name__ == "__main__":
    if "--text" in sys.argv:
        sys.argv.remove("--text")
        unittest.main()
    else:
        import rosunit

        rosunit.unitrun("physics_mapper", "architecture", ArchitectureTest)
