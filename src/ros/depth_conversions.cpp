#include "physics_mapper/ros/depth_conversions.h"

#include <sensor_msgs/image_encodings.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>

#include "physics_mapper/core/common/input_error.h"
#include "physics_mapper/ros/conversions.h"

namespace physics_mapper
{
namespace
{
bool hostIsBigEndian()
{
  const std::uint16_t probe = 1;
  unsigned char first;
  std::memcpy(&first, &probe, 1);
  return first == 0;
}

/** "fx is 0, must be ..." from DepthCamera::validate() -> field "K[0] (fx)". */
core::InputError cameraError(const std::string& problem)
{
  const std::string field = problem.substr(0, problem.find(' '));
  const std::string rest = problem.substr(problem.find(' ') + 1);
  const char* k = field == "fx"   ? "K[0] (fx)"
                  : field == "fy" ? "K[4] (fy)"
                  : field == "cx" ? "K[2] (cx)"
                  : field == "cy" ? "K[5] (cy)"
                                  : nullptr;
  return core::InputError("camera_info", -1, k ? k : field, rest);
}
}  // namespace

core::DepthCamera cameraFromMsg(const sensor_msgs::CameraInfo& info, const core::Pose& optical_in_world)
{
  if (info.binning_x > 1 || info.binning_y > 1)
    throw core::InputError("camera_info", -1, "binning_x/binning_y",
                           "is " + std::to_string(info.binning_x) + "/" + std::to_string(info.binning_y) +
                               ": binned images are not supported (use 0 or 1)");
  const sensor_msgs::RegionOfInterest& roi = info.roi;
  const bool full_roi = (roi.width == 0 && roi.height == 0) || (roi.x_offset == 0 && roi.y_offset == 0 &&
                                                                roi.width == info.width && roi.height == info.height);
  if (!full_roi)
    throw core::InputError("camera_info", -1, "roi", "is not the full image: a region of interest is not supported");
  if (info.width > static_cast<std::uint32_t>(core::DepthCamera::kMaxSize) ||
      info.height > static_cast<std::uint32_t>(core::DepthCamera::kMaxSize))
    throw core::InputError("camera_info", -1, info.width > info.height ? "width" : "height",
                           "is larger than " + std::to_string(core::DepthCamera::kMaxSize));
  const core::DepthCamera camera =
      core::DepthCamera::pinhole(info.K[0], info.K[4], info.K[2], info.K[5], static_cast<int>(info.width),
                                 static_cast<int>(info.height), optical_in_world);
  const std::string problem = camera.validate();
  if (!problem.empty())
    throw cameraError(problem);
  return camera;
}

core::DepthImage depthFromMsg(const sensor_msgs::Image& image)
{
  namespace enc = sensor_msgs::image_encodings;
  const bool metres = image.encoding == enc::TYPE_32FC1;
  const bool millimetres = image.encoding == enc::TYPE_16UC1 || image.encoding == enc::MONO16;
  if (!metres && !millimetres)
    throw core::InputError("depth", -1, "encoding",
                           "is '" + printable(image.encoding) + "', must be 32FC1 (m) or 16UC1 (mm) as in REP 118");
  if (image.width == 0 || image.height == 0)
    throw core::InputError("depth", -1, image.width == 0 ? "width" : "height", "is 0");
  if (image.width > static_cast<std::uint32_t>(core::DepthCamera::kMaxSize) ||
      image.height > static_cast<std::uint32_t>(core::DepthCamera::kMaxSize))
    throw core::InputError("depth", -1, image.width > image.height ? "width" : "height",
                           "is larger than " + std::to_string(core::DepthCamera::kMaxSize));
  const std::size_t bytes = metres ? 4 : 2;
  if (image.step < image.width * bytes)
    throw core::InputError("depth", -1, "step",
                           "is " + std::to_string(image.step) + ", less than width * " + std::to_string(bytes) + " = " +
                               std::to_string(image.width * bytes));
  const std::size_t needed = static_cast<std::size_t>(image.step) * image.height;
  if (image.data.size() < needed)
    throw core::InputError(
        "depth", -1, "data",
        "has " + std::to_string(image.data.size()) + " bytes, step * height is " + std::to_string(needed));
  const bool swap = (image.is_bigendian != 0) != hostIsBigEndian();
  core::DepthImage out;
  out.width = static_cast<int>(image.width);
  out.height = static_cast<int>(image.height);
  out.depth.resize(static_cast<std::size_t>(out.width) * out.height);
  for (int v = 0; v < out.height; ++v)
  {
    const std::uint8_t* row = image.data.data() + static_cast<std::size_t>(v) * image.step;
    for (int u = 0; u < out.width; ++u)
    {
      std::uint8_t b[4];
      std::memcpy(b, row + u * bytes, bytes);
      if (swap)
        for (std::size_t k = 0; k < bytes / 2; ++k)
          std::swap(b[k], b[bytes - 1 - k]);
      float d;
      if (metres)
        std::memcpy(&d, b, 4);
      else
      {
        std::uint16_t mm;
        std::memcpy(&mm, b, 2);
        d = mm == 0 ? 0.0F : 0.001F * static_cast<float>(mm);
      }
      out.depth[static_cast<std::size_t>(v) * out.width + u] = core::DepthImage::isValid(d) ? d : 0.0F;
    }
  }
  return out;
}

void checkDepthFrame(const std::string& frame_id)
{
  const auto refuse = [&frame_id](const std::string& why)
  { throw core::InputError("depth", -1, "header.frame_id", "is '" + printable(frame_id) + "': " + why); };
  if (frame_id.empty())
    throw core::InputError("depth", -1, "header.frame_id", "is empty: the camera's optical frame is needed");
  if (frame_id[0] == '/')
    refuse("tf2 frame ids must not start with '/'");
  if (printable(frame_id) != frame_id)
    refuse("contains a control character");
}

void depthInputFromMsgs(const sensor_msgs::Image& image, const sensor_msgs::CameraInfo& info,
                        const core::Pose& optical_in_world, core::DepthCamera* camera, core::DepthImage* depth)
{
  *camera = cameraFromMsg(info, optical_in_world);
  *depth = depthFromMsg(image);
  const std::string problem = depth->validate(*camera);
  if (!problem.empty())
  {
    const std::size_t space = problem.find(' ');
    const std::string field = problem.substr(0, space);
    throw core::InputError("depth", -1, field == "depth" ? "data" : field, problem.substr(space + 1));
  }
}

sensor_msgs::Image toMsg(const core::DepthImage& image, const std_msgs::Header& header)
{
  sensor_msgs::Image msg;
  msg.header = header;
  msg.width = static_cast<std::uint32_t>(image.width);
  msg.height = static_cast<std::uint32_t>(image.height);
  msg.encoding = sensor_msgs::image_encodings::TYPE_32FC1;
  msg.is_bigendian = hostIsBigEndian() ? 1 : 0;
  msg.step = msg.width * 4;
  msg.data.resize(static_cast<std::size_t>(msg.step) * msg.height);
  for (std::size_t k = 0; k < image.depth.size() && 4 * k < msg.data.size(); ++k)
  {
    const float d = core::DepthImage::isValid(image.depth[k]) ? image.depth[k] : std::numeric_limits<float>::infinity();
    std::memcpy(msg.data.data() + 4 * k, &d, 4);
  }
  return msg;
}

}  // namespace physics_mapper
