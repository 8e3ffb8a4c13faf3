/**
 * @file physics_parameters.h
 * @brief Thresholds and simulation settings of the two tests of Sec. III-B.
 */
#pragma once

#include <string>

#include "physics_mapper/core/common/parameter_list.h"

namespace physics_mapper
{
namespace core
{
/** @brief Settings of PhysicsValidator. Defaults are discussed in docs/design.md. */
struct PhysicsParameters
{
  /** ODE's contact surface layer (m): contacts may sink this deep without being corrected, so
   *  resting objects do not chatter; thresholds must exceed it. */
  static constexpr double kContactSurfaceLayer = 0.001;

  /** Volume separation (Sec. III-B.1): a pair overlapping deeper than this collides (m). */
  double penetration_threshold_m = 0.005;
  /** Stability (Sec. III-B.2): an object whose jitter J_i exceeds this is unstable (m). */
  double jitter_threshold = 0.02;
  /** Simulated time the configuration is advanced under gravity (s). */
  double settle_time_sec = 0.5;
  /** Fixed integration step (s). */
  double time_step_sec = 0.002;
  /** Longest simulated time spent finding where the objects of a rejected configuration come
   *  to rest, reported as its settled poses (s); see PhysicsValidator::settleToRest. */
  double rest_time_sec = 3.0;
  /** Gravity magnitude along -z of the world frame (m/s^2). */
  double gravity = 9.81;
  /** Early verdicts (docs/performance.md), used by the `fast` strategy: reject as soon as an
   *  object's jitter exceeds jitter_threshold (exact: the verdict looks at the whole settle),
   *  and accept once, after at least min_rest_time_sec, every object moved at most
   *  rest_tolerance_m over the last rest_window_sec and at most 85% of the threshold in all. */
  double min_rest_time_sec = 0.06;
  double rest_window_sec = 0.02;
  double rest_tolerance_m = 1e-4;
  /** Seed of ODE's random generator, set before every settle (determinism). */
  unsigned long seed = 0;

  /** @brief How far (m) an object can move before it is unstable, plus ODE's
   *  contact surface layer: objects whose boxes stay farther apart than twice this cannot
   *  touch during a settle that ends in "stable". */
  double interactionMargin() const;

  /** @brief Empty when valid, else a message naming the parameter, its value and the allowed
   *  range (fields()). */
  std::string validate() const;

  /** @brief Every parameter above, with its range (defaults: the initialisers above). */
  static const ParameterList<PhysicsParameters>& fields();
};

}  // namespace core
}  // namespace physics_mapper
