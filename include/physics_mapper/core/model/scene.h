/**
 * @file scene.h
 * @brief A scene: static world plus N dynamic objects with M_i >= 1 hypotheses each (Sec. III-A).
 */
#pragma once

#include <string>
#include <vector>

#include "physics_mapper/core/model/hypothesis.h"
#include "physics_mapper/core/model/object_model.h"
#include "physics_mapper/core/model/pose_estimate.h"
#include "physics_mapper/core/model/static_world.h"

namespace physics_mapper
{
namespace core
{
/** @brief A dynamic object O_i with its hypothesis set H_i, in the world frame. */
struct SceneObject
{
  std::string id;  ///< unique instance name
  ObjectModel model;
  std::vector<Hypothesis> hypotheses;  ///< in the order given (not necessarily sorted)
  /** At most one: the estimator's own mean and covariance (e.g. over all of a particle
   *  filter's particles, not only the hypotheses sent). When present, the refinement's target
   *  instead of the hypotheses' weighted moments (RefineParameters::use_estimate). */
  std::vector<PoseEstimate> estimate;
};

/** @brief Everything the search needs. Poses are in the world frame, gravity along -z. */
struct Scene
{
  StaticWorld static_world;
  std::vector<SceneObject> objects;

  /** @brief Number of configurations M_1 * ... * M_N (saturates at the largest double). */
  double configurationCount() const;
};

}  // namespace core
}  // namespace physics_mapper
