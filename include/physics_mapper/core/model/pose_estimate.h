/**
 * @file pose_estimate.h
 * @brief An estimator's own distribution of one object's pose (for example a particle filter's
 * weighted mean and covariance over all its particles), as geometry_msgs/PoseWithCovariance
 * carries it.
 */
#pragma once

#include <Eigen/Core>

#include "physics_mapper/core/geometry/pose.h"
#include "physics_mapper/core/model/pose_distribution.h"

namespace physics_mapper
{
namespace core
{
/** @brief Mean pose and 6x6 covariance in the world frame (docs/design.md, "Refined poses"). */
struct PoseEstimate
{
  Pose mean;
  /** REP-103 order, as in geometry_msgs/PoseWithCovariance: x, y, z (m), then rotations about
   *  the fixed x, y, z axes of the world (rad). Symmetric positive semi-definite. */
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();

  /** @brief As the refinement's target: the position block, and the rotation block turned into
   *  the mean's frame (R^T S R, PoseDistribution's convention). Position-rotation terms are
   *  dropped: the refinement's objective has none. */
  PoseDistribution distribution() const;
};

}  // namespace core
}  // namespace physics_mapper
