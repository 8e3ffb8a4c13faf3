/**
 * @file pull_proposal.h
 * @brief The move of PoseRefiner's pull (docs/design.md, "Refined poses", *Pull and settle*):
 * where each free object is pulled towards its target before a short settle.
 */
#pragma once

#include <Eigen/Core>
#include <vector>

#include "physics_mapper/core/geometry/pose.h"
#include "physics_mapper/core/model/pose_distribution.h"
#include "physics_mapper/core/refine/refine_parameters.h"

namespace physics_mapper
{
namespace core
{
/**
 * @brief Each free object moved by `step_fraction` of its offset to its target's mean in x, y and
 * yaw, each capped at `max_step_m` (the yaw as its angle times the bounding radius). The position
 * offset is weighted by the object's inverse covariance relative to the most certain direction of
 * all objects not anchored, between kMinPullWeight and 1: where two objects push each other, each
 * gives way in proportion to its variance (the constrained Mahalanobis minimum).
 */
class PullProposal
{
 public:
  /** Smallest weight of the metric-weighted pull relative to the most certain direction. */
  static constexpr double kMinPullWeight = 0.1;

  /**
   * @param targets one distribution per object
   * @param anchored the objects that are never moved (as many as `targets`)
   * @param radius each object's bounding radius
   * @param parameters step_fraction, max_step_m and position_regularisation_m are used
   */
  PullProposal(const std::vector<PoseDistribution>& targets, const std::vector<bool>& anchored,
               const std::vector<double>& radius, const RefineParameters& parameters);

  /** @brief The pull's proposal from `x` into `proposal`: `x` with each object neither anchored
   *  nor `frozen` moved towards its target. Returns the largest move (m, yaw times radius). */
  double propose(const std::vector<Pose>& x, const std::vector<bool>& frozen, std::vector<Pose>* proposal) const;

  /** @brief Each object's distance to its target in what the pull moves: horizontal position,
   *  plus yaw times the bounding radius (m). */
  std::vector<double> distances(const std::vector<Pose>& poses) const;

 private:
  std::vector<Pose> means_;  ///< the targets' means
  std::vector<bool> anchored_;
  std::vector<double> radius_;
  double step_fraction_;
  double max_step_m_;
  std::vector<Eigen::Matrix2d> weight_;  ///< per object, applied to its horizontal offset
};

}  // namespace core
}  // namespace physics_mapper
