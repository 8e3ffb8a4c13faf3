/**
 * @file hypothesis.h
 * @brief A pose hypothesis with its posterior probability (Sec. III-A, (h_k, p_k)).
 */
#pragma once

#include "physics_mapper/core/geometry/pose.h"

namespace physics_mapper
{
namespace core
{
/** @brief One belief about an object's pose. The probability is used as given (particle
 *  weights need not sum to one); see SearchParameters::normalise_probabilities. */
struct Hypothesis
{
  Pose pose;
  double probability = 1.0;

  Hypothesis() = default;
  Hypothesis(const Pose& p, double prob) : pose(p), probability(prob) {}
};

}  // namespace core
}  // namespace physics_mapper
