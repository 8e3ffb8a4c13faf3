#include "physics_mapper/core/search/internal/decomposed_search.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <utility>

#include "physics_mapper/core/search/internal/cluster_workers.h"

namespace physics_mapper
{
namespace core
{
namespace
{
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

DecomposedSearch::DecomposedSearch(const Scene& scene, const PhysicsParameters& physics, const SearchParameters& search,
                                   const SearchHooks& hooks, std::vector<std::vector<int>> clusters,
                                   const ClusterSearch::Limits& whole, const Deadline& deadline)
    : scene_(scene),
      physics_(physics),
      search_(search),
      hooks_(hooks),
      scorer_(hooks.configuration_scorer),
      clusters_(std::move(clusters)),
      whole_(whole),
      deadline_(deadline),
      order_(scene, search.normalise_probabilities),
      n_(order_.objectCount()),
      precomputed_(clusters_.size()),
      tests_left_(whole.max_configurations)
{
}

SearchResult DecomposedSearch::run()
{
  shareThreshold();
  orderBySize();
  subs_.reserve(clusters_.size());
  for (const std::vector<int>& objects : clusters_)
    subs_.push_back(subScene(scene_, objects));
  searchInWorkers();

  result_.clusters = clusters_.size();
  result_.valid = true;
  result_.selected.assign(n_, 0);
  result_.selected_ranks.assign(n_, 0);
  result_.poses.resize(n_);
  result_.settled_poses.resize(n_);
  result_.object_jitter.assign(n_, 0.0);
  for (std::size_t s = 0; s < sequence_.size(); ++s)
  {
    const SearchResult part = searchCluster(s);
    mergeTrace(sequence_[s], part);
    mergeSelection(sequence_[s], part);
  }
  result_.fallback = !result_.valid;
  result_.probability = probability_.value();
  if (scorer_)  // the whole selection, all clusters together
  {
    std::vector<std::string> ids;
    for (const SceneObject& o : scene_.objects)
      ids.push_back(o.id);
    result_.depth_fit = scorer_(ids, result_.selected);
  }
  return std::move(result_);
}

void DecomposedSearch::shareThreshold()
{
  // T is shared so that a cluster's configuration is expanded iff the global configuration made
  // of it and every other cluster's most probable hypotheses would be.
  std::vector<ScaledProbability> root(clusters_.size(), ScaledProbability::of(1.0));
  others_.assign(clusters_.size(), ScaledProbability::of(1.0));
  for (std::size_t k = 0; k < clusters_.size(); ++k)
    for (int i : clusters_[k])
      root[k] = root[k] * ScaledProbability::of(order_.probability(i, 0));
  for (std::size_t k = 0; k < clusters_.size(); ++k)
    for (std::size_t l = 0; l < clusters_.size(); ++l)
      if (l != k)
        others_[k] = others_[k] * root[l];
}

void DecomposedSearch::orderBySize()
{
  // Small clusters first: whatever budget they leave flows to the larger ones.
  sequence_.resize(clusters_.size());
  std::iota(sequence_.begin(), sequence_.end(), 0);
  size_.assign(clusters_.size(), 0.0);
  for (std::size_t k = 0; k < clusters_.size(); ++k)
    for (int i : clusters_[k])
      size_[k] += std::log(static_cast<double>(order_.hypothesisCount(i)));
  std::stable_sort(sequence_.begin(), sequence_.end(),
                   [this](std::size_t a, std::size_t b) { return size_[a] < size_[b]; });
}

void DecomposedSearch::searchInWorkers()
{
  // Both cores (SearchParameters::threads): the clusters are first searched by worker
  // processes with the whole node limit and an even share of the memory bound. A worker's
  // result is then taken only where it is the one this process would compute (reusable());
  // otherwise the cluster is searched here again. The selection, trace and counts are thus
  // bit-identical to one process.
  double work = 0.0;
  for (std::size_t k = 0; k < clusters_.size(); ++k)
    work += std::exp(std::min(size_[k], 40.0));
  // A configuration scorer (the depth term) runs in this process only: its renderer's state and
  // the scores it adds to the trace are not carried by the workers' result codec.
  const int workers = scorer_ ? 1 : search_.workerCount();
  if (workers <= 1 || work < kParallelMinConfigurations)
    return;
  std::vector<ClusterWorkers::Job> jobs;
  for (std::size_t k : sequence_)
  {
    ClusterWorkers::Job job;
    job.scene = &subs_[k];
    job.limits.threshold = whole_.threshold / others_[k];
    job.limits.max_configurations = whole_.max_configurations;
    job.limits.max_memory_bytes = whole_.max_memory_bytes / static_cast<std::size_t>(workers);
    job.weight = std::exp(std::min(size_[k], 40.0));
    jobs.push_back(job);
  }
  std::vector<std::unique_ptr<SearchResult>> done =
      ClusterWorkers::run(jobs, workers, physics_, search_, hooks_, deadline_);
  for (std::size_t s = 0; s < sequence_.size(); ++s)
    precomputed_[sequence_[s]] = std::move(done[s]);
}

ClusterSearch::Limits DecomposedSearch::limitsFor(std::size_t s) const
{
  const std::size_t k = sequence_[s];
  const std::size_t remaining = sequence_.size() - s;
  const std::size_t memory_bound = whole_.max_memory_bytes;
  ClusterSearch::Limits limits;
  limits.threshold = whole_.threshold / others_[k];
  limits.time_budget_sec = deadline_.remainingSec() / static_cast<double>(remaining);
  // Memory is shared like time: what is left of the bound, divided by the clusters left.
  if (memory_bound > 0)
    limits.max_memory_bytes =
        std::max<std::size_t>(1, (memory_bound > kept_bytes_ ? memory_bound - kept_bytes_ : 0) / remaining);
  // The node limit is hard: the tests left are shared out (rounded up, so small clusters come
  // first) and a cluster left with none is not tested at all.
  limits.max_configurations = whole_.max_configurations > 0 ? (tests_left_ + remaining - 1) / remaining : 0;
  return limits;
}

bool DecomposedSearch::reusable(const SearchResult* pre, const ClusterSearch::Limits& limits) const
{
  // The cluster finished below the node limit this process gives it and well within its memory
  // share: a search that ends before its limits does not depend on them.
  return pre && !pre->memory_limit_reached && !pre->cancelled &&
         (limits.max_configurations == 0 ? !pre->node_limit_reached
                                         : pre->configurations_tested < limits.max_configurations) &&
         (whole_.max_memory_bytes == 0 || 2 * pre->peak_memory_bytes <= limits.max_memory_bytes);
}

SearchResult DecomposedSearch::searchCluster(std::size_t s)
{
  const std::size_t k = sequence_[s];
  const ClusterSearch::Limits limits = limitsFor(s);
  SearchResult part;
  if (whole_.max_configurations > 0 && limits.max_configurations == 0)
    part = untested(subs_[k], search_.normalise_probabilities);
  else if (reusable(precomputed_[k].get(), limits))
    part = std::move(*precomputed_[k]);
  else
    part = ClusterSearch(subs_[k], physics_, search_, hooks_).run(limits);
  precomputed_[k].reset();
  return part;
}

void DecomposedSearch::mergeTrace(std::size_t k, const SearchResult& part)
{
  const std::vector<int>& objects = clusters_[k];
  for (TraceEntry entry : part.trace)
  {
    std::vector<int> ranks(n_, -1);
    for (std::size_t m = 0; m < objects.size(); ++m)
      ranks[objects[m]] = entry.ranks[m];
    entry.ranks = ranks;
    entry.cluster = static_cast<int>(k);
    kept_bytes_ += sizeof(TraceEntry) + entry.ranks.capacity() * sizeof(int) + entry.detail.capacity() + 32;
    result_.trace.push_back(std::move(entry));
  }
  result_.peak_memory_bytes = std::max(result_.peak_memory_bytes, kept_bytes_ + part.peak_memory_bytes);
}

void DecomposedSearch::mergeSelection(std::size_t k, const SearchResult& part)
{
  const std::vector<int>& objects = clusters_[k];
  result_.memory_limit_reached = result_.memory_limit_reached || part.memory_limit_reached;
  result_.cancelled = result_.cancelled || part.cancelled;
  if (!part.unchecked.empty())
    result_.unchecked +=
        (result_.unchecked.empty() ? "" : "; ") + ("cluster " + std::to_string(k) + ": ") + part.unchecked;
  for (std::size_t m = 0; m < objects.size(); ++m)
  {
    const int i = objects[m];
    result_.selected[i] = part.selected[m];
    result_.selected_ranks[i] = part.selected_ranks[m];
    result_.poses[i] = part.poses[m];
    result_.settled_poses[i] = part.settled_poses[m];
    result_.object_jitter[i] = part.object_jitter[m];
  }
  result_.valid = result_.valid && part.valid;
  probability_ = probability_ * ScaledProbability::of(part.probability);
  result_.jitter += part.jitter;
  result_.configurations_tested += part.configurations_tested;
  result_.configurations_simulated += part.configurations_simulated;
  result_.rejected_collision += part.rejected_collision;
  result_.rejected_unstable += part.rejected_unstable;
  result_.rejected_mismatch += part.rejected_mismatch;
  result_.collision_tests += part.collision_tests;
  result_.cache_hits += part.cache_hits;
  result_.component_simulations += part.component_simulations;
  result_.stability_cache_hits += part.stability_cache_hits;
  result_.free_fall_verdicts += part.free_fall_verdicts;
  result_.rejected_bounded += part.rejected_bounded;
  result_.simulated_steps += part.simulated_steps;
  result_.timed_out = result_.timed_out || part.timed_out;
  result_.node_limit_reached = result_.node_limit_reached || part.node_limit_reached;
  // Unexplored mass in the global sense: each cluster's leftover times the other clusters'
  // most probable parts, the same sharing as for T.
  result_.unexplored_probability += part.unexplored_probability * others_[k].value();
  tests_left_ = tests_left_ > part.configurations_tested ? tests_left_ - part.configurations_tested : 0;
}

}  // namespace core
}  // namespace physics_mapper
