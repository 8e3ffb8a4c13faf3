#include "physics_mapper/core/model/pose_estimate.h"

namespace physics_mapper
{
namespace core
{
PoseDistribution PoseEstimate::distribution() const
{
  PoseDistribution d;
  d.mean = mean;
  d.mean.orientation.normalize();
  const Eigen::Matrix3d r = d.mean.orientation.toRotationMatrix();
  d.position_covariance = covariance.topLeftCorner<3, 3>();
  d.rotation_covariance = r.transpose() * covariance.bottomRightCorner<3, 3>() * r;
  return d;
}

}  // namespace core
}  // namespace physics_mapper
