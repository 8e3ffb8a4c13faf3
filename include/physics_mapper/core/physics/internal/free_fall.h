/**
 * @file free_fall.h
 * @brief A stability verdict without simulation: an object with nothing within reach falls.
 *
 * Internal to the core (used by ClusterSearch's stability memo).
 */
#pragma once

#include <vector>

#include "physics_mapper/core/model/internal/bounding_box.h"
#include "physics_mapper/core/model/scene.h"
#include "physics_mapper/core/physics/physics_parameters.h"

namespace physics_mapper
{
namespace core
{
/**
 * @brief An object at rest whose bounding box, grown by the interaction margin m (jitter
 * threshold + ODE's surface layer), meets neither the ground nor any static part, and which is a
 * contact component of its own (no other object within 2m), is in free fall: with no contact,
 * no torque and no initial velocity it moves straight down, and it cannot touch anything before
 * it has moved more than m > jitter threshold. The settle would therefore reject it, at the
 * first step whose drop exceeds the threshold, provided that step comes within settle_time_sec.
 * The drop after k steps of the semi-implicit integrator is g dt^2 k (k + 1) / 2.
 * Exact in the same sense as the contact components (docs/performance.md); checked against the
 * full settle by the benchmark.
 */
class FreeFall
{
 public:
  FreeFall(const Scene& scene, const PhysicsParameters& physics);

  /**
   * @brief Whether object i at hypothesis a (a contact component of its own) falls.
   * @param box its bounding box at that hypothesis
   * @param drop receives the drop (m) at the first step that exceeds the jitter threshold,
   *   which is the jitter the simulation's early reject reports
   */
  bool falls(const BoundingBox& box, double* drop) const;

 private:
  PhysicsParameters physics_;
  bool ground_ = false;
  double ground_height_ = 0.0;
  std::vector<BoundingBox> statics_;
  double drop_ = 0.0;       ///< drop at the first step beyond the threshold
  bool reachable_ = false;  ///< that step comes within settle_time_sec
};

}  // namespace core
}  // namespace physics_mapper
