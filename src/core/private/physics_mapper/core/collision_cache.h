/**
 * @file collision_cache.h
 * @brief Pair verdicts remembered for a whole search (the `fast` strategy).
 */
#pragma once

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
  std::size_t size() const { return pairs_.size() + statics_.size(); }
  /** @brief Bytes held (an estimate of the nodes and bucket arrays, with allocator overhead). */
  std::size_t bytes() const;
  /** @brief Most bytes that storing `count` more entries can add at once (nodes and a rehash). */
  std::size_t growthBytes(std::size_t count) const;
  void clear();

private:
  static std::uint64_t pairKey(int i, int a, int j, int b);
  static std::uint64_t staticKey(int i, int a);

  std::unordered_map<std::uint64_t, Entry> pairs_;
  std::unordered_map<std::uint64_t, Entry> statics_;
};

}  // namespace core
}  // namespace physics_mapper
