cmake_minimum_required(VERSION 3.10)
project(andabata_description)

find_package(catkin REQUIRED)
# andabata_python.cmake: how the other packages install their Python nodes (no code here).
catkin_package(CFG_EXTRAS andabata_python.cmake)

install(DIRECTORY config urdf DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
