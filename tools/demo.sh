#!/usr/bin/env bash
# Installs, builds and runs the physics_mapper demo headless: simulated perception (one particle
# filter per object) feeds the node, and a console view prints every search's choice and its
# error against ground truth. Ends by itself after DURATION seconds (default 20).
#   bash tools/demo.sh [scene]     scene: pyramid (default), stack, peg_in_hole, sphere_groove, table
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
ws="$(bash "${repo}/tools/setup.sh" | tail -n 1)"
export PATH="/usr/bin:${PATH}"
# Nodes talk over loopback (127.0.0.1), whatever the machine's hostname resolves to (a fresh
# machine or a chroot may not list it in /etc/hosts, and "localhost" may resolve to ::1 first).
if [ -z "${ROS_HOSTNAME:-}" ] && [ -z "${ROS_IP:-}" ]; then
  export ROS_IP=127.0.0.1
fi
set +u
# shellcheck disable=SC1091
source "${ws}/devel/setup.bash"
set -u
exec roslaunch physics_mapper demo.launch scene:="${1:-pyramid}" rviz:=false duration:="${DURATION:-20}"
