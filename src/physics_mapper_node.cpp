#include <ros/ros.h>

#include <exception>

#include "physics_mapper/core/physics/ode_log.h"
#include "physics_mapper/ros/mapper_node.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "physics_mapper");
  // ODE's own warnings (e.g. "LCP internal error") into the node's log instead of raw stderr.
  physics_mapper::core::OdeLog::setSink([](int code, const std::string& message)
                                        { ROS_WARN_STREAM_THROTTLE(10.0, "ODE message " << code << ": " << message); });
  // Outside the try: the last NodeHandle's destruction shuts roscpp (and its logging) down, so
  // handles destroyed before the catch would swallow the ROS_FATAL below.
  ros::NodeHandle nh;
  ros::NodeHandle private_nh("~");
  try
  {
    physics_mapper::MapperNode node(nh, private_nh);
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
