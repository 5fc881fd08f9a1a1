cmake_minimum_required(VERSION 3.10)
project(andabata_bringup)

find_package(catkin REQUIRED COMPONENTS andabata_description)
catkin_python_setup()
catkin_package()

andabata_install_python(PROGRAMS
  nodes/fault_injector_node.py
  nodes/frame_aliases_node.py
  scripts/play_when_ready
  scripts/run_mission
  scripts/urdf_for_drivers
  scripts/world_datum
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY config launch missions rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# andabata_evaluate takes the natural worlds' goal rule from the mission bench (its one place).
install(FILES bench/bench_missions.py DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/bench)

if(CATKIN_ENABLE_TESTING)
  andabata_devel_python(
    test/rostest/roundtrip_test.py
    test/rostest/mission_outcome_test.py
    test/rostest/fault_mission_test.py
    test/rostest/fault_injector_test.py
    test/rostest/fault_clock_jump_test.py
    test/rostest/fault_report_test.py
    test/rostest/fault_busy_machine_test.py
    test/rostest/fault_internal_fuzz_test.py
    test/rostest/puddle_mission_test.py
    test/rostest/playback_test.py
    test/rostest/robot_playback_test.py
    test/rostest/run_mission_robustness_test.py
    test/rostest/diagnostics_test.py
    test/rostest/missing_params_test.py)
  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(test/rostest)
  roslaunch_add_file_check(launch IGNORE_UNSET_ARGS)
  add_rostest(test/rostest/master_roundtrip.test)
  # ROS-free core: mission outcome, metrics, figures and the report on synthetic data.
  catkin_run_tests_target("pytest" "${PROJECT_NAME}_unit" "pytest-${PROJECT_NAME}.xml"
    COMMAND "${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/test/unit --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-${PROJECT_NAME}.xml")
  # Whole missions through run_mission (each on its own master, synchronous sim, sim time).
  add_rostest(test/rostest/run_mission_robustness.test)
  add_rostest(test/rostest/playback.test)
  add_rostest(test/rostest/robot_playback.test)
  add_rostest(test/rostest/fault_injector.test)
  add_rostest(test/rostest/diagnostics.test)
  add_rostest(test/rostest/missing_params.test)
  # Closed-loop outcomes (goal behind a rock, ditch crossing, closed fence), ~1-2 min each.
  # -DANDABATA_MISSION_TESTS=OFF (make MISSION_TESTS=OFF test) leaves them out.
  option(ANDABATA_MISSION_TESTS "register the closed-loop mission rostests" ON)
  if(ANDABATA_MISSION_TESTS)
    add_rostest(test/rostest/short_mission.test)
    add_rostest(test/rostest/ditch_mission.test)
    add_rostest(test/rostest/unreachable_mission.test)
    add_rostest(test/rostest/overhang_mission.test)
    add_rostest(test/rostest/bough_mission.test)
    add_rostest(test/rostest/tall_grass_mission.test)
    add_rostest(test/rostest/puddle_mission.test)
    add_rostest(test/rostest/walker_mission.test)
    # Faults (issue 15): missions with a fault schedule through fault_injector.
    add_rostest(test/rostest/fault_sensor_dropouts.test)
    add_rostest(test/rostest/fault_gps_lies.test)
    add_rostest(test/rostest/fault_gps_lost.test)
    add_rostest(test/rostest/fault_compass_jump.test)
    add_rostest(test/rostest/fault_cmd_vel_flood.test)
    add_rostest(test/rostest/fault_node_kills.test)
    add_rostest(test/rostest/fault_sensor_fuzz.test)
    add_rostest(test/rostest/fault_clock_jump.test)
    add_rostest(test/rostest/fault_report.test)
    add_rostest(test/rostest/fault_busy_machine.test)
    add_rostest(test/rostest/fault_internal_fuzz.test)
  endif()
endif()
