#!/usr/bin/env bash
# make demo: the three-waypoint mission in the default natural world, report in results/demo/.
# Synchronous mode with real_time_factor 0: the simulator runs as fast as the machine allows
# but waits for each 3D scan's first map, so the machine's speed never changes the outcome.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! rospack find andabata_bringup >/dev/null 2>&1 || [ ! -e devel/lib/andabata_bringup/run_mission ]; then
  echo "demo: run_mission is not built yet: run make build" >&2
  exit 1
fi
status=0
# Paced at 2.5x: at the ~4x this machine reaches unpaced, the Python nodes fall behind the clock
# under their sim-time watchdogs (steering's 0.2 s IMU timeout stopped the robot 19 times, the
# odometry took the treads as stopped 4 times) and the robot got stuck before waypoint 3.
rosrun andabata_bringup run_mission --out results/demo --rtf 2.5 --sync "$@" || status=$?
if [ -f results/demo/report.html ]; then
  echo "demo: report in $PWD/results/demo/report.html (metrics: results/demo/metrics.json)"
fi
exit $status
