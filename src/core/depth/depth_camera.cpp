#include "physics_mapper/core/depth/depth_camera.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "physics_mapper/core/model/input_check.h"

namespace physics_mapper
{
namespace core
{
DepthCamera DepthCamera::pinhole(double fx, double fy, double cx, double cy, int width, int height, const Pose& pose)
{
  DepthCamera c;
  c.fx = fx;
  c.fy = fy;
  c.cx = cx;
  c.cy = cy;
  c.width = width;
  c.height = height;
  c.pose = pose;
  return c;
}

namespace
{
/** @brief The largest |offset| / focal of the pixel centres 0 .. size - 1 about `centre`. */
double maxSlope(double centre, double focal, int size)
{
  return std::max(std::abs(centre), std::abs(size - 1 - centre)) / focal;
}
}  // namespace

DepthCamera DepthCamera::lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, int width, int height,
                                double horizontal_fov_rad)
{
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-9)  // looking straight up or down: any horizontal x will do
    x = Eigen::Vector3d::UnitX();
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = z;
  const double f = 0.5 * width / std::tan(0.5 * horizontal_fov_rad);
  return pinhole(f, f, 0.5 * (width - 1), 0.5 * (height - 1), width, height, Pose(eye, Eigen::Quaterniond(r)));
}

std::string DepthCamera::validate() const
{
  std::ostringstream out;
  const auto focal = [&out](const char* name, double f)
  {
    if (!std::isfinite(f) || f <= 0.0)
      out << name << " is " << f << ", must be a finite focal length > 0 (pixels)";
  };
  focal("fx", fx);
  if (!out.str().empty())
    return out.str();
  focal("fy", fy);
  if (!out.str().empty())
    return out.str();
  if (!std::isfinite(cx))
    out << "cx is " << cx << ", must be finite";
  else if (!std::isfinite(cy))
    out << "cy is " << cy << ", must be finite";
  else if (width < 1 || width > kMaxSize)
    out << "width is " << width << ", must be in [1, " << kMaxSize << "]";
  else if (height < 1 || height > kMaxSize)
    out << "height is " << height << ", must be in [1, " << kMaxSize << "]";
  else if (maxSlope(cx, fx, width) > kMaxRaySlope)
    out << (std::abs(cx) > width ? "cx" : "fx") << " gives a ray slope of " << maxSlope(cx, fx, width) << " across the "
        << width << "-pixel width (fx " << fx << ", cx " << cx << "), at most " << kMaxRaySlope
        << ": not a camera's intrinsics";
  else if (maxSlope(cy, fy, height) > kMaxRaySlope)
    out << (std::abs(cy) > height ? "cy" : "fy") << " gives a ray slope of " << maxSlope(cy, fy, height)
        << " across the " << height << "-pixel height (fy " << fy << ", cy " << cy << "), at most " << kMaxRaySlope
        << ": not a camera's intrinsics";
  else if (!pose.position.allFinite() || pose.position.cwiseAbs().maxCoeff() > InputCheck::kMaxCoordinate)
    out << "pose.position is (" << pose.position.x() << ", " << pose.position.y() << ", " << pose.position.z()
        << "), must be finite and within " << InputCheck::kMaxCoordinate << " m";
  else if (!pose.orientation.coeffs().allFinite() || pose.orientation.norm() < 1e-6)
    out << "pose.orientation is not a rotation (zero or not finite)";
  return out.str();
}

}  // namespace core
}  // namespace physics_mapper
