#include "physics_mapper/core/search/configuration_search.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "physics_mapper/core/common/input_error.h"
#include "physics_mapper/core/common/internal/deadline.h"
#include "physics_mapper/core/model/input_check.h"
#include "physics_mapper/core/search/hypothesis_order.h"
#include "physics_mapper/core/search/internal/cluster_search.h"
#include "physics_mapper/core/search/internal/cluster_workers.h"
#include "physics_mapper/core/search/internal/interaction_graph.h"
#include "physics_mapper/core/search/internal/post_search.h"

namespace physics_mapper
{
namespace core
{
namespace
{
using Clock = std::chrono::steady_clock;
/** Below this many configurations in all (the sum over clusters of M^N) the clusters are
 *  searched in this process: starting workers would cost more than it saves. */
constexpr double kParallelMinConfigurations = 512.0;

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
                                         const SearchParameters& search, const SearchHooks& hooks)
    : scene_(InputCheck::sanitise(scene)), physics_(physics), search_(search), hooks_(hooks)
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
  // The budget is hard (docs/design.md, "Time budget"): every phase below asks this deadline.
  // The refinement that follows gets its share of the budget (RefineParameters::reservedSec).
  const Deadline deadline(start, search_.time_budget_sec - search_.refine.reservedSec(search_.time_budget_sec),
                          hooks_.should_stop);
  const std::size_t memory_bound =
      static_cast<std::size_t>(std::min(search_.max_search_memory_mb, 1e7) * 1024.0 * 1024.0);
  const ScaledProbability threshold = ScaledProbability::of(search_.probability_threshold);
  std::vector<std::vector<int>> clusters;
  bool graph_cut = false;
  if (search_.strategy == Strategy::kFast && search_.decompose)
    clusters = InteractionGraph::clusters(scene_, physics_.interactionMargin(), &deadline, &graph_cut);
  const std::string graph_note =
      graph_cut ? "the interaction graph was cut by the time budget: objects whose hypotheses' extents meet were "
                  "grouped without the exact test"
                : "";
  const auto addNote = [](SearchResult& r, const std::string& what)
  {
    if (!what.empty())
      r.unchecked = r.unchecked.empty() ? what : what + "; " + r.unchecked;
  };
  if (clusters.size() <= 1)
  {
    ClusterSearch::Limits limits;
    limits.threshold = threshold;
    limits.time_budget_sec = deadline.remainingSec();
    limits.max_configurations = search_.max_configurations;
    limits.max_memory_bytes = memory_bound;
    SearchResult result = ClusterSearch(scene_, physics_, search_, hooks_).run(limits);
    result.cancelled = result.cancelled || deadline.cancelled();
    addNote(result, graph_note);
    complete(start, &result);
    release();
    return result;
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
  std::stable_sort(sequence.begin(), sequence.end(),
                   [&size](std::size_t a, std::size_t b) { return size[a] < size[b]; });

  std::vector<Scene> subs;
  subs.reserve(clusters.size());
  for (const std::vector<int>& objects : clusters)
    subs.push_back(subScene(scene_, objects));

  // Both cores (SearchParameters::threads): the clusters are first searched by worker
  // processes with the whole node limit and an even share of the memory bound. A worker's
  // result is then taken below only where it is the one this loop would compute: the cluster
  // finished below the node limit this loop gives it and well within its memory share (a search
  // that ends before its limits does not depend on them). Otherwise the cluster is searched
  // here again. The selection, trace and counts are thus bit-identical to one process.
  std::vector<std::unique_ptr<SearchResult>> precomputed(clusters.size());
  double work = 0.0;
  for (std::size_t k = 0; k < clusters.size(); ++k)
    work += std::exp(std::min(size[k], 40.0));
  // A configuration scorer (the depth term) runs in this process only: its renderer's state and
  // the scores it adds to the trace are not carried by the workers' result codec.
  const int workers = hooks_.configuration_scorer ? 1 : search_.workerCount();
  if (workers > 1 && work >= kParallelMinConfigurations)
  {
    std::vector<ClusterWorkers::Job> jobs;
    for (std::size_t k : sequence)
    {
      ClusterWorkers::Job job;
      job.scene = &subs[k];
      job.limits.threshold = threshold / others[k];
      job.limits.max_configurations = search_.max_configurations;
      job.limits.max_memory_bytes = memory_bound / static_cast<std::size_t>(workers);
      job.weight = std::exp(std::min(size[k], 40.0));
      jobs.push_back(job);
    }
    std::vector<std::unique_ptr<SearchResult>> done =
        ClusterWorkers::run(jobs, workers, physics_, search_, hooks_, deadline);
    for (std::size_t s = 0; s < sequence.size(); ++s)
      precomputed[sequence[s]] = std::move(done[s]);
  }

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
  std::size_t kept_bytes = 0;  // the traces of the clusters done (their working memory is freed)
  for (std::size_t s = 0; s < sequence.size(); ++s)
  {
    const std::size_t k = sequence[s];
    const std::vector<int>& objects = clusters[k];
    const std::size_t remaining = sequence.size() - s;
    ClusterSearch::Limits limits;
    limits.threshold = threshold / others[k];
    limits.time_budget_sec = deadline.remainingSec() / static_cast<double>(remaining);
    // Memory is shared like time: what is left of the bound, divided by the clusters left.
    if (memory_bound > 0)
      limits.max_memory_bytes =
          std::max<std::size_t>(1, (memory_bound > kept_bytes ? memory_bound - kept_bytes : 0) / remaining);
    // The node limit is hard: the tests left are shared out (rounded up, so small clusters come
    // first) and a cluster left with none is not tested at all.
    limits.max_configurations = search_.max_configurations > 0 ? (tests_left + remaining - 1) / remaining : 0;

    const Scene& sub = subs[k];
    SearchResult part;
    const SearchResult* pre = precomputed[k].get();
    const bool reuse = pre && !pre->memory_limit_reached && !pre->cancelled &&
                       (limits.max_configurations == 0 ? !pre->node_limit_reached
                                                       : pre->configurations_tested < limits.max_configurations) &&
                       (memory_bound == 0 || 2 * pre->peak_memory_bytes <= limits.max_memory_bytes);
    if (search_.max_configurations > 0 && limits.max_configurations == 0)
      part = untested(sub, search_.normalise_probabilities);
    else if (reuse)
      part = std::move(*precomputed[k]);
    else
      part = ClusterSearch(sub, physics_, search_, hooks_).run(limits);
    precomputed[k].reset();

    for (TraceEntry entry : part.trace)
    {
      std::vector<int> ranks(n, -1);
      for (std::size_t m = 0; m < objects.size(); ++m)
        ranks[objects[m]] = entry.ranks[m];
      entry.ranks = ranks;
      entry.cluster = static_cast<int>(k);
      kept_bytes += sizeof(TraceEntry) + entry.ranks.capacity() * sizeof(int) + entry.detail.capacity() + 32;
      result.trace.push_back(std::move(entry));
    }
    result.peak_memory_bytes = std::max(result.peak_memory_bytes, kept_bytes + part.peak_memory_bytes);
    result.memory_limit_reached = result.memory_limit_reached || part.memory_limit_reached;
    result.cancelled = result.cancelled || part.cancelled;
    if (!part.unchecked.empty())
      result.unchecked +=
          (result.unchecked.empty() ? "" : "; ") + ("cluster " + std::to_string(k) + ": ") + part.unchecked;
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
    result.rejected_mismatch += part.rejected_mismatch;
    result.collision_tests += part.collision_tests;
    result.cache_hits += part.cache_hits;
    result.component_simulations += part.component_simulations;
    result.stability_cache_hits += part.stability_cache_hits;
    result.free_fall_verdicts += part.free_fall_verdicts;
    result.rejected_bounded += part.rejected_bounded;
    result.simulated_steps += part.simulated_steps;
    result.timed_out = result.timed_out || part.timed_out;
    result.node_limit_reached = result.node_limit_reached || part.node_limit_reached;
    // Unexplored mass in the global sense: each cluster's leftover times the other clusters'
    // most probable parts, the same sharing as for T.
    result.unexplored_probability += part.unexplored_probability * others[k].value();
    tests_left = tests_left > part.configurations_tested ? tests_left - part.configurations_tested : 0;
  }
  result.fallback = !result.valid;
  result.probability = probability.value();
  addNote(result, graph_note);
  if (hooks_.configuration_scorer)  // the whole selection, all clusters together
  {
    std::vector<std::string> ids;
    for (const SceneObject& o : scene_.objects)
      ids.push_back(o.id);
    result.depth_fit = hooks_.configuration_scorer(ids, result.selected);
  }
  complete(start, &result);
  release();
  return result;
}

void ConfigurationSearch::complete(std::chrono::steady_clock::time_point start, SearchResult* result) const
{
  // Posterior and refinement (PostSearch) in what the search left of the budget.
  const double spent = std::chrono::duration<double>(Clock::now() - start).count();
  PostSearch::complete(scene_, physics_, search_, search_.time_budget_sec - spent, result);
  result->elapsed_sec = std::chrono::duration<double>(Clock::now() - start).count();
}

void ConfigurationSearch::release()
{
  // The search's queue, set and caches are freed when it returns, but glibc keeps freed small
  // blocks in its heap: hand them back to the system so that a large search does not leave the
  // process holding its peak (docs/design.md, "Memory").
#ifdef __GLIBC__
  malloc_trim(0);
#endif
}

}  // namespace core
}  // namespace physics_mapper
