#include "physics_mapper/core/search/internal/separation.h"

#include <string>

#include "physics_mapper/core/search/internal/interaction_graph.h"
#include "physics_mapper/core/search/internal/memory_estimate.h"

namespace physics_mapper
{
namespace core
{
namespace
{
/** Bounding boxes used to skip pairs that cannot touch are grown by this much (m), so that
 *  they always contain ODE's own boxes despite rounding. */
constexpr double kBoxSlack = 1e-4;
}  // namespace

Separation::Separation(PhysicsValidator& validator, CollisionCache& cache) : validator_(validator), cache_(cache)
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

std::size_t Separation::bytes() const
{
  std::size_t b = 0;
  for (const auto& list : boxes_)
    b += list.capacity() * sizeof(BoundingBox) + kBlockOverhead;
  for (const auto& list : neighbours_)
    b += list.capacity() * sizeof(int) + kBlockOverhead;
  return b;
}

bool Separation::separatedAhead(const std::vector<int>& c, double threshold)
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

SeparationVerdict Separation::check(const std::vector<int>& c, double threshold, SearchResult& result)
{
  SeparationVerdict v;
  const int n = static_cast<int>(c.size());
  for (int i = 0; i < n; ++i)
  {
    const CollisionCache::Entry* s = staticEntry(i, c[i], result);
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
      const double depth = pairDepth(i, c[i], j, c[j], result);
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

const CollisionCache::Entry* Separation::staticEntry(int i, int a, SearchResult& result)
{
  const CollisionCache::Entry* s = cache_.findStatic(i, a);
  if (s)
  {
    ++result.cache_hits;
    return s;
  }
  const CollisionCache::Entry* ahead = ahead_ ? ahead_->findStatic(i, a) : nullptr;
  std::string owner = ahead ? ahead->static_id : std::string();
  const double depth = ahead ? ahead->depth : validator_.staticDepth(i, a, &owner);
  cache_.storeStatic(i, a, depth, owner);
  ++result.collision_tests;
  return cache_.findStatic(i, a);
}

double Separation::pairDepth(int i, int a, int j, int b, SearchResult& result)
{
  const CollisionCache::Entry* p = cache_.findPair(i, a, j, b);
  if (p)
  {
    ++result.cache_hits;
    return p->depth;
  }
  const CollisionCache::Entry* ahead = ahead_ ? ahead_->findPair(i, a, j, b) : nullptr;
  const double depth = ahead ? ahead->depth : validator_.pairDepth(i, a, j, b);
  cache_.storePair(i, a, j, b, depth);
  ++result.collision_tests;
  return depth;
}

}  // namespace core
}  // namespace physics_mapper
