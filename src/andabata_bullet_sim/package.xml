<?xml version="1.0"?>
<package format="3">
  <name>andabata_bullet_sim</name>
  <version>0.1.0</version>
  <description>Headless pybullet simulator of Andabata in a natural world: the robot with its
    suspension and skid steering, the spinning 2D lidar, IMU with compass, GPS and /clock,
    publishing what the real drivers publish; world files and their generator.</description>
  <maintainer email="andabata@example.org">Andabata developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <buildtool_depend>python3-setuptools</buildtool_depend>
  <depend>andabata_description</depend>
  <exec_depend>andabata_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>diagnostic_updater</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>andabata_navigation</exec_depend>  <!-- the footprint of generated worlds -->
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-pil</exec_depend>
  <exec_depend>python3-pybullet-pip</exec_depend>  <!-- rosdep rule: pip; make build: .venv -->
  <exec_depend>python3-rospkg</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>rostest</test_depend>
</package>
