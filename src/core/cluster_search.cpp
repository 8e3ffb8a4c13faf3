#include "physics_mapper/core/cluster_search.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <queue>
#include <set>
#include <sstream>

#include "physics_mapper/core/bounding_box.h"
#include "physics_mapper/core/collision_cache.h"
#include "physics_mapper/core/hypothesis_order.h"
#include "physics_mapper/core/interaction_graph.h"
#include "physics_mapper/core/physics_validator.h"

namespace physics_mapper
{
namespace core
{
namespace
{
using Clock = std::chrono::steady_clock;

/** Valid configurations within this much total jitter (m) of the best early verdict are
 *  re-simulated in full before min_jitter chooses (docs/performance.md). */
constexpr double kRefineMargin = 0.001;
constexpr std::size_t kMaxRefined = 4;

/** A queued configuration. Priority: p(C) descending, ties by ranks ascending, so that a parent
 *  always comes before its children even when probabilities are equal. */
struct Node
{
  ScaledProbability probability;
  std::vector<int> ranks;
};

struct LowerPriority
{
  bool operator()(const Node& a, const Node& b) const
  {
    if (a.probability != b.probability)
      return a.probability < b.probability;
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
 *  N of its pairs with its parent, so almost every verdict is a lookup, and a configuration
 *  with a known colliding pair is rejected without calling ODE. */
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

/**
 * Memoised stability (`fast`): a collision-free configuration is split into contact
 * components (objects whose boxes come within reach of each other) and each component's
 * verdict is remembered by (objects, hypotheses), so an unchanged stack is simulated once.
 */
class StabilityMemo
{
public:
  StabilityMemo(PhysicsValidator& validator, const PhysicsParameters& physics, bool early, bool memoise)
    : validator_(validator), margin_(physics.interactionMargin()), early_(early), memoise_(memoise)
  {
    const Scene& scene = validator.scene();
    boxes_.resize(scene.objects.size());
    for (std::size_t i = 0; i < scene.objects.size(); ++i)
      for (const Hypothesis& h : scene.objects[i].hypotheses)
        boxes_[i].push_back(BoundingBox::of(scene.objects[i].model, h.pose));
  }

  /** @return the combined report; `simulated` says whether any component was simulated. */
  StabilityReport check(const std::vector<int>& configuration, bool* simulated, SearchResult& result)
  {
    const int n = static_cast<int>(configuration.size());
    *simulated = false;
    if (!memoise_)
    {
      *simulated = true;
      ++result.component_simulations;
      return validator_.checkStability(configuration, {}, early_);
    }
    std::vector<BoundingBox> boxes(n);
    for (int i = 0; i < n; ++i)
      boxes[i] = boxes_[i][configuration[i]];
    StabilityReport total;
    total.jitter.assign(n, 0.0);
    total.settled_poses.resize(n);
    for (int i = 0; i < n; ++i)
      total.settled_poses[i] = validator_.scene().objects[i].hypotheses[configuration[i]].pose;
    double worst = -1.0;
    for (const std::vector<int>& component : InteractionGraph::components(boxes, margin_))
    {
      std::vector<int> key;
      for (int i : component)
      {
        key.push_back(i);
        key.push_back(configuration[i]);
      }
      auto it = memo_.find(key);
      if (it == memo_.end())
      {
        *simulated = true;
        ++result.component_simulations;
        it = memo_.emplace(key, validator_.checkStability(configuration, component, early_)).first;
      }
      else
        ++result.stability_cache_hits;
      const StabilityReport& part = it->second;
      for (int i : component)
      {
        total.jitter[i] = part.jitter[i];
        total.settled_poses[i] = part.settled_poses[i];
        total.total_jitter += part.jitter[i];
        if (part.jitter[i] > worst)
        {
          worst = part.jitter[i];
          total.worst_object = i;
        }
      }
      total.diverged = total.diverged || part.diverged;
      total.early_stop = total.early_stop || part.early_stop;
      if (!part.stable)
      {
        total.stable = false;
        break;  // one unstable component makes the configuration unstable
      }
    }
    return total;
  }

private:
  PhysicsValidator& validator_;
  double margin_;
  bool early_;
  bool memoise_;
  std::vector<std::vector<BoundingBox>> boxes_;
  std::map<std::vector<int>, StabilityReport> memo_;
};
}  // namespace

ClusterSearch::ClusterSearch(const Scene& scene, const PhysicsParameters& physics, const SearchParameters& search)
  : scene_(scene), physics_(physics), search_(search)
{
}

SearchResult ClusterSearch::run(const Limits& limits)
{
  const Clock::time_point start = Clock::now();
  const auto elapsed = [&start] { return std::chrono::duration<double>(Clock::now() - start).count(); };

  SearchResult result;
  PhysicsValidator validator(scene_, physics_);
  const HypothesisOrder order(validator.scene(), search_.normalise_probabilities);
  const int n = order.objectCount();
  const bool fast = search_.strategy == Strategy::kFast;
  const bool early = fast && search_.early_verdicts;
  CollisionCache cache;
  StabilityMemo memo(validator, physics_, early, fast && search_.memoise_stability);

  // Algorithm 1: V, the max-priority queue, starts with the root C_1 = (h_11, ..., h_N1). Every
  // configuration ever queued is remembered, so none is queued or tested twice (the role of E).
  std::priority_queue<Node, std::vector<Node>, LowerPriority> queue;
  std::set<std::vector<int>> seen;
  const std::vector<int> root(n, 0);
  queue.push(Node{order.configurationProbability(root), root});
  seen.insert(root);

  struct Candidate
  {
    std::vector<int> ranks;
    StabilityReport stability;
    std::size_t trace_index;
  };
  std::vector<Candidate> valid;  // every valid configuration tested, in order
  // The optional data term (depth fit, docs/design.md "Depth fit") sees the objects by id.
  const ConfigurationScorer& scorer = search_.configuration_scorer;
  std::vector<std::string> ids;
  for (const SceneObject& o : validator.scene().objects)
    ids.push_back(o.id);
  std::vector<double> fits;  // scorer's score per entry of `valid`
  bool have_fallback = false;
  std::vector<int> fallback_ranks = root;

  // Re-simulates an early-accepted configuration for the full settle_time_sec. The full settle
  // has the last word: its jitter and settled poses replace the early ones, and if it disagrees
  // (about 1 in 1000, docs/performance.md) the trace entry is corrected to unstable.
  const auto confirm = [&](Candidate& c) {
    StabilityReport full = validator.checkStability(order.indices(c.ranks));
    ++result.component_simulations;
    TraceEntry& e = result.trace[c.trace_index];
    e.jitter = full.total_jitter;
    if (!full.stable)
    {
      e.outcome = Outcome::kUnstable;
      e.detail = "unstable: " + validator.scene().objects[full.worst_object].id + " moved " +
                 metres(full.peak_jitter[full.worst_object]) + " (full settle)";
      c.stability = full;
      return false;
    }
    e.detail = "valid, jitter " + metres(full.total_jitter);
    c.stability = full;
    return true;
  };

  while (!queue.empty())
  {
    // Anytime: stop when the budget is spent, but always test at least the root.
    if (result.configurations_tested > 0)
    {
      if (limits.max_configurations > 0 && result.configurations_tested >= limits.max_configurations)
      {
        result.node_limit_reached = true;
        break;
      }
      if (elapsed() > limits.time_budget_sec)
      {
        result.timed_out = true;
        break;
      }
    }
    const Node node = queue.top();
    queue.pop();

    TraceEntry entry;
    entry.ranks = node.ranks;
    entry.log_probability = node.probability.log();
    entry.probability = node.probability.value();

    // Branch (Algorithm 1, "if p(v) >= T then Add(V, Children(v))"): one child per object,
    // that object's hypothesis replaced by its next. Below T the node is tested, not expanded.
    if (node.probability >= limits.threshold)
    {
      entry.expanded = true;
      for (int i = 0; i < n; ++i)
      {
        if (node.ranks[i] + 1 >= order.hypothesisCount(i))
          continue;
        std::vector<int> child = node.ranks;
        ++child[i];
        if (seen.insert(child).second)
          queue.push(Node{order.configurationProbability(child), child});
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

    StabilityReport stability;
    if (fast)
      stability = memo.check(configuration, &entry.simulated, result);
    else
    {
      stability = validator.checkStability(configuration);
      entry.simulated = true;
      ++result.component_simulations;
    }
    if (entry.simulated)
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
      result.trace.push_back(entry);
      continue;
    }

    if (scorer)
    {
      entry.depth_fit = scorer(ids, configuration);
      if (entry.depth_fit < search_.min_depth_fit)
      {
        entry.outcome = Outcome::kMismatch;
        std::ostringstream detail;
        detail << "mismatch: depth fit " << std::fixed << std::setprecision(3) << entry.depth_fit
               << " below min_depth_fit " << search_.min_depth_fit;
        entry.detail = detail.str();
        ++result.rejected_mismatch;
        result.trace.push_back(entry);
        continue;
      }
    }
    entry.outcome = Outcome::kValid;
    entry.detail = "valid, jitter " + metres(stability.total_jitter);
    result.trace.push_back(entry);
    valid.push_back(Candidate{node.ranks, stability, result.trace.size() - 1});
    fits.push_back(entry.depth_fit);
    if (search_.selection == Selection::kMaxProbability)
    {
      // The first valid configuration taken from the queue is the most probable valid one; an
      // early acceptance is confirmed by the full settle first, so the choice is the report's.
      if (!early || confirm(valid.back()))
        break;
      valid.pop_back();
      fits.pop_back();
    }
  }

  while (!queue.empty())
  {
    result.unexplored_probability += queue.top().probability.value();
    queue.pop();
  }

  // Bound (Algorithm 1, "if Jitter(S) > Jitter(v) then S = v"): least total jitter; ties keep
  // the earlier, more probable configuration. Early verdicts stop at rest, a little before
  // settle_time_sec, so candidates are confirmed by the full settle in order of their early
  // jitter: the best and every one within kRefineMargin of it (near ties, at most kMaxRefined),
  // then further ones only while none has been confirmed. The choice is then made on the
  // report's own full-settle jitter.
  const Candidate* best = nullptr;
  if (search_.selection == Selection::kBestFit && scorer && !valid.empty())
  {
    // Best depth fit, ties by jitter, then the earlier; an early acceptance must survive the
    // full settle, else the next one is taken.
    std::vector<std::size_t> by_fit(valid.size());
    for (std::size_t k = 0; k < valid.size(); ++k)
      by_fit[k] = k;
    std::stable_sort(by_fit.begin(), by_fit.end(),
                     [&valid, &fits](std::size_t a, std::size_t b)
                     {
                       if (fits[a] != fits[b])
                         return fits[a] > fits[b];
                       return valid[a].stability.total_jitter < valid[b].stability.total_jitter;
                     });
    for (std::size_t k : by_fit)
      if (!early || confirm(valid[k]))
      {
        best = &valid[k];
        break;
      }
  }
  else if (early && search_.selection != Selection::kMaxProbability && !valid.empty())
  {
    std::vector<std::size_t> by_jitter(valid.size());
    for (std::size_t k = 0; k < valid.size(); ++k)
      by_jitter[k] = k;
    std::stable_sort(by_jitter.begin(), by_jitter.end(), [&valid](std::size_t a, std::size_t b) {
      return valid[a].stability.total_jitter < valid[b].stability.total_jitter;
    });
    const double limit = valid[by_jitter.front()].stability.total_jitter + kRefineMargin;
    std::size_t confirmed = 0;
    std::vector<bool> ok(valid.size(), false);
    for (std::size_t k : by_jitter)
    {
      const bool near = valid[k].stability.total_jitter <= limit && confirmed < kMaxRefined;
      if (!near && best)
        break;
      ok[k] = confirm(valid[k]);
      ++confirmed;
      if (ok[k] && (!best || valid[k].stability.total_jitter < best->stability.total_jitter ||
                    (valid[k].stability.total_jitter == best->stability.total_jitter &&
                     valid[k].trace_index < best->trace_index)))
        best = &valid[k];
    }
  }
  else
  {
    for (const Candidate& c : valid)
      if (!best || c.stability.total_jitter < best->stability.total_jitter)
        best = &c;
  }
  // Counts and fallback from the final trace (a confirmation may have turned valid to unstable).
  result.rejected_unstable = 0;
  for (const TraceEntry& e : result.trace)
  {
    if (e.outcome != Outcome::kUnstable)
      continue;
    ++result.rejected_unstable;
    if (!have_fallback)
    {
      have_fallback = true;
      fallback_ranks = e.ranks;
    }
  }
  StabilityReport best_full;
  if (best)
    best_full = best->stability;

  // The selection, or when nothing was valid the fallback: the most probable collision-free
  // configuration tested, whose settled poses say where the objects really come to rest (as for
  // the report's sphere, Sec. IV-C), else the root.
  result.valid = best != nullptr;
  result.fallback = !result.valid;
  const std::vector<int> ranks = best ? best->ranks : fallback_ranks;
  result.selected_ranks = ranks;
  result.selected = order.indices(ranks);
  result.probability = order.configurationProbability(ranks).value();
  for (int i = 0; i < n; ++i)
    result.poses.push_back(validator.scene().objects[i].hypotheses[result.selected[i]].pose);
  StabilityReport chosen;
  if (best)
    chosen = best_full;
  else if (have_fallback)
    chosen = validator.settleToRest(result.selected);
  if (!chosen.settled_poses.empty())
  {
    result.jitter = chosen.total_jitter;
    result.object_jitter = chosen.jitter;
    result.settled_poses = chosen.settled_poses;
  }
  else
  {
    result.object_jitter.assign(n, 0.0);
    result.settled_poses = result.poses;
  }
  if (scorer)
    result.depth_fit = best ? result.trace[best->trace_index].depth_fit : scorer(ids, result.selected);
  result.elapsed_sec = elapsed();
  return result;
}

}  // namespace core
}  // namespace physics_mapper
