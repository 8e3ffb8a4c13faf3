cmake_minimum_required(VERSION 3.10)
project(physics_mapper)
# catkin_lint: the developer scripts under tools/ and scripts/evaluate.py, plot_benchmark.py
# write into the source tree and are not installed.
#catkin_lint: ignore uninstalled_script

set(CMAKE_CXX_STANDARD 14)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS
  diagnostic_updater
  dynamic_reconfigure
  geometry_msgs
  message_generation
  roscpp
  shape_msgs
  std_msgs
  tf2
  tf2_eigen
  tf2_ros
  visualization_msgs
)
find_package(Eigen3 REQUIRED)
# ODE: Debian's libode-dev (double precision). Found as a plain library so that catkin can export it.
find_path(ODE_INCLUDE_DIR ode/ode.h)
find_library(ODE_LIBRARY ode)
if(NOT ODE_INCLUDE_DIR OR NOT ODE_LIBRARY)
  message(FATAL_ERROR "ODE not found: install libode-dev")
endif()
set(ODE_INCLUDE_DIRS ${ODE_INCLUDE_DIR})
set(ODE_LIBRARIES ${ODE_LIBRARY})

add_message_files(FILES
  ConfigurationResult.msg
  ObjectHypotheses.msg
  ObjectPosterior.msg
  PoseHypothesis.msg
  SceneHypotheses.msg
  SearchNode.msg
  StaticObject.msg
)
add_service_files(FILES ValidateConfiguration.srv)
generate_messages(DEPENDENCIES geometry_msgs shape_msgs std_msgs)
generate_dynamic_reconfigure_options(cfg/PhysicsMapper.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_ros
  CATKIN_DEPENDS diagnostic_updater dynamic_reconfigure geometry_msgs message_runtime roscpp shape_msgs
                 std_msgs tf2 tf2_eigen tf2_ros visualization_msgs
  DEPENDS EIGEN3 ODE
)

# ---------------------------------------------------------------------------------------------
# Core library: STL, Eigen and ODE only.
#
# On Debian the ROS headers live in /usr/include, which the compiler searches anyway, so leaving
# catkin's include directories off the target is not enough. The core is therefore compiled with
# a private "guard" directory, searched first, that shadows every ROS header with an #error.
# ---------------------------------------------------------------------------------------------
set(CORE_ROS_GUARD_DIR ${CMAKE_CURRENT_BINARY_DIR}/core_ros_guard)
# The guard directory is generated below, at configure time.
#catkin_lint: ignore missing_directory
set(CORE_FORBIDDEN_HEADER_DIRS
  ros roscpp rosconsole rosbag ros_type_introspection xmlrpcpp message_filters actionlib
  std_msgs std_srvs geometry_msgs shape_msgs sensor_msgs visualization_msgs diagnostic_msgs
  tf tf2 tf2_ros tf2_eigen tf2_msgs tf2_geometry_msgs diagnostic_updater dynamic_reconfigure
  rosgraph_msgs roslib pluginlib class_loader)
file(REMOVE_RECURSE ${CORE_ROS_GUARD_DIR})
foreach(header_dir ${CORE_FORBIDDEN_HEADER_DIRS})
  file(GLOB_RECURSE forbidden RELATIVE /usr/include /usr/include/${header_dir}/*.h /usr/include/${header_dir}/*.hpp)
  foreach(header ${forbidden})
    file(WRITE ${CORE_ROS_GUARD_DIR}/${header}
      "#error \"${PROJECT_NAME}_core must not depend on ROS: <${header}> included\"\n")
  endforeach()
endforeach()
file(WRITE ${CORE_ROS_GUARD_DIR}/${PROJECT_NAME}/ConfigurationResult.h
  "#error \"${PROJECT_NAME}_core must not depend on ROS messages\"\n")
# Prove at configure time that the guard works.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/core_ros_guard_check.cpp "#include <ros/ros.h>\nint main() { return 0; }\n")
try_compile(CORE_GUARD_LEAKS ${CMAKE_CURRENT_BINARY_DIR}/core_ros_guard_check
  ${CMAKE_CURRENT_BINARY_DIR}/core_ros_guard_check.cpp
  CMAKE_FLAGS "-DINCLUDE_DIRECTORIES=${CORE_ROS_GUARD_DIR}")
if(CORE_GUARD_LEAKS)
  message(FATAL_ERROR "The ROS-header guard of ${PROJECT_NAME}_core does not work: <ros/ros.h> compiled")
endif()

add_library(${PROJECT_NAME}_core SHARED
  src/core/bounding_box.cpp
  src/core/cluster_search.cpp
  src/core/collision_cache.cpp
  src/core/configuration_search.cpp
  src/core/hypothesis_order.cpp
  src/core/input_check.cpp
  src/core/input_error.cpp
  src/core/interaction_graph.cpp
  src/core/object_model.cpp
  src/core/ode_log.cpp
  src/core/ode_world.cpp
  src/core/physics_parameters.cpp
  src/core/physics_posterior.cpp
  src/core/physics_validator.cpp
  src/core/pose.cpp
  src/core/pose_distribution.cpp
  src/core/pose_refiner.cpp
  src/core/post_search.cpp
  src/core/primitive.cpp
  src/core/refine_parameters.cpp
  src/core/scaled_probability.cpp
  src/core/scene.cpp
  src/core/search_parameters.cpp
  src/core/static_world.cpp
)
target_include_directories(${PROJECT_NAME}_core BEFORE PRIVATE ${CORE_ROS_GUARD_DIR})
target_include_directories(${PROJECT_NAME}_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
#catkin_lint: ignore_once external_interface_path
target_include_directories(${PROJECT_NAME}_core SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIRS} ${ODE_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_core PUBLIC ${ODE_LIBRARIES})

# Example: the report's 3-cube scenes from the command line, with a Fig. 4-style tree.
add_executable(${PROJECT_NAME}_tree src/tools/physics_mapper_tree.cpp)
target_include_directories(${PROJECT_NAME}_tree BEFORE PRIVATE ${CORE_ROS_GUARD_DIR})
target_link_libraries(${PROJECT_NAME}_tree ${PROJECT_NAME}_core)

# Evaluation tools (issue 5): the batch solver of scripts/evaluate.py, one JSON problem per line
# on stdin, one JSON result per line on stdout. Core + header-only nlohmann JSON, no ROS.
find_package(nlohmann_json 3 REQUIRED)
add_executable(${PROJECT_NAME}_solve src/tools/physics_mapper_solve.cpp src/tools/scene_json.cpp)
target_include_directories(${PROJECT_NAME}_solve BEFORE PRIVATE ${CORE_ROS_GUARD_DIR})
target_link_libraries(${PROJECT_NAME}_solve ${PROJECT_NAME}_core nlohmann_json::nlohmann_json)
install(TARGETS ${PROJECT_NAME}_solve RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# Benchmark (issue 6): paper vs fast strategies side by side; core only.
add_executable(${PROJECT_NAME}_benchmark src/benchmark/benchmark_scenes.cpp src/benchmark/physics_mapper_benchmark.cpp)
target_include_directories(${PROJECT_NAME}_benchmark BEFORE PRIVATE ${CORE_ROS_GUARD_DIR})
target_link_libraries(${PROJECT_NAME}_benchmark ${PROJECT_NAME}_core)

# ---------------------------------------------------------------------------------------------
# ROS layer: conversions, parameters, markers and the node. Owns the core, decides nothing.
# ---------------------------------------------------------------------------------------------
add_library(${PROJECT_NAME}_ros SHARED
  src/ros/conversions.cpp
  src/ros/mapper_node.cpp
  src/ros/marker_builder.cpp
  src/ros/parameters.cpp
  src/ros/rate_limiter.cpp
  src/ros/scene_assembler.cpp
  src/ros/scene_converter.cpp
)
target_include_directories(${PROJECT_NAME}_ros PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_include_directories(${PROJECT_NAME}_ros SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_ros PUBLIC ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_ros ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)

add_executable(${PROJECT_NAME}_node src/physics_mapper_node.cpp)
target_include_directories(${PROJECT_NAME}_node SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_node ${PROJECT_NAME}_ros)

install(TARGETS ${PROJECT_NAME}_node ${PROJECT_NAME}_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# Demo scripts (issue 4): simulated perception, console view and their ROS-free package
# physics_mapper_demo, installed beside them (the scripts import it from their own directory).
catkin_install_python(PROGRAMS scripts/demo_console.py scripts/simulated_perception.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY scripts/${PROJECT_NAME}_demo DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
  FILES_MATCHING PATTERN "*.py")
install(PROGRAMS scripts/record_demo_bag.sh DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(TARGETS ${PROJECT_NAME}_benchmark ${PROJECT_NAME}_core ${PROJECT_NAME}_tree
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# ---------------------------------------------------------------------------------------------
# Tests
# ---------------------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  file(GLOB CORE_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test/core/*_test.cpp)
  catkin_add_gtest(${PROJECT_NAME}_core_test ${CORE_TEST_SOURCES})
  if(TARGET ${PROJECT_NAME}_core_test)
    target_include_directories(${PROJECT_NAME}_core_test BEFORE PRIVATE ${CORE_ROS_GUARD_DIR})
    target_compile_definitions(${PROJECT_NAME}_core_test PRIVATE
      PHYSICS_MAPPER_CORE_LIBRARY="$<TARGET_FILE:${PROJECT_NAME}_core>")
    target_link_libraries(${PROJECT_NAME}_core_test ${PROJECT_NAME}_core)
  endif()
  # ROS layer: conversion gtests (no roscore), a parameter-server gtest and node rostests that
  # use only the node's topics, service and tf.
  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)
  file(GLOB ROS_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/*_test.cpp)
  catkin_add_gtest(${PROJECT_NAME}_ros_test ${ROS_TEST_SOURCES})
  if(TARGET ${PROJECT_NAME}_ros_test)
    target_include_directories(${PROJECT_NAME}_ros_test SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
    target_link_libraries(${PROJECT_NAME}_ros_test ${PROJECT_NAME}_ros)
  endif()
  add_rostest_gtest(${PROJECT_NAME}_parameters_rostest test/ros/parameters_loading.test
    test/ros/parameters_loading_rostest.cpp)
  target_include_directories(${PROJECT_NAME}_parameters_rostest SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_parameters_rostest ${PROJECT_NAME}_ros)
  add_rostest(test/ros/bad_inputs.test DEPENDENCIES ${PROJECT_NAME}_node)
  add_rostest(test/ros/report_scenes.test DEPENDENCIES ${PROJECT_NAME}_node)
  add_rostest(test/ros/topics.test DEPENDENCIES ${PROJECT_NAME}_node)
  roslaunch_add_file_check(launch)
  # Demo tests (issue 4)
  # Unit tests of the ROS-free particle filter, noise model and scenes (rosunit writes the XML).
  catkin_run_tests_target(python_unittest demo_perception rosunit-demo_perception.xml
    COMMAND "${PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/test/demo/demo_perception_test.py --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-demo_perception.xml")
  add_rostest(test/demo/simulated_perception.test)
  foreach(scene stack pyramid peg_in_hole sphere_groove table)
    add_rostest(test/demo/demo_scene.test ARGS scene:=${scene} DEPENDENCIES ${PROJECT_NAME}_node)
  endforeach()
  add_rostest(test/demo/replay_bag.test DEPENDENCIES ${PROJECT_NAME}_node)
  # The Quick start: roslaunch demo.launch duration:=8 ends by itself and prints the summaries.
  catkin_run_tests_target(python_unittest demo_quick_start rosunit-demo_quick_start.xml
    COMMAND "${PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/test/demo/quick_start_test.py --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-demo_quick_start.xml"
    DEPENDENCIES ${PROJECT_NAME}_node)
  # Evaluation tests (issue 5)
  # A few seeded runs of the pyramid and the sphere through physics_mapper_solve (rosunit XML).
  catkin_run_tests_target(python_unittest evaluation_regression rosunit-evaluation_regression.xml
    COMMAND "/usr/bin/python3 ${PROJECT_SOURCE_DIR}/test/evaluation/evaluation_regression_test.py --solver $<TARGET_FILE:${PROJECT_NAME}_solve> --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-evaluation_regression.xml"
    DEPENDENCIES ${PROJECT_NAME}_solve)
endif()
