cmake_minimum_required(VERSION 3.10)
project(andabata_training)

find_package(catkin REQUIRED COMPONENTS andabata_description)
catkin_package()

andabata_install_python(PROGRAMS scripts/no_return_survey.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# train_model.py is a source-tree tool (`make model`): it rewrites andabata_perception's
# committed model and data, so it gets a devel/ relay for rosrun and is not installed.
andabata_devel_python(scripts/train_model.py)
install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch IGNORE_UNSET_ARGS)
endif()
