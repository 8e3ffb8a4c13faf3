#!/usr/bin/env bash
# Records the pyramid demo's inputs again into data/pyramid_hypotheses.bag: the simulated
# perception alone (no physics_mapper_node) publishes the three cubes' hypothesis topics and the
# ground truth; rosbag records them, and /tf_static, for DURATION seconds (default 15).
#   bash scripts/record_demo_bag.sh [output.bag]      (with the workspace's setup.bash sourced)
# The perception is seeded (seed 0), so the hypotheses are those of every other run; only the
# stamps differ. Uses the running ROS master, or starts one through roslaunch.
#
# /tf is not recorded: the demo's hypotheses are in the world frame (map) and need no transform,
# and a /tf recorded while physics_mapper_node runs holds the node's own map -> object frames,
# which the node sends again on replay (tf2: TF_REPEATED_DATA). See the README, "Record and
# replay", for a perception whose frames need /tf.
set -euo pipefail

# Default output: the source tree's data/ (installed, the script has none: ./ instead).
data_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/data"
[ -d "${data_dir}" ] || data_dir="${PWD}"
out="${1:-${data_dir}/pyramid_hypotheses.bag}"
duration="${DURATION:-15}"
topics=(
  /perception/cube_left /perception/cube_right /perception/cube_top
  /simulated_perception/ground_truth /simulated_perception/ground_truth_markers
  /tf_static
)

roslaunch physics_mapper demo.launch scene:=pyramid mapper:=false console:=false &
launch_pid=$!
cleanup() {
  kill -INT "${launch_pid}" 2>/dev/null || true
  wait "${launch_pid}" 2>/dev/null || true
}
trap cleanup EXIT

# Wait for the master (the first perception cycle is one period after the node starts).
for _ in $(seq 1 100); do
  rostopic list >/dev/null 2>&1 && break
  sleep 0.1
done
rosbag record --duration="${duration}" -O "${out}" "${topics[@]}"
rosbag info "${out}"
