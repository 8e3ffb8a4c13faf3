/**
 * @file collision_cache.h
 * @brief Pair verdicts remembered for a whole search (the `fast` strategy).
 */
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <unordered_map>

namespace physics_mapper
{
namespace core
{
/**
 * @brief Volume separation is pairwise and a child differs from its parent in one object, so a
 * pair verdict (object i hypothesis a, object j hypothesis b; or object i hypothesis a against
 * the static world) is computed once per search and looked up afterwards.
 */
class CollisionCache
{
 public:
  struct Entry
  {
    double depth = 0.0;
    std::string static_id;  ///< for static-world entries: the deepest static part
  };

  /** @brief The cached entry, or nullptr. */
  const Entry* findPair(int i, int a, int j, int b) const;
  const Entry* findStatic(int i, int a) const;
  void storePair(int i, int a, int j, int b, double depth);
  void storeStatic(int i, int a, double depth, const std::string& static_id);
  std::size_t size() const
  {
    return pairs_.size() + statics_.size();
  }
  /** @brief Bytes held (an estimate of the nodes and bucket arrays, with allocator overhead). */
  std::size_t bytes() const;
  /** @brief Most bytes that storing `count` more entries can add at once (nodes and a rehash). */
  std::size_t growthBytes(std::size_t count) const;
  void clear();

 private:
  static std::uint64_t pairKey(int i, int a, int j, int b);
  static std::uint64_t staticKey(int i, int a);

  /** A direct-mapped table in front of each map: the last entry found per slot, by its key.
   *  Nodes of an unordered_map never move and entries are only removed by clear(), so a slot's
   *  pointer stays the map's own entry; a search asks for the same few hundred pairs hundreds
   *  of thousands of times, and a slot answers without the map's modulo and chain. */
  struct Slot
  {
    std::uint64_t key = ~std::uint64_t(0);
    const Entry* entry = nullptr;
  };
  static constexpr std::size_t kSlots = 1024;
  static const Entry* lookup(const std::unordered_map<std::uint64_t, Entry>& map, std::array<Slot, kSlots>& slots,
                             std::uint64_t key);

  std::unordered_map<std::uint64_t, Entry> pairs_;
  std::unordered_map<std::uint64_t, Entry> statics_;
  mutable std::array<Slot, kSlots> pair_slots_;
  mutable std::array<Slot, kSlots> static_slots_;
};

}  // namespace core
}  // namespace physics_mapper
