#!/usr/bin/env bash
# The install space as a user gets it (`make install-check`, part of `make test`), after
# `catkin_make install` into install/. In an environment that has install/setup.bash and not
# devel/ (nor src/) on ROS_PACKAGE_PATH, CMAKE_PREFIX_PATH or PYTHONPATH:
#   - no test is installed, and every installed Python program starts with PYTHON (the
#     interpreter the workspace was built with, which sees rospy and pybullet);
#   - every installed launch file passes roslaunch-check;
#   - mission.launch from install/ (simulator, perception, navigation, mission client) starts
#     and its nodes publish: a classified cloud, a polar map, a direction and cmd_vel.
#
#   scripts/install_check.sh PYTHON
set -euo pipefail
cd "$(dirname "$0")/.."
ws=$PWD
py=${1:?usage: scripts/install_check.sh PYTHON}
[ -f install/setup.bash ] || { echo "install_check: no install/setup.bash (catkin_make install)" >&2; exit 1; }

if [ -z "${ANDABATA_INSTALL_CHECK_CLEAN:-}" ]; then
  # Start again with nothing of this shell's ROS environment (it may have sourced devel/).
  exec env -i HOME="$HOME" PATH=/usr/local/bin:/usr/bin:/bin LANG=C.UTF-8 \
    ANDABATA_INSTALL_CHECK_CLEAN=1 bash --noprofile --norc "$0" "$py"
fi

fail() { echo "install_check: $*" >&2; exit 1; }
set +u
source scripts/ros_env.sh
source install/setup.bash
set -u
for var in ROS_PACKAGE_PATH CMAKE_PREFIX_PATH PYTHONPATH; do
  case ":${!var:-}:" in
    *":$ws/devel"*|*":$ws/src"*) fail "$var still leads to devel/ or src/: ${!var}" ;;
  esac
done
[ "$(rospack find andabata_bringup)" = "$ws/install/share/andabata_bringup" ] \
  || fail "andabata_bringup is not found in install/: $(rospack find andabata_bringup)"

tests=$(find install/lib/andabata_* install/share/andabata_* \( -name '*_test.py' -o -name '*_check.py' \
  -o -name '*.test' -o -name test -type d \) -print)
[ -z "$tests" ] || fail "tests installed: $tests"
for f in install/lib/andabata_*/*; do
  first=$(head -n 1 "$f" | tr -d '\0')
  if [[ $first == '#!'*python* && $first != "#!$py" ]]; then
    fail "$f starts with '$first', not #!$py"
  fi
done

check=$(rospack find roslaunch)/scripts/roslaunch-check
export ROS_HOME=$(mktemp -d /tmp/andabata_install_check.XXXXXX)
trap 'rm -rf "$ROS_HOME"' EXIT
for dir in install/share/andabata_*/launch; do   # one roslaunch-check per folder: all its files
  python3 "$check" -i "$dir" >"$ROS_HOME/check.log" 2>&1 \
    || { cat "$ROS_HOME/check.log" >&2; fail "roslaunch-check $dir"; }
done
echo "install_check: $(find install/share/andabata_* -name '*.launch' | wc -l) installed launch files" \
  "pass roslaunch-check"

# One short simulated mission from install/, on a master of its own.
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("", 0)); print(s.getsockname()[1])')
export ROS_HOSTNAME=localhost ROS_MASTER_URI=http://localhost:$port
setsid roslaunch -p "$port" andabata_bringup mission.launch real_time_factor:=0 synchronous:=true \
  >"$ROS_HOME/mission.log" 2>&1 &
launch=$!
stop() { kill -INT -- "-$launch" 2>/dev/null || true; wait "$launch" 2>/dev/null || true; }
for _ in $(seq 60); do rostopic list >/dev/null 2>&1 && break; sleep 1; done
for topic in points/classified traversability_map motion_direction cmd_vel; do
  # generous: the classifier loads its forest first, and the machine may be loaded
  if ! timeout 240 rostopic echo -n 1 --noarr "$topic" >/dev/null 2>&1; then
    stop
    tail -n 40 "$ROS_HOME/mission.log" >&2
    fail "mission.launch from install/: nothing on $topic"
  fi
  echo "install_check: $topic published (mission.launch from install/)"
done
stop
echo "install_check: ok"
