/**
 * @file refine_parameters.h
 * @brief Settings of the pose refinement that follows the search (PoseRefiner).
 */
#pragma once

#include <cstddef>
#include <string>

#include "physics_mapper/core/common/parameter_list.h"

namespace physics_mapper
{
namespace core
{
/** @brief Which weights define each object's target distribution. */
enum class RefineTarget
{
  kPrior,     ///< the hypotheses' own probabilities (the perception's belief)
  kPosterior  ///< the physics posterior where defined, else the prior
};

/** @brief Settings of PoseRefiner; defaults and their measurements in docs/design.md. */
struct RefineParameters
{
  /** Refine the selection (or the fallback) after the search. */
  bool enabled = true;
  RefineTarget target = RefineTarget::kPrior;
  /** With the prior target: an object's estimate (SceneObject::estimate), when sent, is its
   *  target instead of its hypotheses' weighted moments. */
  bool use_estimate = true;
  /** At most this many pull-and-settle iterations. */
  std::size_t max_iterations = 40;
  /** Wall time (s) of the refinement's iterations; its verdicts may take as long again. It never
   *  starts past the search's time_budget_sec, and half the time left of the budget bounds it
   *  too, so refinement ends within the budget. */
  double time_limit_sec = 0.5;
  /** Fraction of the remaining offset to the target taken per iteration, in (0, 1]. */
  double step_fraction = 0.5;
  /** Largest horizontal move of one object per iteration (m). */
  double max_step_m = 0.01;
  /** Simulated time under gravity and contact after each pull (s). */
  double settle_time_sec = 0.04;
  /** Added to the hypotheses' position variance (m, as a standard deviation): keeps the
   *  Mahalanobis metric finite for a single hypothesis or collinear ones. */
  double position_regularisation_m = 0.005;
  /** Added to the rotation variance (rad, as a standard deviation). */
  double rotation_regularisation_rad = 0.02;
  /** Stop when no object's pull, or no object's movement in an iteration, exceeds this (m). */
  double convergence_m = 2e-4;

  /** @brief Empty when valid, else a message naming the parameter, its value and the allowed
   *  range (fields()). */
  std::string validate() const;

  /** @brief Every parameter above under its public name, `refine` for `enabled` and
   *  `refine_<member>` for the others, with its range (defaults: the initialisers above). */
  static const ParameterList<RefineParameters>& fields();

  /** @brief Time (s) the search leaves of `time_budget_sec` for the refinement when enabled:
   *  its whole bound (twice time_limit_sec), at most a quarter of the budget; 0 when off. A
   *  search that used its whole budget left none (the 20-cube pyramids then had no
   *  refinement at all). */
  double reservedSec(double time_budget_sec) const;
};

std::string toString(RefineTarget target);
/** @brief Parses "prior" / "posterior"; false if unknown. */
bool parseRefineTarget(const std::string& text, RefineTarget* target);

}  // namespace core
}  // namespace physics_mapper
