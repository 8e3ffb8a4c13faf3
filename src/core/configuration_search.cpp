#include "physics_mapper/core/configuration_search.h"

#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <queue>
#include <set>
#include <sstream>

#include "physics_mapper/core/collision_cache.h"
#include "physics_mapper/core/hypothesis_order.h"
#include "physics_mapper/core/input_check.h"
#include "physics_mapper/core/input_error.h"
#include "physics_mapper/core/physics_validator.h"

namespace physics_mapper
{
namespace core
{
namespace
{
using Clock = std::chrono::steady_clock;

/** A queued configuration. Priority: p(C) descending, ties by ranks ascending, so that a parent
 *  always comes before its children even when probabilities are equal. */
struct Node
{
  double log_probability;
  std::vector<int> ranks;
};

struct LowerPriority
{
  bool operator()(const Node& a, const Node& b) const
  {
    if (a.log_probability != b.log_probability)
      return a.log_probability < b.log_probability;
    return a.ranks > b.ranks;
  }
};

std::string metres(double v)
{
  std::ostringstream out;
  out << std::fixed << std::setprecision(4) << v << " m";
  return out.str();
}

/** Outcome of the volume-separation test of one configuration, whichever strategy ran it. */
struct SeparationVerdict
{
  bool separated = true;
  PairDepth first;  ///< first colliding pair in canonical order
};

/** Tests volume separation pair by pair through the cache (`fast`): a child shares all but
 *  N - 1 of its pairs with its parent, so almost every verdict is a lookup. */
SeparationVerdict separationCached(PhysicsValidator& validator, CollisionCache& cache, const std::vector<int>& c,
                                   double threshold, SearchResult& result)
{
  SeparationVerdict v;
  const int n = static_cast<int>(c.size());
  for (int i = 0; i < n; ++i)
  {
    const CollisionCache::Entry* s = cache.findStatic(i, c[i]);
    if (s)
      ++result.cache_hits;
    else
    {
      std::string owner;
      const double depth = validator.staticDepth(i, c[i], &owner);
      cache.storeStatic(i, c[i], depth, owner);
      s = cache.findStatic(i, c[i]);
      ++result.collision_tests;
    }
    if (s->depth > threshold)
    {
      v.separated = false;
      v.first.first = i;
      v.first.second = -1;
      v.first.static_id = s->static_id;
      v.first.depth = s->depth;
      return v;
    }
    for (int j = i + 1; j < n; ++j)
    {
      const CollisionCache::Entry* p = cache.findPair(i, c[i], j, c[j]);
      double depth;
      if (p)
      {
        ++result.cache_hits;
        depth = p->depth;
      }
      else
      {
        depth = validator.pairDepth(i, c[i], j, c[j]);
        cache.storePair(i, c[i], j, c[j], depth);
        ++result.collision_tests;
      }
      if (depth > threshold)
      {
        v.separated = false;
        v.first.first = i;
        v.first.second = j;
        v.first.depth = depth;
        return v;
      }
    }
  }
  return v;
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
  const auto elapsed = [&start] { return std::chrono::duration<double>(Clock::now() - start).count(); };

  SearchResult result;
  PhysicsValidator validator(scene_, physics_);
  const HypothesisOrder order(validator.scene(), search_.normalise_probabilities);
  const int n = order.objectCount();
  const bool fast = search_.strategy == Strategy::kFast;
  const double log_threshold = search_.probability_threshold > 0.0 ? std::log(search_.probability_threshold)
                                                                   : -std::numeric_limits<double>::infinity();
  CollisionCache cache;

  // Algorithm 1: V, the max-priority queue, starts with the root C_1 = (h_11, ..., h_N1). Every
  // configuration ever queued is remembered, so none is queued or tested twice (the role of E).
  std::priority_queue<Node, std::vector<Node>, LowerPriority> queue;
  std::set<std::vector<int>> seen;
  const std::vector<int> root(n, 0);
  queue.push(Node{order.logProbability(root), root});
  seen.insert(root);

  double best_jitter = std::numeric_limits<double>::infinity();
  bool have_fallback = false;
  std::vector<int> fallback_ranks = root;
  StabilityReport fallback_stability;
  StabilityReport best_stability;
  std::vector<int> best_ranks;

  while (!queue.empty())
  {
    // Anytime: stop when the budget is spent, but always test at least the root.
    if (result.configurations_tested > 0)
    {
      if (search_.max_configurations > 0 && result.configurations_tested >= search_.max_configurations)
      {
        result.node_limit_reached = true;
        break;
      }
      if (elapsed() > search_.time_budget_sec)
      {
        result.timed_out = true;
        break;
      }
    }
    const Node node = queue.top();
    queue.pop();

    TraceEntry entry;
    entry.ranks = node.ranks;
    entry.log_probability = node.log_probability;
    entry.probability = std::exp(node.log_probability);

    // Branch (Algorithm 1, "if p(v) >= T then Add(V, Children(v))"): one child per object,
    // that object's hypothesis replaced by its next. Below T the node is tested, not expanded.
    if (node.log_probability >= log_threshold)
    {
      entry.expanded = true;
      for (int i = 0; i < n; ++i)
      {
        if (node.ranks[i] + 1 >= order.hypothesisCount(i))
          continue;
        std::vector<int> child = node.ranks;
        ++child[i];
        if (seen.insert(child).second)
          queue.push(Node{order.logProbability(child), child});
      }
    }

    // Test: volume separation first, then stability (Sec. III-C, "a two step process").
    const std::vector<int> configuration = order.indices(node.ranks);
    SeparationVerdict separation;
    if (fast)
    {
      separation = separationCached(validator, cache, configuration, physics_.penetration_threshold_m, result);
    }
    else
    {
      const CollisionReport report = validator.checkVolumeSeparation(configuration, false);
      result.collision_tests += static_cast<std::size_t>(report.pair_tests);
      separation.separated = report.separated;
      if (!report.separated)
        separation.first = report.colliding.front();
    }
    ++result.configurations_tested;

    if (!separation.separated)
    {
      const PairDepth& p = separation.first;
      entry.outcome = Outcome::kCollision;
      entry.detail = "collision " + validator.scene().objects[p.first].id + "/" +
                     (p.second >= 0 ? validator.scene().objects[p.second].id : p.static_id) + " depth " +
                     metres(p.depth);
      ++result.rejected_collision;
      result.trace.push_back(entry);
      continue;
    }

    const StabilityReport stability = validator.checkStability(configuration);
    entry.simulated = true;
    ++result.configurations_simulated;
    entry.jitter = stability.total_jitter;
    if (!stability.stable)
    {
      entry.outcome = Outcome::kUnstable;
      const int w = stability.worst_object;
      entry.detail = stability.diverged ? std::string("unstable: simulation diverged")
                                        : "unstable: " + validator.scene().objects[w].id + " moved " +
                                              metres(stability.jitter[w]);
      ++result.rejected_unstable;
      if (!have_fallback)
      {
        have_fallback = true;
        fallback_ranks = node.ranks;
        fallback_stability = stability;
      }
      result.trace.push_back(entry);
      continue;
    }

    entry.outcome = Outcome::kValid;
    entry.detail = "valid, jitter " + metres(stability.total_jitter);
    result.trace.push_back(entry);
    // Bound (Algorithm 1, "if Jitter(S) > Jitter(v) then S = v"): ties keep the earlier, more
    // probable configuration.
    if (stability.total_jitter < best_jitter)
    {
      best_jitter = stability.total_jitter;
      best_ranks = node.ranks;
      best_stability = stability;
    }
    if (search_.selection == Selection::kMaxProbability)
      break;  // the first valid configuration taken from the queue is the most probable valid one
  }

  while (!queue.empty())
  {
    result.unexplored_probability += std::exp(queue.top().log_probability);
    queue.pop();
  }

  // The selection, or when nothing was valid the fallback: the most probable collision-free
  // configuration tested (its settled poses say where the objects would really be, as for the
  // report's sphere), else the root.
  result.valid = !best_ranks.empty();
  result.fallback = !result.valid;
  const std::vector<int>& ranks = result.valid ? best_ranks : fallback_ranks;
  if (have_fallback && !result.valid)
  {
    // The stability test stopped after settle_time_sec, possibly mid-motion: report where the
    // objects really come to rest (Sec. IV-C, the sphere ends at the groove's minimum).
    fallback_stability = validator.settleToRest(order.indices(fallback_ranks));
  }
  const StabilityReport* stability = result.valid ? &best_stability : (have_fallback ? &fallback_stability : nullptr);
  result.selected_ranks = ranks;
  result.selected = order.indices(ranks);
  result.probability = std::exp(order.logProbability(ranks));
  for (int i = 0; i < n; ++i)
    result.poses.push_back(validator.scene().objects[i].hypotheses[result.selected[i]].pose);
  if (stability)
  {
    result.jitter = stability->total_jitter;
    result.object_jitter = stability->jitter;
    result.settled_poses = stability->settled_poses;
  }
  else
  {
    result.object_jitter.assign(n, 0.0);
    result.settled_poses = result.poses;
  }
  result.elapsed_sec = elapsed();
  return result;
}

}  // namespace core
}  // namespace physics_mapper
