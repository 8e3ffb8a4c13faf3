/**
 * @file ros_layer_test.cpp
 * @brief gtest entry point of physics_mapper_ros_test (catkin_add_gtest does not link
 * gtest_main). The tests of the ROS layer's classes need no roscore.
 */
#include <gtest/gtest.h>

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
