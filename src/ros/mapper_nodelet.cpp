#include "physics_mapper/ros/mapper_nodelet.h"

#include <exception>
#include <pluginlib/class_list_macros.hpp>

#include "physics_mapper/core/physics/ode_log.h"

namespace physics_mapper
{
void MapperNodelet::onInit()
{
  core::OdeLog::setSink([](int code, const std::string& message)
                        { ROS_WARN_STREAM_THROTTLE(10.0, "ODE message " << code << ": " << message); });
  try
  {
    node_.reset(new MapperNode(getNodeHandle(), getPrivateNodeHandle()));
  }
  catch (const ParameterError& error)
  {
    NODELET_FATAL_STREAM("physics_mapper: " << error.what());
  }
  catch (const std::exception& error)
  {
    NODELET_FATAL_STREAM("physics_mapper: cannot start: " << error.what());
  }
}

}  // namespace physics_mapper

PLUGINLIB_EXPORT_CLASS(physics_mapper::MapperNodelet, nodelet::Nodelet)
