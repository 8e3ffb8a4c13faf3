#include "physics_mapper/core/configuration_search.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include "physics_mapper/core/cluster_search.h"
#include "physics_mapper/core/hypothesis_order.h"
#include "physics_mapper/core/input_check.h"
#include "physics_mapper/core/input_error.h"
#include "physics_mapper/core/interaction_graph.h"
#include "physics_mapper/core/post_search.h"

namespace physics_mapper
{
namespace core
{
namespace
{
using Clock = std::chrono::steady_clock;

Scene subScene(const Scene& scene, const std::vector<int>& objects)
{
  Scene sub;
  sub.static_world = scene.static_world;
  for (int i : objects)
    sub.objects.push_back(scene.objects[i]);
  return sub;
}
/** A cluster the node limit left no test for: its most probable hypotheses, not validated. */
SearchResult untested(const Scene& sub, bool normalise)
{
  const HypothesisOrder order(sub, normalise);
  SearchResult part;
  part.node_limit_reached = true;
  part.selected_ranks.assign(sub.objects.size(), 0);
  part.selected = order.indices(part.selected_ranks);
  part.probability = order.configurationProbability(part.selected_ranks).value();
  for (std::size_t m = 0; m < sub.objects.size(); ++m)
    part.poses.push_back(sub.objects[m].hypotheses[part.selected[m]].pose);
  part.settled_poses = part.poses;
  part.object_jitter.assign(sub.objects.size(), 0.0);
  part.unexplored_probability = part.probability;
  return part;
}
}  // namespace

ConfigurationSearch::ConfigurationSearch(const Scene& scene, const PhysicsParameters& physics,
                                         const SearchParameters& search)
  : scene_(InputCheck::sanitise(scene)), physics_(physics), search_(search)
{
  std::string problem = search_.validate();
  if (!problem.empty())
    throw InputError("", -1, "search parameters", problem);
  problem = physics_.validate();
  if (!problem.empty())
    throw InputError("", -1, "physics parameters", problem);
}

SearchResult ConfigurationSearch::run()
{
  const Clock::time_point start = Clock::now();
  const ScaledProbability threshold = ScaledProbability::of(search_.probability_threshold);
  std::vector<std::vector<int>> clusters;
  if (search_.strategy == Strategy::kFast && search_.decompose)
    clusters = InteractionGraph::clusters(scene_, physics_.interactionMargin());
  if (clusters.size() <= 1)
  {
    ClusterSearch::Limits limits;
    limits.threshold = threshold;
    limits.time_budget_sec = search_.time_budget_sec;
    limits.max_configurations = search_.max_configurations;
    SearchResult single = ClusterSearch(scene_, physics_, search_).run(limits);
    complete(start, &single);
    return single;
  }

  // Exact decomposition (docs/performance.md): objects of different clusters can never touch
  // during a settle that ends "stable", so a configuration is valid iff each cluster's part is,
  // p(C) is the product of the parts' and the jitter their sum. Each cluster is searched alone.
  // T is shared so that a cluster's configuration is expanded iff the global configuration made
  // of it and every other cluster's most probable hypotheses would be: T_k = T divided by the
  // product of the other clusters' root probabilities.
  const HypothesisOrder order(scene_, search_.normalise_probabilities);
  const int n = order.objectCount();
  std::vector<ScaledProbability> root(clusters.size(), ScaledProbability::of(1.0));
  std::vector<ScaledProbability> others(clusters.size(), ScaledProbability::of(1.0));
  for (std::size_t k = 0; k < clusters.size(); ++k)
    for (int i : clusters[k])
      root[k] = root[k] * ScaledProbability::of(order.probability(i, 0));
  for (std::size_t k = 0; k < clusters.size(); ++k)
    for (std::size_t l = 0; l < clusters.size(); ++l)
      if (l != k)
        others[k] = others[k] * root[l];

  // Small clusters first: whatever budget they leave flows to the larger ones.
  std::vector<std::size_t> sequence(clusters.size());
  std::iota(sequence.begin(), sequence.end(), 0);
  std::vector<double> size(clusters.size(), 0.0);
  for (std::size_t k = 0; k < clusters.size(); ++k)
    for (int i : clusters[k])
      size[k] += std::log(static_cast<double>(order.hypothesisCount(i)));
  std::stable_sort(sequence.begin(), sequence.end(), [&size](std::size_t a, std::size_t b) { return size[a] < size[b]; });

  SearchResult result;
  result.clusters = clusters.size();
  result.valid = true;
  result.selected.assign(n, 0);
  result.selected_ranks.assign(n, 0);
  result.poses.resize(n);
  result.settled_poses.resize(n);
  result.object_jitter.assign(n, 0.0);
  ScaledProbability probability = ScaledProbability::of(1.0);
  std::size_t tests_left = search_.max_configurations;
  for (std::size_t s = 0; s < sequence.size(); ++s)
  {
    const std::size_t k = sequence[s];
    const std::vector<int>& objects = clusters[k];
    const std::size_t remaining = sequence.size() - s;
    const double spent = std::chrono::duration<double>(Clock::now() - start).count();
    ClusterSearch::Limits limits;
    limits.threshold = threshold / others[k];
    limits.time_budget_sec = std::max(0.0, search_.time_budget_sec - spent) / static_cast<double>(remaining);
    // The node limit is hard: the tests left are shared out (rounded up, so small clusters come
    // first) and a cluster left with none is not tested at all.
    limits.max_configurations = search_.max_configurations > 0 ? (tests_left + remaining - 1) / remaining : 0;

    const Scene sub = subScene(scene_, objects);
    SearchResult part;
    if (search_.max_configurations > 0 && limits.max_configurations == 0)
      part = untested(sub, search_.normalise_probabilities);
    else
      part = ClusterSearch(sub, physics_, search_).run(limits);

    for (TraceEntry entry : part.trace)
    {
      std::vector<int> ranks(n, -1);
      for (std::size_t m = 0; m < objects.size(); ++m)
        ranks[objects[m]] = entry.ranks[m];
      entry.ranks = ranks;
      entry.cluster = static_cast<int>(k);
      result.trace.push_back(entry);
    }
    for (std::size_t m = 0; m < objects.size(); ++m)
    {
      const int i = objects[m];
      result.selected[i] = part.selected[m];
      result.selected_ranks[i] = part.selected_ranks[m];
      result.poses[i] = part.poses[m];
      result.settled_poses[i] = part.settled_poses[m];
      result.object_jitter[i] = part.object_jitter[m];
    }
    result.valid = result.valid && part.valid;
    probability = probability * ScaledProbability::of(part.probability);
    result.jitter += part.jitter;
    result.configurations_tested += part.configurations_tested;
    result.configurations_simulated += part.configurations_simulated;
    result.rejected_collision += part.rejected_collision;
    result.rejected_unstable += part.rejected_unstable;
    result.collision_tests += part.collision_tests;
    result.cache_hits += part.cache_hits;
    result.component_simulations += part.component_simulations;
    result.stability_cache_hits += part.stability_cache_hits;
    result.timed_out = result.timed_out || part.timed_out;
    result.node_limit_reached = result.node_limit_reached || part.node_limit_reached;
    // Unexplored mass in the global sense: each cluster's leftover times the other clusters'
    // most probable parts, the same sharing as for T.
    result.unexplored_probability += part.unexplored_probability * others[k].value();
    tests_left = tests_left > part.configurations_tested ? tests_left - part.configurations_tested : 0;
  }
  result.fallback = !result.valid;
  result.probability = probability.value();
  complete(start, &result);
  return result;
}

void ConfigurationSearch::complete(std::chrono::steady_clock::time_point start, SearchResult* result) const
{
  // Posterior and refinement (PostSearch) in what the search left of the budget.
  const double spent = std::chrono::duration<double>(Clock::now() - start).count();
  PostSearch::complete(scene_, physics_, search_, search_.time_budget_sec - spent, result);
  result->elapsed_sec = std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace core
}  // namespace physics_mapper
