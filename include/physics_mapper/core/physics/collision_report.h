/**
 * @file collision_report.h
 * @brief Outcome of the volume-separation test (Sec. III-B.1).
 */
#pragma once

#include <string>
#include <vector>

namespace physics_mapper
{
namespace core
{
/** @brief Overlap depth of one pair. `second` is -1 for the static world (ground or a static
 *  object, named by `static_id`). */
struct PairDepth
{
  int first = -1;
  int second = -1;
  std::string static_id;
  double depth = 0.0;  ///< deepest contact depth (m); 0 when apart
};

/** @brief Result of testing one configuration for volume separation. */
struct CollisionReport
{
  bool separated = true;
  /** Pairs deeper than the threshold, in canonical order: for object i ascending, first i
   *  against the static world, then i against every j > i. Depending on the strategy the list
   *  may stop at the first one. */
  std::vector<PairDepth> colliding;
  double max_depth = 0.0;  ///< deepest overlap among the pairs tested (m)
  int pair_tests = 0;      ///< pairs actually handed to ODE's collision detection
};

}  // namespace core
}  // namespace physics_mapper
