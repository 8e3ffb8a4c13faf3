#include "physics_mapper/ros/depth_validation.h"

#include <iomanip>
#include <sstream>

#include "physics_mapper/core/common/input_error.h"
#include "physics_mapper/ros/depth_conversions.h"

namespace physics_mapper
{
std::unique_ptr<core::DepthFit> depthFitFromMsgs(const core::Scene& scene, const sensor_msgs::Image& depth,
                                                 const sensor_msgs::CameraInfo& info, const std::string& world_frame,
                                                 const TransformLookup& lookup,
                                                 const core::DepthFitParameters& parameters)
{
  if (depth.data.empty())
    return nullptr;
  if (depth.header.frame_id.empty())
    throw core::InputError("depth", -1, "header.frame_id", "is empty: the camera's optical frame is needed");
  const core::Pose camera_pose = lookup(world_frame, depth.header.frame_id, depth.header.stamp);
  core::DepthCamera camera;
  core::DepthImage image;
  depthInputFromMsgs(depth, info, camera_pose, &camera, &image);
  return std::unique_ptr<core::DepthFit>(new core::DepthFit(scene, camera, image, parameters));
}

void fillDepthFit(const core::ConfigurationFit& f, ConfigurationResult* msg)
{
  msg->depth_fit = f.fit;
  msg->object_depth_fit = f.object_fit;
  std::ostringstream text;
  text << std::fixed << std::setprecision(3) << "; depth fit " << f.fit << ", " << std::setprecision(0)
       << 100.0 * f.explained << "% of observed object pixels explained";
  msg->message += text.str();
}

}  // namespace physics_mapper
