#include "physics_mapper/core/search/internal/cluster_search.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>

#include "physics_mapper/core/common/internal/deadline.h"
#include "physics_mapper/core/model/internal/bounding_box.h"
#include "physics_mapper/core/physics/internal/free_fall.h"
#include "physics_mapper/core/physics/internal/settle_pool.h"
#include "physics_mapper/core/physics/physics_validator.h"
#include "physics_mapper/core/result/internal/trace_text.h"
#include "physics_mapper/core/search/hypothesis_order.h"
#include "physics_mapper/core/search/internal/collision_cache.h"
#include "physics_mapper/core/search/internal/configuration_queue.h"
#include "physics_mapper/core/search/internal/interaction_graph.h"

namespace physics_mapper
{
namespace core
{
namespace
{
/** Valid configurations within this much total jitter (m) of the best early verdict are
 *  re-simulated in full before min_jitter chooses (docs/performance.md). */
constexpr double kRefineMargin = 0.001;
constexpr std::size_t kMaxRefined = 4;
/** The jitter bound stops a settle only once its sum of peak jitters exceeds the incumbent's by
 *  this much (m): far above the rounding of sums taken in different orders (about 1e-17 m for
 *  the sums here), far below any physical difference, so a configuration stopped at the bound
 *  has a larger total peak jitter than the incumbent, exactly (docs/performance.md). */
constexpr double kBoundMargin = 1e-9;
/** While the search runs, a configuration accepted at rest (its jitter then a lower bound of the
 *  full settle's) bounds the others at that jitter plus this much (m); whatever it is, the end
 *  of the search makes the bound exact. On the 2 cm pyramids of the benchmark 0 took the fewest
 *  steps (2439 per search, against 2466 for 0.1 mm, 2614 for 0.3 mm and 3214 for 1 mm). */
constexpr double kBoundSlack = 0.0;
/** Bounding boxes used to skip pairs that cannot touch are grown by this much (m), so that
 *  they always contain ODE's own boxes despite rounding. */
constexpr double kBoxSlack = 1e-4;
/** Parallel settles (SettlePool): this process's settles timed before the pool may start, the
 *  configurations looked at ahead of the search, the settles in flight per worker, and the
 *  look-ahead's own pair cache (cleared beyond this many entries). */
constexpr std::size_t kPolicySettles = 4;
constexpr std::size_t kLookAhead = 8;
constexpr std::size_t kSettleDepth = 4;
constexpr std::size_t kMaxAheadEntries = 65536;
/** Allocator overhead counted per heap block (bytes). */
constexpr std::size_t kBlockOverhead = 16;

/** Scores a collision-free, stable configuration against the depth image (docs/design.md,
 *  "Depth fit"); below min_depth_fit the entry becomes a MISMATCH. @return whether it did. */
bool scoreAgainstDepth(const ConfigurationScorer& scorer, double min_depth_fit, const std::vector<std::string>& ids,
                       const std::vector<int>& configuration, TraceEntry* entry)
{
  entry->depth_fit = scorer(ids, configuration);
  if (entry->depth_fit >= min_depth_fit)
    return false;
  entry->outcome = Outcome::kMismatch;
  std::ostringstream detail;
  detail << "mismatch: depth fit " << std::fixed << std::setprecision(3) << entry->depth_fit << " below min_depth_fit "
         << min_depth_fit;
  entry->detail = detail.str();
  return true;
}

std::size_t stringBytes(const std::string& s)
{
  return s.capacity() > 15 ? s.capacity() + 1 + kBlockOverhead : 0;
}

std::size_t traceEntryBytes(const TraceEntry& e)
{
  return sizeof(TraceEntry) + e.ranks.capacity() * sizeof(int) + kBlockOverhead + stringBytes(e.detail);
}

/** Outcome of the volume-separation test of one configuration, whichever strategy ran it. */
struct SeparationVerdict
{
  bool separated = true;
  PairDepth first;  ///< first colliding pair in canonical order
};

/**
 * Volume separation through the pair cache (`fast`): a child shares all but N of its pairs with
 * its parent, so almost every verdict is a lookup, and a configuration with a known colliding
 * pair is rejected without calling ODE. Pairs whose bounding boxes at the chosen hypotheses are
 * apart cannot overlap (depth 0) and are skipped; only objects whose hulls over all hypotheses
 * meet (`neighbours`) are looked at, so the cost grows with the pairs that can touch, not N^2.
 */
class Separation
{
 public:
  Separation(PhysicsValidator& validator, CollisionCache& cache) : validator_(validator), cache_(cache)
  {
    const Scene& scene = validator.scene();
    const int n = static_cast<int>(scene.objects.size());
    boxes_.resize(n);
    std::vector<BoundingBox> hulls(n);
    for (int i = 0; i < n; ++i)
      for (const Hypothesis& h : scene.objects[i].hypotheses)
      {
        boxes_[i].push_back(BoundingBox::of(scene.objects[i].model, h.pose).inflated(kBoxSlack));
        hulls[i].extend(boxes_[i].back());
      }
    neighbours_ = InteractionGraph::neighbours(hulls);
    for (const std::vector<int>& list : neighbours_)
      pairs_ += list.size();
  }

  /** @brief Most cache entries one configuration can add: every pair that can touch, and
   *  every object against the static world. */
  std::size_t maxNewEntries() const
  {
    return pairs_ + boxes_.size();
  }
  std::size_t bytes() const
  {
    std::size_t b = 0;
    for (const auto& list : boxes_)
      b += list.capacity() * sizeof(BoundingBox) + kBlockOverhead;
    for (const auto& list : neighbours_)
      b += list.capacity() * sizeof(int) + kBlockOverhead;
    return b;
  }

  /** @brief Depths computed ahead of the search (SettlePool) are looked up here before ODE is
   *  asked; the search's own cache and counters are unchanged by them. */
  void setAhead(CollisionCache* ahead)
  {
    ahead_ = ahead;
  }

  /** @brief Whether `c` is collision-free, without touching the search's cache or counters
   *  (depths it lacks are computed into the look-ahead cache). */
  bool separatedAhead(const std::vector<int>& c, double threshold)
  {
    const int n = static_cast<int>(c.size());
    for (int i = 0; i < n; ++i)
    {
      const CollisionCache::Entry* s = cache_.findStatic(i, c[i]);
      if (!s && !(s = ahead_->findStatic(i, c[i])))
      {
        std::string owner;
        const double depth = validator_.staticDepth(i, c[i], &owner);
        ahead_->storeStatic(i, c[i], depth, owner);
        s = ahead_->findStatic(i, c[i]);
      }
      if (s->depth > threshold)
        return false;
      const BoundingBox& box = boxes_[i][c[i]];
      for (int j : neighbours_[i])
      {
        if (!box.overlaps(boxes_[j][c[j]]))
          continue;
        const CollisionCache::Entry* p = cache_.findPair(i, c[i], j, c[j]);
        if (!p && !(p = ahead_->findPair(i, c[i], j, c[j])))
        {
          ahead_->storePair(i, c[i], j, c[j], validator_.pairDepth(i, c[i], j, c[j]));
          p = ahead_->findPair(i, c[i], j, c[j]);
        }
        if (p->depth > threshold)
          return false;
      }
    }
    return true;
  }

  SeparationVerdict check(const std::vector<int>& c, double threshold, SearchResult& result)
  {
    SeparationVerdict v;
    const int n = static_cast<int>(c.size());
    for (int i = 0; i < n; ++i)
    {
      const CollisionCache::Entry* s = cache_.findStatic(i, c[i]);
      if (s)
        ++result.cache_hits;
      else
      {
        const CollisionCache::Entry* ahead = ahead_ ? ahead_->findStatic(i, c[i]) : nullptr;
        std::string owner = ahead ? ahead->static_id : std::string();
        const double depth = ahead ? ahead->depth : validator_.staticDepth(i, c[i], &owner);
        cache_.storeStatic(i, c[i], depth, owner);
        s = cache_.findStatic(i, c[i]);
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
      const BoundingBox& box = boxes_[i][c[i]];
      for (int j : neighbours_[i])  // j > i ascending: the canonical order
      {
        if (!box.overlaps(boxes_[j][c[j]]))
          continue;
        const CollisionCache::Entry* p = cache_.findPair(i, c[i], j, c[j]);
        double depth;
        if (p)
        {
          ++result.cache_hits;
          depth = p->depth;
        }
        else
        {
          const CollisionCache::Entry* ahead = ahead_ ? ahead_->findPair(i, c[i], j, c[j]) : nullptr;
          depth = ahead ? ahead->depth : validator_.pairDepth(i, c[i], j, c[j]);
          cache_.storePair(i, c[i], j, c[j], depth);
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

 private:
  PhysicsValidator& validator_;
  CollisionCache& cache_;
  CollisionCache* ahead_ = nullptr;
  std::vector<std::vector<BoundingBox>> boxes_;
  std::vector<std::vector<int>> neighbours_;
  std::size_t pairs_ = 0;
};

/**
 * Memoised stability (`fast`): a collision-free configuration is split into contact
 * components (objects whose boxes come within reach of each other) and each component's
 * verdict is remembered by (objects, hypotheses), so an unchanged stack is simulated once.
 * Only the component's own jitters and poses are kept.
 */
class StabilityMemo
{
 public:
  StabilityMemo(PhysicsValidator& validator, const PhysicsParameters& physics, bool early, bool memoise)
      : validator_(validator),
        margin_(physics.interactionMargin()),
        early_(early),
        memoise_(memoise),
        free_fall_(validator.scene(), physics)
  {
    const Scene& scene = validator.scene();
    boxes_.resize(scene.objects.size());
    for (std::size_t i = 0; i < scene.objects.size(); ++i)
      for (const Hypothesis& h : scene.objects[i].hypotheses)
        boxes_[i].push_back(BoundingBox::of(scene.objects[i].model, h.pose));
  }

  std::size_t bytes() const
  {
    return bytes_;
  }
  /** @brief Most bytes one configuration of n objects can add. */
  static std::size_t growthBytes(std::size_t n)
  {
    return n * (2 * sizeof(int) + sizeof(double) + sizeof(Pose)) + n * (kNodeBytes + 4 * kBlockOverhead);
  }

  /** @return the combined report; `simulated` says whether any component was simulated. A cut
   *  settle (limits.stop) is returned at once and not remembered. With a finite
   *  limits.jitter_bound, a configuration whose components' peak jitters already sum to more
   *  than the bound is returned `bounded` (its total_peak_jitter a lower bound) as soon as that
   *  is known; a component stopped at the bound is remembered with that lower bound, which stays
   *  conclusive since the search's bound only decreases. */
  StabilityReport check(const std::vector<int>& configuration, const SettleLimits& limits, bool* simulated,
                        SearchResult& result, bool full_settle = false)
  {
    const int n = static_cast<int>(configuration.size());
    *simulated = false;
    if (!memoise_)
    {
      *simulated = true;
      ++result.component_simulations;
      const StabilityReport report = settle(configuration, {}, limits);
      result.simulated_steps += static_cast<std::size_t>(report.steps);
      return report;
    }
    std::vector<BoundingBox> boxes(n);
    for (int i = 0; i < n; ++i)
      boxes[i] = boxes_[i][configuration[i]];
    StabilityReport total;
    total.jitter.assign(n, 0.0);
    total.peak_jitter.assign(n, 0.0);
    total.settled_poses.resize(n);
    for (int i = 0; i < n; ++i)
      total.settled_poses[i] = validator_.scene().objects[i].hypotheses[configuration[i]].pose;
    double worst = -1.0;
    const std::vector<std::vector<int>> components = InteractionGraph::components(boxes, margin_);
    double known = 0.0;  // sum of the peak jitters of the components done so far
    for (std::size_t k = 0; k < components.size(); ++k)
    {
      const std::vector<int>& component = components[k];
      std::vector<int> key;
      key.reserve(2 * component.size());
      for (int i : component)
      {
        key.push_back(i);
        key.push_back(configuration[i]);
      }
      auto it = memo_.find(key);
      if (it != memo_.end() && full_settle && it->second.accepted_early)
      {
        // Accepted at rest: its full settle is asked for now.
        bytes_ -= it->second.bytes;
        memo_.erase(it);
        it = memo_.end();
      }
      if (it != memo_.end() && it->second.bounded)
      {
        if (it->second.lower + known > limits.jitter_bound)
        {
          ++result.stability_cache_hits;
          return bounded(total, known + it->second.lower);
        }
        // Stopped at a higher bound than today's is not conclusive: simulate again.
        bytes_ -= it->second.bytes;
        memo_.erase(it);
        it = memo_.end();
      }
      double drop = 0.0;
      if (it == memo_.end() && early_ && component.size() == 1 && free_fall_.falls(boxes[component[0]], &drop))
      {
        // Nothing within reach: it falls (FreeFall), the verdict of the settle without stepping.
        const int i = component[0];
        Part part;
        part.stable = false;
        part.early_stop = true;
        part.jitter.push_back(drop);
        part.peak.push_back(drop);
        Pose fallen = total.settled_poses[i];
        fallen.position.z() -= drop;
        part.settled.push_back(fallen);
        ++result.free_fall_verdicts;
        part.bytes = kNodeBytes + key.capacity() * sizeof(int) + 4 * kBlockOverhead + 2 * sizeof(double) + sizeof(Pose);
        bytes_ += part.bytes;
        it = memo_.emplace(key, std::move(part)).first;
      }
      else if (it == memo_.end())
      {
        *simulated = true;
        ++result.component_simulations;
        SettleLimits component_limits = limits;
        component_limits.jitter_bound = limits.jitter_bound - known;
        const StabilityReport full = settle(configuration, component, component_limits);
        result.simulated_steps += static_cast<std::size_t>(full.steps);
        if (full.cut)
          return full;
        Part part;
        part.stable = full.stable;
        part.bounded = full.bounded;
        part.lower = full.total_peak_jitter;
        part.accepted_early = full.stable && full.early_stop;
        part.diverged = full.diverged;
        part.early_stop = full.early_stop;
        for (int i : component)
        {
          part.jitter.push_back(full.jitter[i]);
          part.peak.push_back(full.peak_jitter[i]);
          part.settled.push_back(full.settled_poses[i]);
        }
        part.bytes = kNodeBytes + key.capacity() * sizeof(int) + 4 * kBlockOverhead +
                     part.jitter.capacity() * sizeof(double) * 2 + part.settled.capacity() * sizeof(Pose);
        bytes_ += part.bytes;
        it = memo_.emplace(key, std::move(part)).first;
        if (it->second.bounded)
          return bounded(total, known + it->second.lower);
      }
      else
        ++result.stability_cache_hits;
      const Part& part = it->second;
      for (std::size_t m = 0; m < component.size(); ++m)
      {
        const int i = component[m];
        total.jitter[i] = part.jitter[m];
        total.peak_jitter[i] = part.peak[m];
        total.settled_poses[i] = part.settled[m];
        total.total_jitter += part.jitter[m];
        known += part.peak[m];
        if (part.jitter[m] > worst)
        {
          worst = part.jitter[m];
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
      // Components left to simulate, and already more jitter than the bound: it cannot be
      // selected, whatever they do (with none left the verdict is known: valid).
      if (k + 1 < components.size() && known > limits.jitter_bound)
        return bounded(total, known);
    }
    // The ranked jitter: the sum of the peaks in object order, as checkStability sums it for a
    // whole configuration.
    for (int i = 0; i < n; ++i)
      total.total_peak_jitter += total.peak_jitter[i];
    return total;
  }

  /** @brief Settles are then taken from `pool` where it has them (exactly this process's). */
  void setPool(SettlePool* pool)
  {
    pool_ = pool;
  }
  /** @brief Settles run in this process, and their wall time (s). */
  std::size_t localSettles() const
  {
    return local_settles_;
  }
  double localSettleSec() const
  {
    return local_sec_;
  }

  /** @brief The settles check() would most likely run for `configuration` (the objects of each;
   *  empty: all), in its order: components neither remembered nor falling freely. */
  std::vector<std::vector<int>> unsettled(const std::vector<int>& configuration, const SettleLimits& limits) const
  {
    if (!memoise_)
      return {std::vector<int>()};
    const int n = static_cast<int>(configuration.size());
    std::vector<BoundingBox> boxes(n);
    for (int i = 0; i < n; ++i)
      boxes[i] = boxes_[i][configuration[i]];
    std::vector<std::vector<int>> out;
    for (const std::vector<int>& component : InteractionGraph::components(boxes, margin_))
    {
      std::vector<int> key;
      for (int i : component)
      {
        key.push_back(i);
        key.push_back(configuration[i]);
      }
      const auto it = memo_.find(key);
      if (it != memo_.end() && !(it->second.bounded && it->second.lower <= limits.jitter_bound))
        continue;
      double drop = 0.0;
      if (it == memo_.end() && early_ && component.size() == 1 && free_fall_.falls(boxes[component[0]], &drop))
        continue;
      out.push_back(component);
    }
    return out;
  }

 private:
  StabilityReport settle(const std::vector<int>& configuration, const std::vector<int>& objects,
                         const SettleLimits& limits)
  {
    StabilityReport report;
    if (pool_ && pool_->take(configuration, objects, early_, limits, &report))
      return report;
    const auto start = std::chrono::steady_clock::now();
    report = validator_.checkStability(configuration, objects, early_, limits);
    local_sec_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ++local_settles_;
    return report;
  }

  struct Part
  {
    bool stable = true;
    bool bounded = false;         ///< stopped at the jitter bound; `lower` is its sum of peaks then
    bool accepted_early = false;  ///< stable, accepted at rest before settle_time_sec
    double lower = 0.0;
    std::size_t bytes = 0;  ///< counted in bytes_
    bool diverged = false;
    bool early_stop = false;
    std::vector<double> jitter;  ///< per object of the component, in its order
    std::vector<double> peak;
    std::vector<Pose> settled;
  };
  /** A std::map node: three pointers, colour, key and value, and the allocator's header. */
  static constexpr std::size_t kNodeBytes = 32 + sizeof(std::vector<int>) + sizeof(Part) + kBlockOverhead;

  /** A configuration stopped at the jitter bound: `lower` bounds its total peak jitter. */
  static StabilityReport bounded(StabilityReport total, double lower)
  {
    total.stable = false;
    total.bounded = true;
    total.total_peak_jitter = lower;
    return total;
  }

  PhysicsValidator& validator_;
  double margin_;
  bool early_;
  bool memoise_;
  std::vector<std::vector<BoundingBox>> boxes_;
  std::map<std::vector<int>, Part> memo_;
  std::size_t bytes_ = 0;
  FreeFall free_fall_;
  SettlePool* pool_ = nullptr;
  std::size_t local_settles_ = 0;
  double local_sec_ = 0.0;
};

std::string describe(const std::vector<int>& ranks, double probability)
{
  std::ostringstream out;
  out << "configuration (";
  const std::size_t shown = std::min<std::size_t>(ranks.size(), 12);
  for (std::size_t k = 0; k < shown; ++k)
    out << (k ? " " : "") << ranks[k];
  if (shown < ranks.size())
    out << " ... " << ranks.size() - shown << " more";
  out << ") of p " << probability;
  return out.str();
}

void note(SearchResult& result, const std::string& what)
{
  result.unchecked += (result.unchecked.empty() ? "" : "; ") + what;
}
}  // namespace

ClusterSearch::ClusterSearch(const Scene& scene, const PhysicsParameters& physics, const SearchParameters& search,
                             const SearchHooks& hooks)
    : scene_(scene), physics_(physics), search_(search), hooks_(hooks)
{
}

SearchResult ClusterSearch::run(const Limits& limits)
{
  const Deadline deadline(Deadline::Clock::now(), limits.time_budget_sec, hooks_.should_stop);
  SettleLimits settle_limits;
  settle_limits.stop = [&deadline] { return deadline.expired(); };

  SearchResult result;
  PhysicsValidator validator(scene_, physics_);
  const HypothesisOrder order(validator.scene(), search_.normalise_probabilities);
  const int n = order.objectCount();
  const bool fast = search_.strategy == Strategy::kFast;
  const bool early = fast && search_.early_verdicts;
  // The jitter bound (docs/performance.md): where the selection is the least total peak jitter,
  // a settle stops once its peaks sum to more than a candidate's; the end of the search makes it
  // exact (candidates accepted at rest are settled in full, stops below the best settled again).
  const bool ranks_by_jitter = search_.selection == Selection::kMinJitter ||
                               (search_.selection == Selection::kBestFit && !hooks_.configuration_scorer);
  const bool bound = fast && search_.jitter_bound && ranks_by_jitter;
  const bool accept_early = early && !bound;
  CollisionCache cache;
  std::unique_ptr<Separation> separation_test;
  if (fast)
    separation_test.reset(new Separation(validator, cache));
  StabilityMemo memo(validator, physics_, early, fast && search_.memoise_stability);

  // Algorithm 1: V, the max-priority queue, starts with the root C_1 = (h_11, ..., h_N1). Every
  // configuration ever queued is remembered, so none is queued or tested twice (the role of E).
  std::vector<int> counts(n);
  for (int i = 0; i < n; ++i)
    counts[i] = order.hypothesisCount(i);
  ConfigurationQueue queue(counts);
  const std::vector<int> root(n, 0);
  queue.push(order.configurationProbability(root), root);

  // Valid configurations tested, in order: ranks, the jitter that ranks them and the trace
  // entry. Only the incumbent's (least jitter, earliest) stability report is kept.
  struct Candidate
  {
    std::vector<int> ranks;
    double jitter;
    std::size_t trace_index;
    bool confirmed = false;  ///< `jitter` is the full settle's (else a lower bound of it)
    bool refuted = false;    ///< its full settle was unstable or stopped at the bound
  };
  // The jitter bound: the reference every settle is bounded by (see kBoundSlack), and for each
  // configuration stopped at the bound, its trace entry and the reference it was stopped at.
  double bound_ref = std::numeric_limits<double>::infinity();
  std::vector<std::pair<std::size_t, double>> stopped;
  // The best candidate whose settle ran in full during the search (index in `valid`), and its report.
  constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  std::size_t settled_best = kNone;
  StabilityReport settled_best_report;
  std::vector<Candidate> valid;
  StabilityReport incumbent;
  bool have_incumbent = false;
  std::size_t incumbent_index = 0;
  // The optional data term (depth fit, docs/design.md "Depth fit") sees the objects by id.
  const ConfigurationScorer& scorer = hooks_.configuration_scorer;
  const bool by_fit = search_.selection == Selection::kBestFit && static_cast<bool>(scorer);
  std::vector<std::string> ids;
  if (scorer)
    for (const SceneObject& o : validator.scene().objects)
      ids.push_back(o.id);
  std::vector<double> fits;  // scorer's score per entry of `valid`
  // Candidate a ranks before b: by depth fit (best_fit with a scorer), then by least jitter;
  // ties keep the earlier.
  const auto better = [&](std::size_t a, std::size_t b)
  {
    if (by_fit && fits[a] != fits[b])
      return fits[a] > fits[b];
    return valid[a].jitter < valid[b].jitter;
  };
  bool have_fallback = false;
  std::vector<int> fallback_ranks = root;

  // Memory the search holds beyond the queue, the cache and the memo (bytes).
  std::size_t trace_bytes = 0;
  std::size_t candidate_bytes = 0;
  const std::size_t fixed_bytes =
      (separation_test ? separation_test->bytes() : 0) + static_cast<std::size_t>(n) * (sizeof(BoundingBox) + 64);
  const auto heldBytes = [&]
  {
    return fixed_bytes + queue.bytes() + cache.bytes() + memo.bytes() + trace_bytes +
           result.trace.capacity() * sizeof(TraceEntry) + candidate_bytes + valid.capacity() * sizeof(Candidate) +
           fits.capacity() * sizeof(double) + stopped.capacity() * sizeof(stopped[0]) +
           static_cast<std::size_t>(n) * (2 * sizeof(double) + sizeof(Pose));
  };
  // What one more configuration can add: its children, its cache entries and memo parts, its
  // trace entry and candidate, each container's regrowth included.
  const std::size_t entry_bytes = sizeof(TraceEntry) + n * sizeof(int) + kBlockOverhead + 256;
  const auto nextBytes = [&]
  {
    std::size_t extra = queue.growthBytes(static_cast<std::size_t>(n)) +
                        cache.growthBytes(separation_test ? separation_test->maxNewEntries() : 0) +
                        StabilityMemo::growthBytes(static_cast<std::size_t>(n)) + 2 * entry_bytes;
    if (result.trace.size() == result.trace.capacity())
      extra += 2 * std::max<std::size_t>(result.trace.capacity(), 1) * sizeof(TraceEntry);
    if (valid.size() == valid.capacity())
      extra += 2 * std::max<std::size_t>(valid.capacity(), 1) * sizeof(Candidate);
    if (stopped.size() == stopped.capacity())
      extra += 2 * std::max<std::size_t>(stopped.capacity(), 1) * sizeof(stopped[0]);
    return extra;
  };
  // A search stopped short: by a newer input (cancelled) or by its time budget.
  const auto markStopped = [&]
  {
    if (deadline.cancelled())
      result.cancelled = true;
    else
      result.timed_out = true;
  };
  const auto stopFor = [&](const std::string& reason)
  {
    markStopped();
    note(result, reason);
  };

  // Re-simulates an early-accepted configuration for the full settle_time_sec. The full settle
  // has the last word: its jitter and settled poses replace the early ones, and if it disagrees
  // (about 1 in 1000, docs/performance.md) the trace entry is corrected to unstable.
  // Returns 1 confirmed, 0 refuted, -1 cut by the budget (the early verdict stands).
  const auto confirm = [&](Candidate& c, StabilityReport* full_out)
  {
    StabilityReport full = validator.checkStability(order.indices(c.ranks), {}, false, settle_limits);
    ++result.component_simulations;
    result.simulated_steps += static_cast<std::size_t>(full.steps);
    if (full.cut)
      return -1;
    TraceEntry& e = result.trace[c.trace_index];
    e.jitter = full.total_peak_jitter;
    c.jitter = full.total_peak_jitter;
    if (!full.stable)
    {
      e.outcome = Outcome::kUnstable;
      e.detail = "unstable: " + validator.scene().objects[full.worst_object].id + " moved " +
                 metres(full.peak_jitter[full.worst_object]) + " (full settle)";
      return 0;
    }
    e.detail = "valid, jitter " + metres(full.total_peak_jitter);
    *full_out = std::move(full);
    return 1;
  };

  if (bound)
  {
    // A first reference for the jitter bound, so that the settles before the best configuration
    // is met stop early too (the bound's exactness does not depend on it: see the end of the
    // search). The configuration in which each object, from the lowest up, takes the hypothesis
    // whose box rests closest to what is below it (the ground, or the boxes already placed that
    // it overlaps in x and y); if it is collision-free, its settle (remembered by the memo for
    // when the search reaches it) bounds the others from the start.
    const Scene& sane = validator.scene();
    std::vector<int> by_height(n);
    for (int i = 0; i < n; ++i)
      by_height[i] = i;
    const auto lowest = [&](int i)
    { return BoundingBox::of(sane.objects[i].model, sane.objects[i].hypotheses.front().pose).min.z(); };
    std::stable_sort(by_height.begin(), by_height.end(), [&](int a, int b) { return lowest(a) < lowest(b); });
    std::vector<int> seed(n, 0);
    std::vector<BoundingBox> placed;
    for (int i : by_height)
    {
      double best_gap = std::numeric_limits<double>::infinity();
      BoundingBox best_box;
      for (std::size_t h = 0; h < sane.objects[i].hypotheses.size(); ++h)
      {
        const BoundingBox box = BoundingBox::of(sane.objects[i].model, sane.objects[i].hypotheses[h].pose);
        double support =
            sane.static_world.ground_plane ? sane.static_world.ground_height : -std::numeric_limits<double>::infinity();
        const double middle = 0.5 * (box.min.z() + box.max.z());
        for (const BoundingBox& below : placed)
          if (below.max.z() <= middle && below.min.x() < box.max.x() && box.min.x() < below.max.x() &&
              below.min.y() < box.max.y() && box.min.y() < below.max.y())
            support = std::max(support, below.max.z());
        const double gap = std::abs(box.min.z() - support);
        if (gap < best_gap)
        {
          best_gap = gap;
          best_box = box;
          seed[i] = static_cast<int>(h);
        }
      }
      placed.push_back(best_box);
    }
    if (separation_test->check(seed, physics_.penetration_threshold_m, result).separated)
    {
      bool simulated = false;
      const StabilityReport first = memo.check(seed, settle_limits, &simulated, result);
      if (!first.cut && first.stable)
        bound_ref = first.total_peak_jitter + (first.early_stop ? kBoundSlack : 0.0);
    }
  }

  // Both cores (docs/performance.md, "Both cores"): the settles of the configurations next in
  // the queue run ahead in worker processes (SettlePool), once this process's settles are slow
  // enough to pay for it; the search below takes each from the pool only where it is exactly
  // the settle it would run, so its verdicts, trace and counts are those of one process.
  // The policy (docs/performance.md, "Both cores"): never under the jitter bound unless forced
  // (parallel_settle_min_ms 0): a settle handed out runs under the bound of then, more steps than
  // needed (on the YCB pile 12-80% more CPU).
  const bool pool_allowed =
      fast && !scorer && search_.parallel_settle_min_ms >= 0.0 && !(bound && search_.parallel_settle_min_ms > 0.0);
  int settle_workers = pool_allowed ? search_.workerCount() - 1 : 0;
  std::unique_ptr<SettlePool> pool;
  CollisionCache ahead_cache;  // depths found while looking ahead; not the search's own
  std::vector<std::vector<int>> ahead;
  const auto settleAhead = [&]
  {
    if (!pool)
    {
      // The rest of the policy: only once this process's settles are slow enough to pay for the
      // round trips.
      const std::size_t local = memo.localSettles();
      if (search_.parallel_settle_min_ms > 0.0 &&
          (local < kPolicySettles || 1000.0 * memo.localSettleSec() < search_.parallel_settle_min_ms * local))
        return;
      pool.reset(new SettlePool(validator, settle_workers, deadline.remainingSec()));
      memo.setPool(pool.get());
      separation_test->setAhead(&ahead_cache);
    }
    if (pool->running() == 0)
    {
      settle_workers = 0;  // every worker failed: the settles are all run here
      return;
    }
    pool->collect();
    if (ahead_cache.size() > kMaxAheadEntries)
      ahead_cache.clear();
    SettleLimits ahead_limits = settle_limits;
    ahead_limits.jitter_bound = bound ? bound_ref + kBoundMargin : std::numeric_limits<double>::infinity();
    queue.peek(kLookAhead, &ahead);
    for (const std::vector<int>& next : ahead)
    {
      const std::vector<int> configuration = order.indices(next);
      if (!separation_test->separatedAhead(configuration, physics_.penetration_threshold_m))
        continue;
      for (const std::vector<int>& objects : memo.unsettled(configuration, ahead_limits))
        if (!pool->offer(configuration, objects, early, ahead_limits, kSettleDepth))
          return;
    }
  };

  // Buffers of the loop, reused from one configuration to the next (no allocation per child).
  std::vector<int> ranks;
  std::vector<int> child;
  std::vector<int> configuration;
  while (!queue.empty())
  {
    // Anytime: stop when the node limit, the memory bound or the time budget says so. The
    // budget is also checked at every step of a settle, so it is hard.
    if (limits.max_configurations > 0 && result.configurations_tested >= limits.max_configurations)
    {
      result.node_limit_reached = true;
      break;
    }
    const std::size_t held = heldBytes();
    result.peak_memory_bytes = std::max(result.peak_memory_bytes, held);
    if ((limits.max_memory_bytes > 0 && held + nextBytes() > limits.max_memory_bytes) ||
        queue.full(static_cast<std::size_t>(n)))
    {
      result.memory_limit_reached = true;
      break;
    }
    if (deadline.expired())
    {
      stopFor("the time budget ran out before the queue was empty");
      break;
    }
    ScaledProbability probability;
    queue.pop(&probability, &ranks);

    TraceEntry entry;
    entry.ranks = ranks;
    entry.log_probability = probability.log();
    entry.probability = probability.value();

    // Branch (Algorithm 1, "if p(v) >= T then Add(V, Children(v))"): one child per object,
    // that object's hypothesis replaced by its next. Below T the node is tested, not expanded.
    if (probability >= limits.threshold)
    {
      entry.expanded = true;
      child = ranks;
      for (int i = 0; i < n; ++i)
      {
        if (ranks[i] + 1 >= order.hypothesisCount(i))
          continue;
        ++child[i];
        queue.push(child, [&] { return order.configurationProbability(child); });  // p(C) only if new
        --child[i];
      }
    }
    if (settle_workers > 0)
      settleAhead();

    // Test: volume separation first, then stability (Sec. III-C, "a two step process").
    order.indices(ranks, &configuration);
    SeparationVerdict separation;
    if (fast)
      separation = separation_test->check(configuration, physics_.penetration_threshold_m, result);
    else
    {
      const CollisionReport report = validator.checkVolumeSeparation(configuration, false);
      result.collision_tests += static_cast<std::size_t>(report.pair_tests);
      separation.separated = report.separated;
      if (!report.separated)
        separation.first = report.colliding.front();
    }

    if (!separation.separated)
    {
      ++result.configurations_tested;
      const PairDepth& p = separation.first;
      entry.outcome = Outcome::kCollision;
      entry.detail = collisionDetail(validator.scene().objects[p.first].id,
                                     p.second >= 0 ? validator.scene().objects[p.second].id : p.static_id, p.depth);
      ++result.rejected_collision;
      trace_bytes += traceEntryBytes(entry);
      result.trace.push_back(std::move(entry));
      continue;
    }

    StabilityReport stability;
    settle_limits.jitter_bound = bound ? bound_ref + kBoundMargin : std::numeric_limits<double>::infinity();
    if (fast)
      stability = memo.check(configuration, settle_limits, &entry.simulated, result);
    else
    {
      stability = validator.checkStability(configuration, {}, false, settle_limits);
      result.simulated_steps += static_cast<std::size_t>(stability.steps);
      entry.simulated = true;
      ++result.component_simulations;
    }
    if (stability.cut)
    {
      // No verdict: the configuration is left out of the trace and counted as unexplored.
      result.unexplored_probability += entry.probability;
      stopFor("the time budget ran out during the settle of " + describe(ranks, entry.probability) +
              ", which is not in the trace");
      break;
    }
    ++result.configurations_tested;
    if (entry.simulated)
      ++result.configurations_simulated;
    entry.jitter = stability.total_peak_jitter;
    if (stability.bounded)
    {
      // Its jitter already exceeds a candidate's (checked again at the end if that one was a lower
      // bound): it cannot be selected, whatever its verdict.
      entry.outcome = Outcome::kBounded;
      entry.detail = "stopped at the jitter bound: jitter above " + metres(stability.total_peak_jitter);
      stopped.emplace_back(result.trace.size(), bound_ref);
      ++result.rejected_bounded;
      trace_bytes += traceEntryBytes(entry);
      result.trace.push_back(std::move(entry));
      continue;
    }
    if (!stability.stable)
    {
      entry.outcome = Outcome::kUnstable;
      const int w = stability.worst_object;
      entry.detail = stability.diverged
                         ? std::string("unstable: simulation diverged")
                         : "unstable: " + validator.scene().objects[w].id + " moved " + metres(stability.jitter[w]);
      ++result.rejected_unstable;
      trace_bytes += traceEntryBytes(entry);
      result.trace.push_back(std::move(entry));
      continue;
    }

    if (scorer)
    {
      if (scoreAgainstDepth(scorer, search_.min_depth_fit, ids, configuration, &entry))
      {
        ++result.rejected_mismatch;
        trace_bytes += traceEntryBytes(entry);
        result.trace.push_back(std::move(entry));
        continue;
      }
    }
    entry.outcome = Outcome::kValid;
    entry.detail = "valid, jitter " + metres(stability.total_peak_jitter);
    const double fit = entry.depth_fit;
    trace_bytes += traceEntryBytes(entry);
    result.trace.push_back(std::move(entry));
    valid.push_back(Candidate{ranks, stability.total_peak_jitter, result.trace.size() - 1, !stability.early_stop});
    if (bound)
    {
      bound_ref = std::min(bound_ref, stability.total_peak_jitter + (stability.early_stop ? kBoundSlack : 0.0));
      if (valid.back().confirmed && (settled_best == kNone || valid.back().jitter < valid[settled_best].jitter))
      {
        settled_best = valid.size() - 1;
        settled_best_report = stability;
      }
    }
    fits.push_back(fit);
    candidate_bytes += ranks.capacity() * sizeof(int) + kBlockOverhead;
    if (!have_incumbent || better(valid.size() - 1, incumbent_index))
    {
      incumbent = std::move(stability);
      incumbent_index = valid.size() - 1;
      have_incumbent = true;
    }
    if (search_.selection == Selection::kMaxProbability)
    {
      // The first valid configuration taken from the queue is the most probable valid one; an
      // early acceptance is confirmed by the full settle first, so the choice is the report's.
      if (!accept_early)
        break;
      StabilityReport full;
      const int confirmed = confirm(valid.back(), &full);
      if (confirmed > 0)
      {
        incumbent = std::move(full);
        break;
      }
      if (confirmed < 0)
      {
        stopFor(
            "the full settle confirming the selection was cut by the time budget: its verdict and jitter "
            "are the early ones");
        break;
      }
      valid.pop_back();
      have_incumbent = false;
      fits.pop_back();
    }
  }

  result.unexplored_probability += queue.remainingProbability();
  result.peak_memory_bytes = std::max(result.peak_memory_bytes, heldBytes());

  // Bound (Algorithm 1, "if Jitter(S) > Jitter(v) then S = v"): least total jitter; ties keep
  // the earlier, more probable configuration. Early verdicts stop at rest, a little before
  // settle_time_sec, so candidates are confirmed by the full settle in order of their early
  // jitter: the best and every one within kRefineMargin of it (near ties, at most kMaxRefined),
  // then further ones only while none has been confirmed. The choice is then made on the
  // report's own full-settle jitter. A confirmation cut by the budget leaves the best early
  // candidate selected if none was confirmed.
  const Candidate* best = nullptr;
  StabilityReport best_full;
  if (bound)
  {
    // The jitter bound made exact (docs/performance.md, "The jitter bound"). A candidate accepted
    // at rest is known by a lower bound of its full-settle jitter: candidates are settled in full
    // in increasing order of it while it is below the best full-settle jitter found. Then every
    // configuration stopped at a reference below that best is settled again, bounded by the
    // best, and so on until neither is left: each configuration left stopped has a jitter above
    // the selection's, and the selection is the least full-settle jitter, ties to the earlier.
    const auto ahead = [&valid](std::size_t a, std::size_t b)
    {
      return valid[a].jitter < valid[b].jitter ||
             (valid[a].jitter == valid[b].jitter && valid[a].trace_index < valid[b].trace_index);
    };
    std::size_t best_k = settled_best;
    best_full = std::move(settled_best_report);
    bool cut = false;
    const auto unstableDetail = [&](const StabilityReport& r, const std::string& suffix)
    {
      return r.diverged ? std::string("unstable: simulation diverged")
                        : "unstable: " + validator.scene().objects[r.worst_object].id + " moved " +
                              metres(r.peak_jitter[r.worst_object]) + suffix;
    };
    bool again = true;
    while (again && !cut)
    {
      again = false;
      for (;;)
      {
        std::size_t next = kNone;
        for (std::size_t k = 0; k < valid.size(); ++k)
          if (!valid[k].confirmed && !valid[k].refuted && (next == kNone || ahead(k, next)))
            next = k;
        if (next == kNone || (best_k != kNone && !ahead(next, best_k)))
          break;
        SettleLimits full_limits = settle_limits;
        full_limits.accept_at_rest = false;
        full_limits.jitter_bound =
            best_k != kNone ? valid[best_k].jitter + kBoundMargin : std::numeric_limits<double>::infinity();
        bool simulated = false;
        StabilityReport full = memo.check(order.indices(valid[next].ranks), full_limits, &simulated, result, true);
        if (full.cut)
        {
          cut = true;
          break;
        }
        TraceEntry& e = result.trace[valid[next].trace_index];
        if (full.bounded)
        {
          valid[next].refuted = true;  // its full settle has more jitter than the best: not selectable
          continue;
        }
        if (!full.stable)
        {
          valid[next].refuted = true;
          e.outcome = Outcome::kUnstable;
          e.detail = unstableDetail(full, " (full settle)");
          continue;
        }
        valid[next].confirmed = true;
        valid[next].jitter = full.total_peak_jitter;
        e.jitter = full.total_peak_jitter;
        e.detail = "valid, jitter " + metres(full.total_peak_jitter);
        if (best_k == kNone || ahead(next, best_k))
        {
          best_k = next;
          best_full = std::move(full);
        }
      }
      const double best_jitter = best_k != kNone ? valid[best_k].jitter : std::numeric_limits<double>::infinity();
      for (std::size_t m = 0; m < stopped.size() && !cut; ++m)
      {
        // Stopped above ref + margin: its full-settle jitter exceeds ref, so ref >= best is safe.
        if (stopped[m].first == kNone || stopped[m].second >= best_jitter)
          continue;
        TraceEntry& e = result.trace[stopped[m].first];
        SettleLimits limits_again = settle_limits;
        limits_again.jitter_bound = best_jitter + kBoundMargin;
        bool simulated = false;
        const std::vector<int> configuration = order.indices(e.ranks);
        StabilityReport again_report = memo.check(configuration, limits_again, &simulated, result);
        if (again_report.cut)
        {
          cut = true;
          break;
        }
        e.simulated = e.simulated || simulated;
        e.jitter = again_report.total_peak_jitter;
        if (again_report.bounded)
        {
          e.detail = "stopped at the jitter bound: jitter above " + metres(again_report.total_peak_jitter);
          stopped[m].second = best_jitter;
          continue;
        }
        const std::size_t index = stopped[m].first;
        stopped[m].first = kNone;
        if (!again_report.stable)
        {
          e.outcome = Outcome::kUnstable;
          e.detail = unstableDetail(again_report, "");
          continue;
        }
        if (scorer)
        {
          if (scoreAgainstDepth(scorer, search_.min_depth_fit, ids, configuration, &e))
            continue;
        }
        e.outcome = Outcome::kValid;
        e.detail = "valid, jitter " + metres(again_report.total_peak_jitter);
        valid.push_back(Candidate{e.ranks, again_report.total_peak_jitter, index, !again_report.early_stop});
        fits.push_back(e.depth_fit);
        if (valid.back().confirmed && (best_k == kNone || ahead(valid.size() - 1, best_k)))
        {
          best_k = valid.size() - 1;
          best_full = std::move(again_report);
        }
        again = true;
      }
    }
    if (cut)
    {
      stopFor(
          "the time budget ran out while the jitter bound was made exact: the selection is the least "
          "full-settle jitter confirmed so far");
    }
    if (best_k != kNone)
      best = &valid[best_k];
    else if (cut && have_incumbent && !valid[incumbent_index].refuted)
    {
      best = &valid[incumbent_index];
      best_full = incumbent;
    }
  }
  else if (accept_early && by_fit && !valid.empty())
  {
    // Best depth fit, ties by jitter, then the earlier; an early acceptance must survive the
    // full settle, else the next one is taken.
    std::vector<std::size_t> order_by_fit(valid.size());
    for (std::size_t k = 0; k < valid.size(); ++k)
      order_by_fit[k] = k;
    std::stable_sort(order_by_fit.begin(), order_by_fit.end(), better);
    for (std::size_t k : order_by_fit)
    {
      StabilityReport full;
      const int verdict = confirm(valid[k], &full);
      if (verdict < 0)
      {
        if (!best)
        {
          // The incumbent is the front of order_by_fit (same order, ties to the earlier).
          best = &valid[incumbent_index];
          best_full = incumbent;
          note(result,
               "the full settle confirming the selection was cut by the time budget: its verdict and "
               "jitter are the early ones");
        }
        markStopped();
        break;
      }
      if (verdict > 0)
      {
        best = &valid[k];
        best_full = std::move(full);
        break;
      }
    }
  }
  else if (accept_early && search_.selection != Selection::kMaxProbability && !valid.empty())
  {
    std::vector<std::size_t> by_jitter(valid.size());
    for (std::size_t k = 0; k < valid.size(); ++k)
      by_jitter[k] = k;
    std::stable_sort(by_jitter.begin(), by_jitter.end(),
                     [&valid](std::size_t a, std::size_t b) { return valid[a].jitter < valid[b].jitter; });
    const double limit = valid[by_jitter.front()].jitter + kRefineMargin;
    std::size_t confirmed = 0;
    for (std::size_t k : by_jitter)
    {
      const bool near = valid[k].jitter <= limit && confirmed < kMaxRefined;
      if (!near && best)
        break;
      StabilityReport full;
      const int verdict = confirm(valid[k], &full);
      if (verdict < 0)
      {
        if (!best)
        {
          best = &valid[by_jitter.front()];
          best_full = incumbent;
          note(result,
               "the full settle confirming the selection was cut by the time budget: its verdict and "
               "jitter are the early ones");
        }
        else
          note(result, "near ties of the selection were not all re-simulated in full (time budget)");
        markStopped();
        break;
      }
      ++confirmed;
      if (verdict > 0 && (!best || valid[k].jitter < best->jitter ||
                          (valid[k].jitter == best->jitter && valid[k].trace_index < best->trace_index)))
      {
        best = &valid[k];
        best_full = std::move(full);
      }
    }
  }
  else if (!valid.empty())
  {
    best = &valid[incumbent_index];
    best_full = std::move(incumbent);
  }
  // Counts and fallback from the final trace (a confirmation may have turned valid to unstable).
  result.rejected_unstable = 0;
  result.rejected_bounded = 0;
  result.rejected_mismatch = 0;
  for (const TraceEntry& e : result.trace)
  {
    result.rejected_bounded += e.outcome == Outcome::kBounded ? 1 : 0;
    result.rejected_mismatch += e.outcome == Outcome::kMismatch ? 1 : 0;
    if (e.outcome != Outcome::kUnstable)
      continue;
    ++result.rejected_unstable;
    if (!have_fallback)
    {
      have_fallback = true;
      fallback_ranks = e.ranks;
    }
  }

  // The selection, or when nothing was valid the fallback: the most probable collision-free
  // configuration tested, whose settled poses say where the objects really come to rest (as for
  // the report's sphere, Sec. IV-C), else the root.
  result.valid = best != nullptr;
  result.fallback = !result.valid;
  const std::vector<int> chosen_ranks = best ? best->ranks : fallback_ranks;
  result.selected_ranks = chosen_ranks;
  result.selected = order.indices(chosen_ranks);
  result.probability = order.configurationProbability(chosen_ranks).value();
  for (int i = 0; i < n; ++i)
    result.poses.push_back(validator.scene().objects[i].hypotheses[result.selected[i]].pose);
  StabilityReport chosen;
  if (best)
    chosen = std::move(best_full);
  else if (have_fallback)
  {
    chosen = validator.settleToRest(result.selected, settle_limits.stop);
    if (chosen.cut)
      note(result, "the fallback's rest poses are where its settle was cut by the time budget");
    result.settled_at_rest = !chosen.cut && !chosen.diverged && !chosen.settled_poses.empty();
  }
  if (!chosen.settled_poses.empty() && best)
  {
    // The jitter the selection ranks (docs/design.md): each object's peak over the settle.
    result.jitter = chosen.total_peak_jitter;
    result.object_jitter = chosen.peak_jitter;
    result.settled_poses = chosen.settled_poses;
  }
  else if (!chosen.settled_poses.empty())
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
  result.elapsed_sec = deadline.elapsedSec();
  return result;
}

}  // namespace core
}  // namespace physics_mapper
