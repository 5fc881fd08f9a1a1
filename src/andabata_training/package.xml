<?xml version="1.0"?>
<package format="3">
  <name>andabata_training</name>
  <version>0.1.0</version>
  <description>Training and diagnosis of Andabata's traversability model in the simulator:
    train_model.py (recording, evaluation, fit), the labelled recordings' launch files, the
    runtime label bench and the no-return survey. Its dependencies (the simulator, bringup,
    navigation's odometry) stay out of andabata_perception.</description>
  <maintainer email="andabata@example.org">Andabata developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>andabata_description</build_depend>  <!-- andabata_install_python -->
  <exec_depend>andabata_bringup</exec_depend>
  <exec_depend>andabata_bullet_sim</exec_depend>
  <exec_depend>andabata_description</exec_depend>
  <exec_depend>andabata_msgs</exec_depend>
  <exec_depend>andabata_navigation</exec_depend>
  <exec_depend>andabata_perception</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-rospkg</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>roslib</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <test_depend>roslaunch</test_depend>
</package>
