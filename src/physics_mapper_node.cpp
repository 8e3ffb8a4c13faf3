#include <ros/ros.h>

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
  return 0;
}
