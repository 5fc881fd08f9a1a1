cmake_minimum_required(VERSION 3.10)
project(andabata_bullet_sim)

find_package(catkin REQUIRED COMPONENTS andabata_description)
catkin_python_setup()
catkin_package()

andabata_install_python(PROGRAMS
  nodes/bullet_sim_node.py
  scripts/generate_world
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY config worlds DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  andabata_devel_python(test/rostest/sim_contract_test.py test/rostest/sim_services_test.py)
  find_package(rostest REQUIRED)
  # The ROS-free core: world files, generator, drive, GPS, lidar geometry, physics.
  catkin_run_tests_target("pytest" "${PROJECT_NAME}_unit" "pytest-${PROJECT_NAME}.xml"
    COMMAND "${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/test/unit --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-${PROJECT_NAME}.xml")
  add_rostest(test/rostest/sim_contract.test)
  add_rostest(test/rostest/sim_services.test)
endif()
