#!/usr/bin/env bash
# Installs, builds and runs every test of physics_mapper (gtests of the core, ROS gtests and
# rostests), then prints "N passed, N failed, N skipped" counted from the JUnit XML results.
# Exits non-zero when a test failed or when no test ran.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
ws="$(bash "${repo}/tools/setup.sh" | tail -n 1)"
cd "${ws}"
# Make /usr/bin first so that rostest's Python nodes and tools use the ROS interpreter.
export PATH="/usr/bin:${PATH}"
# Nodes talk over loopback (127.0.0.1), whatever the machine's hostname resolves to (a fresh
# machine or a chroot may not list it in /etc/hosts, and "localhost" may resolve to ::1 first).
if [ -z "${ROS_HOSTNAME:-}" ] && [ -z "${ROS_IP:-}" ]; then
  export ROS_IP=127.0.0.1
fi
set +u
# shellcheck disable=SC1091
source devel/setup.bash
set -u
rm -rf build/test_results
# run_tests exits 0 even when tests fail; the verdict comes from the XML below.
catkin_make run_tests -j2 || echo "[test] catkin_make run_tests returned non-zero" >&2
exec /usr/bin/python3 "${repo}/tools/count_test_results.py" build/test_results
