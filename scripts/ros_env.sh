# Sourced by the Makefile: the ROS of this machine (Debian's lives in /usr and needs nothing).
if [ -f /opt/ros/noetic/setup.bash ] && [ -z "${ROS_DISTRO:-}" ]; then
  source /opt/ros/noetic/setup.bash
fi
