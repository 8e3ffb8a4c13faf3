#!/usr/bin/env bash
# ASan + UBSan build of physics_mapper and its tests, in a workspace of its own (the normal
# build is untouched), then the test suite against it. Prints one line per suite and a verdict:
# memory errors, undefined behaviour and leaks found in the reports of every process the tests
# started (the node under rostest included).
#
#   tools/sanitize.sh            gtests (test/core, test/ros/unit) and the node's rostests (test/ros/node, test/fuzz)
#   tools/sanitize.sh --gtests   the gtests only (none needs a roscore)
#
# Environment: PHYSICS_MAPPER_SANITIZE_WS (default /tmp/physics_mapper_sanitize_ws), JOBS (2).
# Sanitizer reports go to $WS/sanitizer/<program>.<pid>; the run fails when one reports an error.
set -uo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
ws="${PHYSICS_MAPPER_SANITIZE_WS:-/tmp/physics_mapper_sanitize_ws}"
jobs="${JOBS:-2}"
only_gtests=false
[ "${1:-}" = "--gtests" ] && only_gtests=true

export PATH="/usr/bin:$PATH"
[ -n "${ROS_HOSTNAME:-}" ] || [ -n "${ROS_IP:-}" ] || export ROS_IP=127.0.0.1
mkdir -p "$ws/src" "$ws/sanitizer"
ln -sfn "$repo" "$ws/src/physics_mapper"
flags="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g -O1"
cd "$ws"
echo "[sanitize] building in $ws ($flags)"
if ! nice catkin_make -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
    -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" -j"$jobs" > "$ws/build.log" 2>&1 ||
   ! nice catkin_make -j"$jobs" tests >> "$ws/build.log" 2>&1; then
  tail -30 "$ws/build.log"
  echo "[sanitize] build failed (full log: $ws/build.log)"
  exit 1
fi
set +u  # the ROS setup scripts read unset variables
# shellcheck disable=SC1091
source "$ws/devel/setup.bash"
set -u
rm -f "$ws"/sanitizer/asan.* "$ws"/sanitizer/ubsan.* "$ws"/sanitizer/*.out
# ODE, roscpp and Python are not instrumented; their leaks at exit are not ours.
cat > "$ws/lsan.supp" <<'SUPP'
leak:libode
leak:libroscpp
leak:librosconsole
leak:libxmlrpcpp
leak:liblog4cxx
leak:libpython
SUPP
export ROS_TEST_RESULTS_DIR="$ws/sanitizer/results"
rm -rf "$ROS_TEST_RESULTS_DIR"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:log_path=$ws/sanitizer/asan"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:log_path=$ws/sanitizer/ubsan"
export LSAN_OPTIONS="suppressions=$ws/lsan.supp"
status=0
run() {
  local name="$1"; shift
  local start=$SECONDS
  if "$@" > "$ws/sanitizer/$name.out" 2>&1; then
    echo "[sanitize] $name: passed ($((SECONDS - start)) s)"
  else
    echo "[sanitize] $name: FAILED ($((SECONDS - start)) s, output: $ws/sanitizer/$name.out)"
    status=1
  fi
}
bin="$ws/devel/lib/physics_mapper"
for concern in common geometry model mesh physics depth result refine search; do
  run "${concern}_gtest" "$bin/physics_mapper_${concern}_test"
done
# The ROS layer's master-free gtests (test/ros/unit).
run ros_gtest "$bin/physics_mapper_ros_test"
if ! $only_gtests; then
  for t in bad_inputs bad_inputs_topics report_scenes topics; do
    run "rostest_$t" rostest physics_mapper "$t.test"
  done
  run "rostest_fuzz_short" rostest physics_mapper fuzz.test service_inputs:=150 topic_inputs:=40
  # rostest says SUCCESS with 0 tests when its test process died: count the XML results too.
  run "test_results" /usr/bin/python3 "$repo/tools/count_test_results.py" "$ROS_TEST_RESULTS_DIR"
  cat "$ws/sanitizer/test_results.out"
fi
reports=$(ls "$ws"/sanitizer/asan.* "$ws"/sanitizer/ubsan.* 2>/dev/null | wc -l)
errors=$(cat "$ws"/sanitizer/asan.* "$ws"/sanitizer/ubsan.* 2>/dev/null | grep -c -E "ERROR: (AddressSanitizer|LeakSanitizer)|runtime error:")
echo "[sanitize] sanitizer reports: $reports files, $errors errors (in $ws/sanitizer)"
[ "$errors" -eq 0 ] || status=1
[ "$status" -eq 0 ] && echo "[sanitize] clean" || echo "[sanitize] FAILED"
exit "$status"
