cmake_minimum_required(VERSION 3.10)
project(andabata_description)

find_package(catkin REQUIRED)
catkin_package()

install(DIRECTORY config urdf DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
