#!/usr/bin/env bash
# make demo: the three-waypoint mission in the default natural world, report in results/demo/.
# Synchronous mode with real_time_factor 0: the simulator runs as fast as the machine allows
# but waits for each 3D scan's first map and for late odometry or steering (sim.yaml sync), so
# the machine's speed never changes what the stack sees.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! rospack find andabata_bringup >/dev/null 2>&1 || [ ! -e devel/lib/andabata_bringup/run_mission ]; then
  echo "demo: run_mission is not built yet: run make build" >&2
  exit 1
fi
status=0
rosrun andabata_bringup run_mission --out results/demo --rtf 0 --sync "$@" || status=$?
if [ -f results/demo/report.html ]; then
  echo "demo: report in $PWD/results/demo/report.html (metrics: results/demo/metrics.json)"
fi
exit $status
