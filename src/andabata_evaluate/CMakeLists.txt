cmake_minimum_required(VERSION 3.10)
project(andabata_evaluate)

find_package(catkin REQUIRED COMPONENTS andabata_description)
catkin_python_setup()
catkin_package()

#catkin_lint: ignore uninstalled_script (andabata_install_python installs them; bench/ is not)
andabata_install_python(PROGRAMS
  scripts/andabata_evaluate
  scripts/andabata_tune
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # The ROS-free core: grid, runner (with real run_mission where a test needs it), Dask cluster,
  # table and summary, the study's space and score.
  catkin_run_tests_target("pytest" "${PROJECT_NAME}_unit" "pytest-${PROJECT_NAME}.xml"
    COMMAND "${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/test/unit --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-${PROJECT_NAME}.xml")
endif()
