cmake_minimum_required(VERSION 3.10)
project(andabata_bringup)

find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

catkin_install_python(PROGRAMS
  scripts/run_mission
  test/roundtrip_test.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(test)
  add_rostest(test/master_roundtrip.test)
  # ROS-free core: mission outcome, metrics, figures and the report on synthetic data.
  catkin_run_tests_target("pytest" "${PROJECT_NAME}_unit" "pytest-${PROJECT_NAME}.xml"
    COMMAND "${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/test/unit --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-${PROJECT_NAME}.xml")
endif()
