#include "physics_mapper/core/collision_cache.h"

#include <algorithm>
#include <utility>

namespace physics_mapper
{
namespace core
{
std::uint64_t CollisionCache::pairKey(int i, int a, int j, int b)
{
  // The pair is unordered: store it with the smaller object first. 16 bits per object and per
  // hypothesis index would not do for 100000 hypotheses, so pack (object, hypothesis) into 32.
  if (j < i)
  {
    std::swap(i, j);
    std::swap(a, b);
  }
  const std::uint64_t first = (static_cast<std::uint64_t>(i) << 20) ^ static_cast<std::uint64_t>(a);
  const std::uint64_t second = (static_cast<std::uint64_t>(j) << 20) ^ static_cast<std::uint64_t>(b);
  return (first << 32) | (second & 0xffffffffULL);
}

std::uint64_t CollisionCache::staticKey(int i, int a)
{
  return (static_cast<std::uint64_t>(i) << 32) | static_cast<std::uint64_t>(a);
}

const CollisionCache::Entry* CollisionCache::findPair(int i, int a, int j, int b) const
{
  const auto it = pairs_.find(pairKey(i, a, j, b));
  return it == pairs_.end() ? nullptr : &it->second;
}

const CollisionCache::Entry* CollisionCache::findStatic(int i, int a) const
{
  const auto it = statics_.find(staticKey(i, a));
  return it == statics_.end() ? nullptr : &it->second;
}

void CollisionCache::storePair(int i, int a, int j, int b, double depth)
{
  pairs_[pairKey(i, a, j, b)] = Entry{depth, std::string()};
}

void CollisionCache::storeStatic(int i, int a, double depth, const std::string& static_id)
{
  statics_[staticKey(i, a)] = Entry{depth, static_id};
}

namespace
{
/** A node of std::unordered_map: the value, the next pointer and the allocator's header. */
constexpr std::size_t kNodeBytes = sizeof(std::pair<const std::uint64_t, CollisionCache::Entry>) + 8 + 16;
}  // namespace

std::size_t CollisionCache::bytes() const
{
  return (pairs_.bucket_count() + statics_.bucket_count()) * sizeof(void*) + size() * kNodeBytes;
}

std::size_t CollisionCache::growthBytes(std::size_t count) const
{
  std::size_t extra = count * kNodeBytes;
  const std::size_t largest = std::max(pairs_.bucket_count(), statics_.bucket_count());
  if (static_cast<double>(std::max(pairs_.size(), statics_.size()) + count) >
      pairs_.max_load_factor() * static_cast<double>(largest))
    extra += 2 * std::max(largest, count) * sizeof(void*);
  return extra;
}

void CollisionCache::clear()
{
  pairs_.clear();
  statics_.clear();
}

}  // namespace core
}  // namespace physics_mapper
