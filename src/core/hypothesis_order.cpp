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
  log_probability_.resize(n);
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
      log_probability_[i].push_back(p > 0.0 ? std::log(p) : -std::numeric_limits<double>::infinity());
    }
  }
}

double HypothesisOrder::logProbability(const std::vector<int>& ranks) const
{
  // Eq. (3) in log space: the product of 50 probabilities of 1e-7 would underflow. The terms
  // are added in sorted order, so configurations made of the same probabilities get exactly the
  // same value whichever objects they belong to, and ties are then broken by ranks alone.
  std::vector<double> terms(ranks.size());
  for (std::size_t i = 0; i < ranks.size(); ++i)
    terms[i] = log_probability_[i][ranks[i]];
  std::sort(terms.begin(), terms.end());
  double sum = 0.0;
  for (double t : terms)
    sum += t;
  return sum;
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
