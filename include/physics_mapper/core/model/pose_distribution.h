/**
 * @file pose_distribution.h
 * @brief Weighted mean and covariance of a set of pose hypotheses (Sec. III-A: the robot's
 * belief H_i = {(h_k, p_k)} summarised by its first two moments).
 */
#pragma once

#include <Eigen/Core>
#include <vector>

#include "physics_mapper/core/geometry/pose.h"
#include "physics_mapper/core/model/hypothesis.h"

namespace physics_mapper
{
namespace core
{
/** @brief Mean pose and covariances of weighted hypotheses. */
struct PoseDistribution
{
  /** Weighted mean position; orientation: the weighted quaternion average (the unit
   *  quaternion maximising sum w_k (q . q_k)^2, sign-free, i.e. the eigenvector of the largest
   *  eigenvalue of sum w_k q_k q_k^T). */
  Pose mean;
  /** Weighted covariance of the positions (m^2). */
  Eigen::Matrix3d position_covariance = Eigen::Matrix3d::Zero();
  /** Weighted covariance of the rotation vectors from the mean orientation, in the mean's
   *  frame (rad^2). */
  Eigen::Matrix3d rotation_covariance = Eigen::Matrix3d::Zero();

  /**
   * @brief Moments of `hypotheses` with weights `weights` (same length, >= 0, not all 0).
   * @return false (and `out` untouched) when the lengths differ or every weight is 0
   */
  static bool of(const std::vector<Hypothesis>& hypotheses, const std::vector<double>& weights, PoseDistribution* out);
};

/** @brief Rotation vector (axis * angle, angle in [0, pi]) of the rotation from `from` to `to`
 *  expressed in `from`'s frame: log(from^-1 * to). */
Eigen::Vector3d rotationVector(const Eigen::Quaterniond& from, const Eigen::Quaterniond& to);

}  // namespace core
}  // namespace physics_mapper
