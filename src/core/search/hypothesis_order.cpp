#include "physics_mapper/core/search/hypothesis_order.h"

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
  scaled_.resize(n);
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
    std::stable_sort(idx.begin(), idx.end(), [&h](int a, int b) { return h[a].probability > h[b].probability; });
    for (int k : idx)
    {
      const double p = h[k].probability * scale;
      probability_[i].push_back(p);
      scaled_[i].push_back(ScaledProbability::of(p));
    }
  }
}

ScaledProbability HypothesisOrder::configurationProbability(const std::vector<int>& ranks) const
{
  // Eq. (3). The factors are multiplied in sorted order, so configurations made of the same
  // probabilities get exactly the same value whichever objects they belong to, and ties are
  // then broken by ranks alone. Equal factors are the same number (a zero's sign aside, and the
  // sign of a product does not depend on the order), so any sort by value gives this product.
  // Each factor's ScaledProbability is made once, in the constructor.
  struct Factor
  {
    double value;
    const ScaledProbability* scaled;
  };
  constexpr std::size_t kSmall = 16;
  Factor small[kSmall];
  std::vector<Factor> large;
  const std::size_t n = ranks.size();
  Factor* f = small;
  if (n > kSmall)
  {
    large.resize(n);
    f = large.data();
  }
  for (std::size_t i = 0; i < n; ++i)
    f[i] = Factor{probability_[i][ranks[i]], &scaled_[i][ranks[i]]};
  if (n > kSmall)
    std::sort(f, f + n, [](const Factor& a, const Factor& b) { return a.value < b.value; });
  else
    for (std::size_t i = 1; i < n; ++i)
      for (std::size_t k = i; k > 0 && f[k].value < f[k - 1].value; --k)
        std::swap(f[k], f[k - 1]);
  ScaledProbability p = ScaledProbability::of(1.0);
  for (std::size_t i = 0; i < n; ++i)
    p = p * *f[i].scaled;
  return p;
}

std::vector<int> HypothesisOrder::indices(const std::vector<int>& ranks) const
{
  std::vector<int> out(ranks.size());
  for (std::size_t i = 0; i < ranks.size(); ++i)
    out[i] = index_[i][ranks[i]];
  return out;
}

void HypothesisOrder::indices(const std::vector<int>& ranks, std::vector<int>* out) const
{
  out->resize(ranks.size());
  for (std::size_t i = 0; i < ranks.size(); ++i)
    (*out)[i] = index_[i][ranks[i]];
}

}  // namespace core
}  // namespace physics_mapper
