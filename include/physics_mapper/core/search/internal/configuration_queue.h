/**
 * @file configuration_queue.h
 * @brief The search's max-priority queue V and its set E of everything ever queued, on
 * compact keys (Algorithm 1).
 *
 * Internal to the core (used by ClusterSearch).
 */
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "physics_mapper/core/search/scaled_probability.h"

namespace physics_mapper
{
namespace core
{
/**
 * @brief A configuration is stored once, as its ranks packed into fixed-width bit fields
 * (ceil(log2 M_i) bits for object i, object 0 in the most significant bits), in an arena of
 * fixed-size chunks. The queue is a binary heap of (p(C), key id), the set an open-addressing
 * hash table of key ids. Because the fields have fixed widths and come most significant first,
 * comparing packed keys word by word is comparing ranks lexicographically, so the order is
 * exactly the one of vectors of ranks: p(C) descending, ties by ranks ascending.
 *
 * 200 objects with 10 hypotheses take 104 bytes per configuration plus 32 bytes of heap entry
 * and table slots, against about 2 KB for a vector of ints held in a std::set and a queue.
 */
class ConfigurationQueue
{
 public:
  /** How the set of everything ever queued is held (kAuto: the bitmap where the space is small). */
  enum class Set
  {
    kAuto,
    kHashed,  ///< the open-addressing table, whatever the space (tests)
  };

  /** @param hypothesis_counts M_i per object (each >= 1) */
  explicit ConfigurationQueue(const std::vector<int>& hypothesis_counts, Set set = Set::kAuto);

  /** @brief Queues `ranks` unless it was ever queued before; true if queued. */
  bool push(const ScaledProbability& probability, const std::vector<int>& ranks)
  {
    return push(ranks, [&probability] { return probability; });
  }
  /** @brief As above, with p(C) computed by `probability()` only when `ranks` is new (a child is
   *  usually queued already: in an exhaustive search every configuration but the root is
   *  offered once per object whose rank is not 0). */
  template <class Probability>
  bool push(const std::vector<int>& ranks, const Probability& probability)
  {
    if (!insert(ranks))
      return false;
    enqueue(probability());
    return true;
  }
  bool empty() const
  {
    return heap_.empty();
  }
  std::size_t size() const
  {
    return heap_.size();
  }
  /** @brief Configurations ever queued. */
  std::size_t seen() const
  {
    return keys_;
  }
  /** @brief Occupied table slots compared by push() so far (the cost of the set of queued
   *  configurations: about one per push with a well-spread hash; none with the bitmap). */
  std::size_t probes() const
  {
    return probes_;
  }
  /** @brief The first in priority order. */
  ScaledProbability topProbability() const
  {
    return heap_.front().probability;
  }
  /** @brief Removes the first in priority order; it stays in the set of queued ones. */
  void pop(ScaledProbability* probability, std::vector<int>* ranks);
  /** @brief Up to `count` of the first queued configurations, in priority order, the queue
   *  unchanged (what the next pops will be unless pushes come first). */
  void peek(std::size_t count, std::vector<std::vector<int>>* ranks) const;
  /** @brief Sum of p(C) of what is queued, in priority order. */
  double remainingProbability() const;

  /** @brief Bytes held (chunks, heap and table capacities). */
  std::size_t bytes() const;
  /** @brief Most bytes that pushing `count` more configurations can hold at once, on top of
   *  bytes(): new chunks, and the new heap or table while the old one is copied. */
  std::size_t growthBytes(std::size_t count) const;
  /** @brief More configurations than key ids can name would be queued. */
  bool full(std::size_t count) const;
  /** @brief The set is the bitmap (see the class). */
  bool bitmap() const
  {
    return !bitmap_.empty();
  }

 private:
  struct Entry
  {
    ScaledProbability probability;
    std::uint64_t key;  ///< the packed key itself (keys under 64 bits), else its arena id
  };
  struct LowerPriority
  {
    const ConfigurationQueue* queue;
    bool operator()(const Entry& a, const Entry& b) const
    {
      if (a.probability != b.probability)
        return a.probability < b.probability;
      if (queue->inline_)
        return a.key > b.key;  // the larger ranks (lexicographically): the larger packed key
      return arenaKeyGreater(a, b);
    }
    bool arenaKeyGreater(const Entry& a, const Entry& b) const;
  };

  const std::uint64_t* key(std::uint32_t id) const;
  std::uint64_t* allocate(std::uint32_t* id);
  void pack(const std::vector<int>& ranks, std::uint64_t* out) const;
  void unpack(const std::uint64_t* words, std::vector<int>* ranks) const;
  /** The packed key of a heap entry, wherever it is held. */
  const std::uint64_t* words(const Entry& e) const;
  std::uint64_t hash(const std::uint64_t* words) const;
  bool equal(const std::uint64_t* a, const std::uint64_t* b) const;
  void rehash(std::size_t slots);
  /** Packs `ranks` into scratch_ and adds it to the set; false if it was there. */
  bool insert(const std::vector<int>& ranks);
  /** Heap entry for the key in scratch_ (arena-held keys: stored first). */
  void enqueue(const ScaledProbability& probability);

  std::vector<int> bits_;  ///< field width per object
  std::size_t words_ = 1;  ///< 64-bit words per key
  std::size_t keys_per_chunk_ = 1;
  std::vector<std::unique_ptr<std::uint64_t[]>> chunks_;
  std::size_t keys_ = 0;
  std::vector<std::uint64_t> scratch_;
  std::vector<Entry> heap_;
  std::vector<std::uint32_t> table_;         ///< key id per slot, kEmpty when free (arena keys)
  bool inline_ = false;                      ///< keys under 64 bits: held in the entries, no arena
  std::vector<std::uint64_t> inline_table_;  ///< keys per slot, kEmptyKey when free (inline keys)
  std::vector<std::uint64_t> bitmap_;        ///< bit per configuration's mixed-radix number, or empty
  std::vector<std::uint64_t> strides_;       ///< mixed-radix weight per object (bitmap)
  std::size_t probes_ = 0;
};

}  // namespace core
}  // namespace physics_mapper
