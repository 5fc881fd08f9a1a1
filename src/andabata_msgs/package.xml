<?xml version="1.0"?>
<package format="3">
  <name>andabata_msgs</name>
  <version>0.1.0</version>
  <description>Messages, services and the action of the Andabata navigation stack: polar
    traversability map, motion direction, point labels, waypoint missions, simulator services.</description>
  <maintainer email="andabata@example.org">Andabata developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>actionlib_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>std_msgs</depend>
  <exec_depend>diagnostic_updater</exec_depend>  <!-- node_diagnostics -->
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <test_depend>python3-pytest</test_depend>
</package>
