#include <ros/ros.h>

#include <exception>

#include "physics_mapper/ros/mapper_node.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "physics_mapper");
  try
  {
    physics_mapper::MapperNode node{ros::NodeHandle(), ros::NodeHandle("~")};
    ros::spin();
  }
  catch (const physics_mapper::ParameterError& error)
  {
    ROS_FATAL_STREAM("physics_mapper: " << error.what());
    return 1;
  }
  catch (const std::exception& error)
  {
    // E.g. ros::InvalidNameException from a subscription: exit with a message, not SIGABRT.
    ROS_FATAL_STREAM("physics_mapper: cannot start: " << error.what());
    return 1;
  }
  return 0;
}
