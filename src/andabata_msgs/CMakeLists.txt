cmake_minimum_required(VERSION 3.10)
project(andabata_msgs)

find_package(catkin REQUIRED COMPONENTS
  actionlib_msgs
  geometry_msgs
  message_generation
  std_msgs
)

# The PointCloud2 <-> numpy converter every Python package imports (src/andabata_msgs).
catkin_python_setup()

add_message_files(FILES
  MotionDirection.msg
  NavigationGoal.msg
  ObjectClass.msg
  PointLabel.msg
  PolarTraversabilityMap.msg
  ScanLabels.msg
  Waypoint.msg
)
add_service_files(FILES SetPose.srv)
add_action_files(FILES FollowWaypoints.action)

generate_messages(DEPENDENCIES actionlib_msgs geometry_msgs std_msgs)

catkin_package(CATKIN_DEPENDS actionlib_msgs geometry_msgs message_runtime std_msgs)

if(CATKIN_ENABLE_TESTING)
  # Generated Python classes import and carry the constants the stack relies on; the converter.
  catkin_run_tests_target("pytest" "${PROJECT_NAME}_unit" "pytest-${PROJECT_NAME}.xml"
    COMMAND "${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/test/unit --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-${PROJECT_NAME}.xml"
    DEPENDENCIES ${PROJECT_NAME}_generate_messages)
endif()
