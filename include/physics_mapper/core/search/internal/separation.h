/**
 * @file separation.h
 * @brief Volume separation through the pair cache (the `fast` strategy's first test, Sec. III-C).
 */
#pragma once

#include <cstddef>
#include <vector>

#include "physics_mapper/core/model/internal/bounding_box.h"
#include "physics_mapper/core/physics/collision_report.h"
#include "physics_mapper/core/physics/physics_validator.h"
#include "physics_mapper/core/result/search_result.h"
#include "physics_mapper/core/search/internal/collision_cache.h"

namespace physics_mapper
{
namespace core
{
/** @brief Outcome of the volume-separation test of one configuration, whichever strategy ran it. */
struct SeparationVerdict
{
  bool separated = true;
  PairDepth first;  ///< first colliding pair in canonical order
};

/**
 * @brief Volume separation through the pair cache (`fast`): a child shares all but N of its
 * pairs with its parent, so almost every verdict is a lookup, and a configuration with a known
 * colliding pair is rejected without calling ODE. Pairs whose bounding boxes at the chosen
 * hypotheses are apart cannot overlap (depth 0) and are skipped; only objects whose hulls over
 * all hypotheses meet are looked at, so the cost grows with the pairs that can touch, not N^2.
 * The verdict is the one PhysicsValidator::checkVolumeSeparation gives, first pair included.
 */
class Separation
{
 public:
  /** @param validator and `cache` outlive this; the cache is the search's own */
  Separation(PhysicsValidator& validator, CollisionCache& cache);

  /** @brief Most cache entries one configuration can add: every pair that can touch, and
   *  every object against the static world. */
  std::size_t maxNewEntries() const
  {
    return pairs_ + boxes_.size();
  }
  /** @brief Bytes held by the boxes and neighbour lists (fixed after construction). */
  std::size_t bytes() const;

  /** @brief Depths computed ahead of the search (SettlePool) are looked up here before ODE is
   *  asked; the search's own cache and counters are unchanged by them. */
  void setAhead(CollisionCache* ahead)
  {
    ahead_ = ahead;
  }

  /** @brief Whether `c` is collision-free (no depth above `threshold`), without touching the
   *  search's cache or counters: depths it lacks are computed into the look-ahead cache, which
   *  must have been set (setAhead). */
  bool separatedAhead(const std::vector<int>& c, double threshold);

  /** @brief The verdict on `c`: each object against the static world, then against its
   *  neighbours j > i, in that order; the first depth above `threshold` is the colliding pair.
   *  Depths missing from the cache are stored in it (counted in result.collision_tests),
   *  found ones counted in result.cache_hits. */
  SeparationVerdict check(const std::vector<int>& c, double threshold, SearchResult& result);

 private:
  /** @brief The cached static entry of (i, a), computed (or taken from the look-ahead) if new. */
  const CollisionCache::Entry* staticEntry(int i, int a, SearchResult& result);
  /** @brief The depth of the pair (i, a), (j, b), computed (or taken from the look-ahead) if new. */
  double pairDepth(int i, int a, int j, int b, SearchResult& result);

  PhysicsValidator& validator_;
  CollisionCache& cache_;
  CollisionCache* ahead_ = nullptr;
  std::vector<std::vector<BoundingBox>> boxes_;  ///< per object, per hypothesis (inflated)
  std::vector<std::vector<int>> neighbours_;     ///< per object i, the objects j > i whose hulls meet i's
  std::size_t pairs_ = 0;
};

}  // namespace core
}  // namespace physics_mapper
