cmake_minimum_required(VERSION 3.10)
project(andabata_bullet_sim)

find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

catkin_install_python(PROGRAMS
  nodes/bullet_sim_node.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(DIRECTORY config worlds DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
