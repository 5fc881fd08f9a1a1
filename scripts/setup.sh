#!/usr/bin/env bash
# One-command set-up of the Andabata workspace: system packages, then the PyPI-only ones in .venv.
# Idempotent: a second run with nothing missing only checks, in a few seconds.
#
#   Debian 12 / 13: ROS 1 comes from Debian's own packages (installed into /usr).
#   Ubuntu 20.04 with /opt/ros/noetic: that ROS is used; the same apt names are not valid there,
#   so the script installs the ros-noetic-* equivalents through rosdep (untested here).
set -euo pipefail
cd "$(dirname "$0")/.."
ws=$PWD

# The interpreter that sees rospy. Never the first python3 on PATH (it may be a pyenv one).
sys_python=/usr/bin/python3
as_root() { if [ "$(id -u)" = 0 ]; then "$@"; else sudo "$@"; fi; }

# What the package.xml files declare, by their Debian names (andabata_bringup's
# test_package_graph checks the package graph; nanoflann is vendored in andabata_perception).
debian_packages=(
  # ROS 1 core, build and test tools
  ros-base-dev ros-message-generation ros-message-runtime python3-rostest librostest-dev
  python3-roslaunch python3-rosbag librosbag-dev python3-rosnode python3-rostopic catkin-lint
  rosbash  # rosrun, for `rosrun andabata_bringup run_mission`
  # messages
  libstd-msgs-dev python3-std-msgs libstd-srvs-dev python3-std-srvs libgeometry-msgs-dev
  python3-geometry-msgs libsensor-msgs-dev python3-sensor-msgs libnav-msgs-dev python3-nav-msgs
  libvisualization-msgs-dev python3-visualization-msgs libactionlib-msgs-dev python3-actionlib-msgs
  # ROS libraries
  libtf2-ros-dev python3-tf2-ros libtf2-eigen-dev ros-robot-state-publisher python3-actionlib
  python3-dynamic-reconfigure libdynamic-reconfigure-config-init-mutex-dev libnodelet-dev
  libpcl-conversions-dev libcv-bridge-dev python3-cv-bridge python3-opencv
  libdiagnostic-updater-dev python3-diagnostic-updater libdiagnostic-msgs-dev python3-diagnostic-msgs
  # C++ libraries and toolchain
  libpcl-dev libeigen3-dev libopencv-dev libgtest-dev g++ cmake make
  # Python libraries
  python3-sklearn python3-numpy python3-scipy python3-matplotlib python3-geographiclib
  python3-tqdm python3-yaml python3-pil python3-pytest python3-venv python3-dev python3-pip
  python3-catkin-pkg python3-rospkg
  # andabata_evaluate: missions on Dask, the Optuna study, its table
  python3-dask python3-distributed python3-optuna python3-pandas
  hostname
)

missing_debian() {
  # One dpkg-query for the whole list; no process substitution (a chroot may lack /dev/fd).
  local p installed
  installed=" $(dpkg-query -W -f='${Package} ${Status}\n' "${debian_packages[@]}" 2>/dev/null \
    | awk '/ install ok installed$/ {print $1}' | tr '\n' ' ') "
  for p in "${debian_packages[@]}"; do
    [[ $installed == *" $p "* ]] || echo "$p"
  done
}

venv_extra=()   # PyPI packages beyond requirements.txt where the distribution lacks them
if [ -f /opt/ros/noetic/setup.bash ]; then
  echo "setup: using ROS Noetic from /opt/ros/noetic"
  set +u; source /opt/ros/noetic/setup.bash; set -u
  as_root apt-get install -y -q python3-rosdep python3-venv python3-pip python3-sklearn \
    python3-matplotlib python3-geographiclib python3-tqdm python3-pytest catkin-lint
  [ -f /etc/ros/rosdep/sources.list.d/20-default.list ] || as_root rosdep init
  rosdep update
  # andabata_evaluate's Dask and Optuna have no rosdep rule: from PyPI into .venv (below).
  rosdep install --from-paths src --ignore-src -y \
    --skip-keys "python3-dask python3-distributed python3-optuna python3-pybullet-pip"
  venv_extra=(dask distributed optuna)
elif command -v apt-get >/dev/null; then
  need=($(missing_debian))
  if [ ${#need[@]} -gt 0 ]; then
    echo "setup: installing ${#need[@]} Debian packages: ${need[*]}"
    as_root apt-get update -q
    as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${need[@]}"
  fi
else
  echo "setup: neither Debian packages nor /opt/ros/noetic found; see README" >&2
  exit 1
fi

# PyPI-only packages (pybullet: rosdep key python3-pybullet-pip), in a venv that still sees
# rospy and the Debian packages.
venv=$ws/.venv
stamp=$venv/.requirements.sha
want=$(cat requirements.txt <("$sys_python" -V) | sha256sum | cut -d' ' -f1)
[ ${#venv_extra[@]} -eq 0 ] || want=$(echo "$want ${venv_extra[*]}" | sha256sum | cut -d' ' -f1)
if [ ! -x "$venv/bin/python3" ] || [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
  echo "setup: creating $venv (pybullet builds from source on Python 3.13: ~3 minutes)"
  "$sys_python" -m venv --system-site-packages "$venv"
  # GCC 14 (Debian 13) rejects pybullet's NumPy pointer casts unless told they are warnings.
  CFLAGS="${CFLAGS:-} -Wno-error=incompatible-pointer-types" \
    "$venv/bin/python3" -m pip install -q --disable-pip-version-check -r requirements.txt \
      "${venv_extra[@]}"
  echo "$want" >"$stamp"
fi
"$venv/bin/python3" -c 'import rospy, pybullet, sklearn' >/dev/null \
  || { echo "setup: .venv cannot import rospy, pybullet and sklearn together" >&2; exit 1; }
echo "setup: ok"
