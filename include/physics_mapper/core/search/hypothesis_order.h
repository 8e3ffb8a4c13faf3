/**
 * @file hypothesis_order.h
 * @brief Ranks of each object's hypotheses by decreasing probability (Algorithm 1, first line).
 */
#pragma once

#include <vector>

#include "physics_mapper/core/model/scene.h"
#include "physics_mapper/core/search/scaled_probability.h"

namespace physics_mapper
{
namespace core
{
/**
 * @brief Sorts each H_i by decreasing probability (ties keep the given order) and computes
 * configuration probabilities as ScaledProbability products, which neither underflow nor break
 * exact ties.
 */
class HypothesisOrder
{
 public:
  /** @param normalise divide each object's probabilities by their sum first */
  HypothesisOrder(const Scene& scene, bool normalise);

  int objectCount() const
  {
    return static_cast<int>(index_.size());
  }
  int hypothesisCount(int object) const
  {
    return static_cast<int>(index_[object].size());
  }
  /** @brief Index as given of the hypothesis of rank `rank` of `object`. */
  int index(int object, int rank) const
  {
    return index_[object][rank];
  }
  /** @brief Probability (after optional normalisation) of rank `rank` of `object`. */
  double probability(int object, int rank) const
  {
    return probability_[object][rank];
  }
  /** @brief p(C) = product of p(h) (Eq. 3); factors in ascending order, so that the result
   *  does not depend on which object carries which factor. */
  ScaledProbability configurationProbability(const std::vector<int>& ranks) const;
  /** @brief log p(C). */
  double logProbability(const std::vector<int>& ranks) const
  {
    return configurationProbability(ranks).log();
  }
  /** @brief Hypothesis indices as given of a configuration in ranks. */
  std::vector<int> indices(const std::vector<int>& ranks) const;
  /** @brief The same into `out`, reusing its storage (the search's loop). */
  void indices(const std::vector<int>& ranks, std::vector<int>* out) const;

 private:
  std::vector<std::vector<int>> index_;
  std::vector<std::vector<double>> probability_;
  std::vector<std::vector<ScaledProbability>> scaled_;  ///< ScaledProbability::of(probability_)
};

}  // namespace core
}  // namespace physics_mapper
