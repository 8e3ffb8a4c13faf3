#!/usr/bin/env bash
# Regenerates docs/architecture.png (docs/architecture.md): the package's CMake targets (the core
# libraries, the ROS layer, the node, the nodelet and the tools) with their link dependencies and
# the third-party libraries each wraps, from `cmake --graphviz` on a configured build directory.
# Only the package's own targets and the libraries named below are kept; every dependency that
# follows from others (A -> B -> C makes A -> C) is left out (graphviz's tred), then dot draws it.
#
#   tools/architecture_graph.sh [BUILD_DIR] [OUTPUT_PNG]
#
# BUILD_DIR: a configured catkin build directory (default: the build/ of this clone's workspace,
# tools/setup.sh --print-workspace). cmake re-runs its configure step there; nothing is built.
# OUTPUT_PNG: default docs/architecture.png. Needs graphviz (dot, tred).
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$(bash "${repo}/tools/setup.sh" --print-workspace)/build}"
output="${2:-${repo}/docs/architecture.png}"
tmp="$(mktemp -d)"
trap 'rm -rf "${tmp}"' EXIT

export PATH="/usr/bin:${PATH}"
cmake --graphviz="${tmp}/targets.dot" "${build}" > "${tmp}/cmake.log" 2>&1 ||
  { tail -20 "${tmp}/cmake.log"; echo "[architecture_graph] cmake failed in ${build}" >&2; exit 1; }

/usr/bin/python3 - "${tmp}/targets.dot" > "${tmp}/architecture.dot" <<'PYTHON'
"""cmake's target graph -> the architecture picture: the package's targets in layers, the
third-party libraries they wrap, and ROS as one node."""
import re
import sys

PREFIX = "physics_mapper_"
CORE = ["common", "geometry", "model", "mesh", "physics", "depth", "result", "refine", "search", "mapping"]
ROS = ["ros", "node", "nodelet"]
TOOLS = ["solve", "tree", "benchmark", "depth_benchmark"]
# Third-party libraries shown, by a pattern of cmake's node label.
EXTERNAL = [("ODE", r"libode\b"), ("Embree", r"^embree$"), ("qhull", r"libqhull_r"), ("assimp", r"assimp"),
            ("nlohmann JSON", r"nlohmann_json"),
            ("ROS: roscpp, tf2, ...", r"/(lib(roscpp|rosconsole|tf2|nodeletlib|bondcpp|class_loader|"
                                          r"diagnostic_updater|dynamic_reconfigure|roslib|xmlrpcpp)\w*)\.so")]

labels, edges = {}, []
for line in open(sys.argv[1]):
    node = re.match(r'\s*"(node\d+)"\s*\[\s*label\s*=\s*"([^"]*)"', line)
    if node:
        labels[node.group(1)] = node.group(2).replace("\\n", "")
    edge = re.match(r'\s*"(node\d+)"\s*->\s*"(node\d+)"', line)
    if edge:
        edges.append((edge.group(1), edge.group(2)))


def name_of(label):
    """The picture's node for a cmake label, or None to leave it out."""
    if label.startswith(PREFIX) and label[len(PREFIX):] in CORE + ROS + TOOLS:
        return label[len(PREFIX):]
    for name, pattern in EXTERNAL:
        if re.search(pattern, label):
            return name
    return None


kept = set()
links = set()
for a, b in edges:
    src, dst = name_of(labels.get(a, "")), name_of(labels.get(b, ""))
    if src and src in CORE + ROS + TOOLS:
        kept.add(src)
        if dst and dst != src:
            kept.add(dst)
            links.add((src, dst))
for label in labels.values():
    name = name_of(label)
    if name in CORE + ROS + TOOLS:
        kept.add(name)


def node(name, style):
    return '    "%s" [%s];' % (name, style)


print("digraph physics_mapper {")
print('  graph [rankdir=TB, fontname="Helvetica", fontsize=11, nodesep=0.25, ranksep=0.35];')
print('  node [shape=box, style="rounded,filled", fontname="Helvetica", fontsize=10, height=0.3];')
print('  edge [arrowsize=0.6, color="#555555"];')
groups = [("core", "the core (ROS-free)", CORE, 'fillcolor="#dbe8f7"'),
          ("ros", "ROS layer", ROS, 'fillcolor="#f7e3c6"'),
          ("tools", "tools (no ROS)", TOOLS, 'fillcolor="#e0f0d8"')]
for key, title, names, style in groups:
    print('  subgraph cluster_%s {' % key)
    print('    label="%s"; style="rounded,dashed"; color="#999999";' % title)
    for name in names:
        if name in kept:
            print(node(name, style))
    print("  }")
for name, _ in EXTERNAL:
    if name in kept:
        print(node(name, 'shape=box, style="filled", fillcolor="#eeeeee", fontcolor="#444444"'))
for src, dst in sorted(links):
    print('  "%s" -> "%s";' % (src, dst))
print("}")
PYTHON

tred "${tmp}/architecture.dot" > "${tmp}/reduced.dot"
dot -Tpng -Gdpi=72 "${tmp}/reduced.dot" -o "${output}"
echo "[architecture_graph] wrote ${output} ($(stat -c %s "${output}") bytes)"
