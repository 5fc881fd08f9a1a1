<?xml version="1.0"?>
<package format="3">
  <name>andabata_perception</name>
  <version>0.1.0</version>
  <description>Perception of Andabata: assembles the spinning 2D scans into levelled 3D scans,
    computes per-point kNN features on PCL (search backend: PCL's kd-tree or octree, or nanoflann), and labels points with a random forest.</description>
  <maintainer email="andabata@example.org">Andabata developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <buildtool_depend>python3-setuptools</buildtool_depend>
  <build_depend>andabata_description</build_depend>  <!-- andabata_install_python -->
  <depend>andabata_msgs</depend>
  <depend>cv_bridge</depend>
  <depend>diagnostic_updater</depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <depend>libopencv-dev</depend>
  <depend>libpcl-all-dev</depend>
  <depend>pcl_conversions</depend>
  <depend>eigen</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_eigen</depend>
  <depend>tf2_ros</depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-rospkg</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-sklearn</exec_depend>
  <exec_depend>rospy</exec_depend>
  <test_depend>gtest</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>roslaunch</test_depend>
  <test_depend>rosgraph_msgs</test_depend>
  <test_depend>rosnode</test_depend>
  <test_depend>rostest</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
