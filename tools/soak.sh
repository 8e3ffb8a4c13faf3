#!/usr/bin/env bash
# Soak test of physics_mapper_node: 10 minutes (or $1 seconds) of three object topics at 100 Hz,
# two service clients in a loop and the committed bag replayed in a loop at 10x with its clock.
# Prints a Markdown table: latency percentiles, messages sent / received / lost / skipped and
# RSS growth per hour. Needs the package built and sourced (devel/setup.bash).
#
#   tools/soak.sh [duration_sec] [report_file]
#
# Starts its own master on SOAK_PORT (default 11302) and stops everything at the end.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
duration="${1:-600}"
report="${2:-}"
port="${SOAK_PORT:-11302}"
export PATH="/usr/bin:$PATH"
[ -n "${ROS_HOSTNAME:-}" ] || [ -n "${ROS_IP:-}" ] || export ROS_IP=127.0.0.1
export ROS_MASTER_URI="http://127.0.0.1:$port"
exec roslaunch -p "$port" "$repo/tools/soak.launch" duration_sec:="$duration" report_file:="$report"
