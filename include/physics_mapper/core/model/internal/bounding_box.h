/**
 * @file bounding_box.h
 * @brief World-frame axis-aligned bounding boxes of objects at hypotheses, for deciding which
 * objects can interact at all (cluster decomposition and contact components).
 */
#pragma once

#include <limits>

#include "physics_mapper/core/model/object_model.h"

namespace physics_mapper
{
namespace core
{
/** @brief An axis-aligned box [min, max] in the world frame. */
struct BoundingBox
{
  Eigen::Vector3d min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d max = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());

  /** @brief A box containing every primitive of `model` placed at `pose` (boxes exactly,
   *  cylinders and capsules by their bounding sphere). */
  static BoundingBox of(const ObjectModel& model, const Pose& pose);

  /** @brief This box grown by `margin` on every side. */
  BoundingBox inflated(double margin) const;

  /** @brief True if the two boxes intersect or touch. */
  bool overlaps(const BoundingBox& other) const;

  /** @brief Grows this box to contain `other`. */
  void extend(const BoundingBox& other);
};

}  // namespace core
}  // namespace physics_mapper
