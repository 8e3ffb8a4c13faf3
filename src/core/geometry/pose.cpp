#include "physics_mapper/core/geometry/pose.h"

#include <algorithm>
#include <cmath>

namespace physics_mapper
{
namespace core
{
Pose Pose::fromXyzRpy(double x, double y, double z, double roll, double pitch, double yaw)
{
  const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  return Pose(Eigen::Vector3d(x, y, z), q.normalized());
}

Pose Pose::operator*(const Pose& other) const
{
  return Pose(position + orientation * other.position, (orientation * other.orientation).normalized());
}

Pose Pose::inverse() const
{
  const Eigen::Quaterniond inv = orientation.conjugate();
  return Pose(-(inv * position), inv);
}

Eigen::Vector3d Pose::transformPoint(const Eigen::Vector3d& point) const
{
  return position + orientation * point;
}

Eigen::Isometry3d Pose::isometry() const
{
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = orientation.toRotationMatrix();
  t.translation() = position;
  return t;
}

double angularDistance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b)
{
  // |<a, b>| = cos(theta / 2); the absolute value makes q and -q the same rotation.
  const double dot = std::min(1.0, std::abs(a.normalized().dot(b.normalized())));
  return 2.0 * std::acos(dot);
}

double yawOffset(const Eigen::Quaterniond& from, const Eigen::Quaterniond& to)
{
  const Eigen::Quaterniond r = to * from.conjugate();
  if (std::hypot(r.w(), r.z()) < 1e-9)
    return 0.0;
  double angle = 2.0 * std::atan2(r.z(), r.w());
  if (angle > M_PI)
    angle -= 2.0 * M_PI;
  if (angle < -M_PI)
    angle += 2.0 * M_PI;
  return angle;
}

}  // namespace core
}  // namespace physics_mapper
