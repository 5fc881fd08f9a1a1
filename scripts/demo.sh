#!/usr/bin/env bash
# make demo: the three-waypoint mission in the default natural world, report in results/demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! rospack find andabata_bringup >/dev/null 2>&1 || [ ! -e devel/lib/andabata_bringup/run_mission ]; then
  echo "demo: run_mission is not built yet (issue: missions end to end)" >&2
  exit 1
fi
exec rosrun andabata_bringup run_mission --out results/demo "$@"
