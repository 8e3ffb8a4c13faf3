#include "physics_mapper/core/depth/depth_image.h"

#include <sstream>

namespace physics_mapper
{
namespace core
{
std::size_t DepthImage::validCount() const
{
  std::size_t n = 0;
  for (float d : depth)
    n += isValid(d) ? 1 : 0;
  return n;
}

std::string DepthImage::validate(const DepthCamera& camera) const
{
  std::ostringstream out;
  if (width != camera.width)
    out << "width is " << width << " but the camera's is " << camera.width;
  else if (height != camera.height)
    out << "height is " << height << " but the camera's is " << camera.height;
  else if (depth.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    out << "depth has " << depth.size() << " values, width * height is "
        << static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  else if (validCount() == 0)
    out << "depth has no valid pixel (all zero, negative, NaN or infinite)";
  return out.str();
}

}  // namespace core
}  // namespace physics_mapper
