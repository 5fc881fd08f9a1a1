cmake_minimum_required(VERSION 3.10)
project(andabata_perception)

set(CATKIN_DEPS andabata_msgs laser_geometry nodelet pcl_conversions roscpp sensor_msgs tf2
  tf2_ros tf2_sensor_msgs)
find_package(catkin REQUIRED COMPONENTS ${CATKIN_DEPS})
find_package(Eigen3 REQUIRED)
find_package(PCL REQUIRED COMPONENTS common kdtree)
catkin_package(CATKIN_DEPENDS ${CATKIN_DEPS} DEPENDS EIGEN3 PCL)
