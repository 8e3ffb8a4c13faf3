#include "physics_mapper/core/search/internal/collision_cache.h"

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

const CollisionCache::Entry* CollisionCache::lookup(const std::unordered_map<std::uint64_t, Entry>& map,
                                                    std::array<Slot, kSlots>& slots, std::uint64_t key)
{
  Slot& slot = slots[static_cast<std::size_t>((key * 0x9e3779b97f4a7c15ULL) >> 54) % kSlots];
  if (slot.key == key && slot.entry)
    return slot.entry;
  const auto it = map.find(key);
  if (it == map.end())
    return nullptr;
  slot.key = key;
  slot.entry = &it->second;
  return slot.entry;
}

const CollisionCache::Entry* CollisionCache::findPair(int i, int a, int j, int b) const
{
  return lookup(pairs_, pair_slots_, pairKey(i, a, j, b));
}

const CollisionCache::Entry* CollisionCache::findStatic(int i, int a) const
{
  return lookup(statics_, static_slots_, staticKey(i, a));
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
  return (pairs_.bucket_count() + statics_.bucket_count()) * sizeof(void*) + size() * kNodeBytes + sizeof(pair_slots_) +
         sizeof(static_slots_);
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
  pair_slots_.fill(Slot());
  static_slots_.fill(Slot());
}

}  // namespace core
}  // namespace physics_mapper
