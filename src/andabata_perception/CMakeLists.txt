cmake_minimum_required(VERSION 3.10)
project(andabata_perception)

set(CATKIN_DEPS andabata_msgs cv_bridge diagnostic_updater nodelet pcl_conversions pluginlib roscpp
  sensor_msgs tf2 tf2_eigen tf2_ros)
find_package(catkin REQUIRED COMPONENTS ${CATKIN_DEPS} andabata_description)
find_package(Eigen3 REQUIRED)
find_package(OpenMP REQUIRED)
# Clouds, filters, covariance and neighbour search (PCL 1.13 / 1.15); the range image and its
# no-return regions (OpenCV).
find_package(PCL REQUIRED COMPONENTS common filters kdtree octree search)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
catkin_python_setup()
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES andabata_perception_core
  CATKIN_DEPENDS ${CATKIN_DEPS}
  DEPENDS EIGEN3 PCL OpenCV)

include_directories(include ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})
include_directories(SYSTEM ${PCL_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
add_definitions(${PCL_DEFINITIONS})

# ROS-free core: half-turn grouping, per-beam projection (levelling), kNN features.
add_library(andabata_perception_core
  src/core/half_turn_assembly.cpp
  src/core/half_turn_grouper.cpp
  src/core/neighbour_search.cpp
  src/core/no_return_regions.cpp
  src/core/point_features.cpp
  src/core/scan_projection.cpp)
# nanoflann is header-only; used through PCL's KdTreeNanoflann where PCL has it
# (neighbour_search.cpp checks), else through include/.../nanoflann_search.h. A system
# nanoflann.hpp where there is one (the one PCL itself includes), else the vendored 1.4.3
# (thirdparty/nanoflann: no rosdep rule for libnanoflann-dev on Ubuntu 20.04).
find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp PATHS ${PROJECT_SOURCE_DIR}/thirdparty/nanoflann
  NO_CMAKE_PATH NO_CMAKE_ENVIRONMENT_PATH)
target_include_directories(andabata_perception_core SYSTEM PRIVATE ${NANOFLANN_INCLUDE_DIR})
target_link_libraries(andabata_perception_core OpenMP::OpenMP_CXX ${PCL_LIBRARIES} ${OpenCV_LIBRARIES})

# ROS wrappers, shared by the nodelets and the standalone nodes.
add_library(andabata_perception_ros
  src/ros/cloud_conversion.cpp
  src/ros/feature_extractor.cpp
  src/ros/scan_assembler.cpp)
target_link_libraries(andabata_perception_ros andabata_perception_core ${catkin_LIBRARIES})
add_dependencies(andabata_perception_ros ${catkin_EXPORTED_TARGETS})

add_library(andabata_perception_nodelets src/ros/nodelets.cpp)
target_link_libraries(andabata_perception_nodelets andabata_perception_ros ${catkin_LIBRARIES})

add_executable(scan_assembler src/ros/scan_assembler_node.cpp)
target_link_libraries(scan_assembler andabata_perception_ros ${catkin_LIBRARIES})
add_executable(feature_extractor src/ros/feature_extractor_node.cpp)
target_link_libraries(feature_extractor andabata_perception_ros ${catkin_LIBRARIES})

# Benchmark helper called by bench/bench_perception.py (no ROS), from devel/: not installed.
#catkin_lint: ignore uninstalled_target
add_executable(perception_core_bench bench/perception_core_bench.cpp)
target_link_libraries(perception_core_bench andabata_perception_core ${catkin_LIBRARIES})

andabata_install_python(PROGRAMS
  nodes/ground_truth_tf_relay_node.py
  nodes/label_recorder_node.py
  nodes/training_driver_node.py
  nodes/training_recorder_node.py
  nodes/traversability_classifier_node.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(TARGETS andabata_perception_core andabata_perception_ros andabata_perception_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS scan_assembler feature_extractor RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch models data DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  andabata_devel_python(
    test/rostest/assembler_check.py
    test/rostest/label_recorder_check.py
    test/rostest/no_model_check.py
    test/rostest/no_return_check.py
    test/rostest/pipeline_check.py
    test/rostest/synthetic_scanner.py)
  catkin_add_gtest(${PROJECT_NAME}_core_test
    test/gtest/main.cpp
    test/gtest/test_fixture_features.cpp
    test/gtest/test_half_turn_grouper.cpp
    test/gtest/test_neighbour_search.cpp
    test/gtest/test_point_features.cpp
    test/gtest/test_range_image.cpp
    test/gtest/test_scan_projection.cpp)
  target_link_libraries(${PROJECT_NAME}_core_test andabata_perception_core)
  target_include_directories(${PROJECT_NAME}_core_test SYSTEM PRIVATE ${NANOFLANN_INCLUDE_DIR})  # nanoflann_search.h
  # The fixture's x, y, z and scan centre as float32 for test_fixture_features (build tree only).
  set(FIXTURE_XYZ ${CMAKE_CURRENT_BINARY_DIR}/fixture_xyz.f32)
  add_custom_command(OUTPUT ${FIXTURE_XYZ}
    COMMAND ${PYTHON_EXECUTABLE} -c "import sys, numpy as n; d = n.load(sys.argv[1]); d['xyz'].astype('<f4').tofile(sys.argv[2]); d['centre'].astype('<f4').tofile(sys.argv[2] + '.centre')"
      ${PROJECT_SOURCE_DIR}/data/fixture_scan.npz ${FIXTURE_XYZ}
    DEPENDS ${PROJECT_SOURCE_DIR}/data/fixture_scan.npz VERBATIM)
  add_custom_target(${PROJECT_NAME}_fixture_xyz DEPENDS ${FIXTURE_XYZ})
  add_dependencies(${PROJECT_NAME}_core_test ${PROJECT_NAME}_fixture_xyz)
  target_compile_definitions(${PROJECT_NAME}_core_test PRIVATE FIXTURE_XYZ="${FIXTURE_XYZ}")

  # Message conversions of the ROS wrappers (no master needed).
  catkin_add_gtest(${PROJECT_NAME}_ros_test
    test/gtest/main.cpp
    test/gtest/test_cloud_conversion.cpp)
  target_link_libraries(${PROJECT_NAME}_ros_test andabata_perception_ros)

  catkin_run_tests_target("pytest" "${PROJECT_NAME}_unit" "pytest-${PROJECT_NAME}.xml"
    COMMAND "${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/test/unit --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-${PROJECT_NAME}.xml")

  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch/perception.launch)
  add_rostest(test/rostest/scan_assembler.test DEPENDENCIES scan_assembler)
  add_rostest(test/rostest/scan_assembler_no_tf.test DEPENDENCIES scan_assembler)
  add_rostest(test/rostest/scan_assembler_late_tf.test DEPENDENCIES scan_assembler)
  add_rostest(test/rostest/scan_assembler_bad_input.test DEPENDENCIES scan_assembler)
  # The pipeline on the fixture with each search backend of the feature extractor.
  foreach(backend kdtree octree nanoflann)
    add_rostest(test/rostest/pipeline.test ARGS backend:=${backend} DEPENDENCIES andabata_perception_nodelets)
  endforeach()
  add_rostest(test/rostest/pipeline_nodes.test DEPENDENCIES scan_assembler feature_extractor)
  add_rostest(test/rostest/classifier_no_model.test)
  add_rostest(test/rostest/label_recorder.test)
  add_rostest(test/rostest/no_return_puddle.test DEPENDENCIES andabata_perception_nodelets)
endif()
