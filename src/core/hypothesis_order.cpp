#include "physics_mapper/core/hypothesis_order.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace physics_mapper
{
namespace core
{
HypothesisOrder::HypothesisOrder(const Scene& scene, bool normalise)
{
  const std::size_t n = scene.objects.size();
  index_.resize(n);
  probability_.resize(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    const std::vector<Hypothesis>& h = scene.objects[i].hypotheses;
    double sum = 0.0;
    for (const Hypothesis& x : h)
      sum += x.probability;
    const double scale = (normalise && sum > 0.0) ? 1.0 / sum : 1.0;

    // "Order H_i in decreasing order" (Algorithm 1); a stable sort keeps ties as given.
    std::vector<int>& idx = index_[i];
    idx.resize(h.size());
    std::iota(idx.begin(), idx.end(), 0);
    std::stable_sort(idx.begin(), idx.end(),
                     [&h](int a, int b) { return h[a].probability > h[b].probability; });
    for (int k : idx)
    {
      const double p = h[k].probability * scale;
      probability_[i].push_back(p);
    }
  }
}

ScaledProbability HypothesisOrder::configurationProbability(const std::vector<int>& ranks) const
{
  // Eq. (3). The factors are multiplied in sorted order, so configurations made of the same
  // probabilities get exactly the same value whichever objects they belong to, and ties are
  // then broken by ranks alone.
  std::vector<double> factors(ranks.size());
  for (std::size_t i = 0; i < ranks.size(); ++i)
    factors[i] = probability_[i][ranks[i]];
  std::sort(factors.begin(), factors.end());
  ScaledProbability p = ScaledProbability::of(1.0);
  for (double f : factors)
    p = p * ScaledProbability::of(f);
  return p;
}

std::vector<int> HypothesisOrder::indices(const std::vector<int>& ranks) const
{
  std::vector<int> out(ranks.size());
  for (std::size_t i = 0; i < ranks.size(); ++i)
    out[i] = index_[i][ranks[i]];
  return out;
}

}  // namespace core
}  // namespace physics_mapper
