cmake_minimum_required(VERSION 3.10)
project(andabata_navigation)

find_package(catkin REQUIRED COMPONENTS andabata_description dynamic_reconfigure)
catkin_python_setup()
generate_dynamic_reconfigure_options(cfg/Navigator.cfg cfg/Steering.cfg)
catkin_package(CATKIN_DEPENDS dynamic_reconfigure)

andabata_install_python(PROGRAMS
  nodes/odometry_node.py
  nodes/reactive_navigator_node.py
  nodes/steering_node.py
  nodes/waypoint_navigator_node.py
  nodes/send_mission_node.py
  nodes/view_node.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# Started by bench/odometry_drift.launch from the source tree.
andabata_devel_python(bench/drift_mission.py)

if(CATKIN_ENABLE_TESTING)
  andabata_devel_python(test/rostest/chain_test.py test/rostest/watchdog_test.py
    test/rostest/mission_test.py test/rostest/bad_drivers_test.py test/rostest/views_test.py)
  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)
  # The ROS-free core: pytest, no master.
  catkin_run_tests_target("pytest" "${PROJECT_NAME}_unit" "pytest-${PROJECT_NAME}.xml"
    COMMAND "${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/test/unit --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-${PROJECT_NAME}.xml"
    DEPENDENCIES ${PROJECT_NAME}_gencfg)
  roslaunch_add_file_check(launch)
  add_rostest(test/rostest/chain.test)
  add_rostest(test/rostest/watchdog.test)
  add_rostest(test/rostest/mission.test)
  add_rostest(test/rostest/bad_drivers.test)
  add_rostest(test/rostest/views.test)
endif()
