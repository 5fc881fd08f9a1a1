<?xml version="1.0"?>
<package format="3">
  <name>andabata_bringup</name>
  <version>0.1.0</version>
  <description>Andabata bringup: launch files, parameters, missions, the run_mission tool and
    its report, end-to-end rostests.</description>
  <maintainer email="andabata@example.org">Andabata developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <buildtool_depend>python3-setuptools</buildtool_depend>
  <exec_depend>actionlib_msgs</exec_depend>
  <exec_depend>andabata_bullet_sim</exec_depend>
  <depend>andabata_description</depend>
  <exec_depend>andabata_msgs</exec_depend>
  <exec_depend>andabata_navigation</exec_depend>
  <exec_depend>andabata_perception</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>python3-geographiclib</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-rospkg</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>rosgraph</exec_depend>
  <exec_depend>roslib</exec_depend>
  <exec_depend>rosnode</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <test_depend>actionlib</test_depend>
  <test_depend>diagnostic_msgs</test_depend>
  <test_depend>python3-catkin-pkg</test_depend>  <!-- test_package_graph -->
  <test_depend>python3-pytest</test_depend>
  <test_depend>roslaunch</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rostopic</test_depend>
</package>
