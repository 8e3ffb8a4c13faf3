#include "physics_mapper/core/search/internal/configuration_queue.h"

#include <algorithm>
#include <cstring>
#include <limits>

namespace physics_mapper
{
namespace core
{
namespace
{
constexpr std::uint32_t kEmpty = std::numeric_limits<std::uint32_t>::max();
constexpr std::size_t kMaxKeys = kEmpty - 16;
constexpr std::size_t kChunkWords = std::size_t(1) << 15;  // 256 KB chunks
constexpr std::size_t kInitialSlots = 1024;
/** The key of no configuration: keys under 64 bits end with a zero bit (packed from the top). */
constexpr std::uint64_t kEmptyKey = ~std::uint64_t(0);
/** Largest configuration space held as a bitmap (2 MB). */
constexpr std::uint64_t kBitmapConfigurations = std::uint64_t(1) << 24;

int widthOf(int count)
{
  int bits = 0;
  for (unsigned v = static_cast<unsigned>(std::max(count, 1) - 1); v > 0; v >>= 1)
    ++bits;
  return bits;
}

std::size_t slotsFor(std::size_t keys)
{
  std::size_t slots = kInitialSlots;
  while (slots < 2 * keys)
    slots *= 2;
  return slots;
}
}  // namespace

ConfigurationQueue::ConfigurationQueue(const std::vector<int>& hypothesis_counts, Set set)
{
  std::size_t total = 0;
  for (int m : hypothesis_counts)
  {
    bits_.push_back(widthOf(m));
    total += static_cast<std::size_t>(bits_.back());
  }
  words_ = std::max<std::size_t>(1, (total + 63) / 64);
  keys_per_chunk_ = std::max<std::size_t>(1, kChunkWords / words_);
  scratch_.assign(words_, 0);
  inline_ = total < 64;
  // The mixed-radix number of a configuration: object 0 most significant.
  std::uint64_t space = 1;
  for (std::size_t i = hypothesis_counts.size(); i-- > 0 && space <= kBitmapConfigurations;)
  {
    strides_.insert(strides_.begin(), space);
    space *= static_cast<std::uint64_t>(std::max(hypothesis_counts[i], 1));
  }
  if (set == Set::kAuto && inline_ && space <= kBitmapConfigurations)
    bitmap_.assign(static_cast<std::size_t>((space + 63) / 64), 0);
  else if (inline_)
    inline_table_.assign(kInitialSlots, kEmptyKey);
  else
    table_.assign(kInitialSlots, kEmpty);
  if (bitmap_.empty())
    strides_.clear();
}

const std::uint64_t* ConfigurationQueue::key(std::uint32_t id) const
{
  return chunks_[id / keys_per_chunk_].get() + (id % keys_per_chunk_) * words_;
}

std::uint64_t* ConfigurationQueue::allocate(std::uint32_t* id)
{
  *id = static_cast<std::uint32_t>(keys_);
  if (keys_ % keys_per_chunk_ == 0)
    chunks_.emplace_back(new std::uint64_t[keys_per_chunk_ * words_]);
  ++keys_;
  return chunks_.back().get() + (*id % keys_per_chunk_) * words_;
}

void ConfigurationQueue::pack(const std::vector<int>& ranks, std::uint64_t* out) const
{
  std::fill(out, out + words_, 0);
  std::size_t pos = 0;
  for (std::size_t i = 0; i < bits_.size(); ++i)
  {
    const int b = bits_[i];
    if (b == 0)
      continue;
    const std::uint64_t v = static_cast<std::uint64_t>(ranks[i]);
    const std::size_t word = pos / 64;
    const int used = static_cast<int>(pos % 64);
    const int room = 64 - used;
    if (b <= room)
      out[word] |= v << (room - b);
    else
    {
      out[word] |= v >> (b - room);
      out[word + 1] |= v << (64 - (b - room));
    }
    pos += static_cast<std::size_t>(b);
  }
}

std::uint64_t ConfigurationQueue::hash(const std::uint64_t* words) const
{
  // Each word through MurmurHash3's 64-bit finaliser, whose every output bit depends on every
  // input bit. Keys are packed from the most significant bit, so a hash whose low bits (the
  // table's index) depended only on a word's low bits sent every small scene's keys to one slot.
  std::uint64_t h = 0x9e3779b97f4a7c15ULL;
  for (std::size_t k = 0; k < words_; ++k)
  {
    h ^= words[k];
    h ^= h >> 33;
    h *= 0xff51afd7ed558ccdULL;
    h ^= h >> 33;
    h *= 0xc4ceb9fe1a85ec53ULL;
    h ^= h >> 33;
  }
  return h;
}

bool ConfigurationQueue::equal(const std::uint64_t* a, const std::uint64_t* b) const
{
  if (words_ == 1)
    return *a == *b;  // up to 64 bits of ranks (e.g. 21 objects of 8 hypotheses): no memcmp call
  return std::memcmp(a, b, words_ * sizeof(std::uint64_t)) == 0;
}

void ConfigurationQueue::rehash(std::size_t slots)
{
  const std::size_t mask = slots - 1;
  if (inline_)
  {
    std::vector<std::uint64_t> table(slots, kEmptyKey);
    for (std::uint64_t k : inline_table_)
    {
      if (k == kEmptyKey)
        continue;
      std::size_t s = hash(&k) & mask;
      while (table[s] != kEmptyKey)
        s = (s + 1) & mask;
      table[s] = k;
    }
    inline_table_.swap(table);
    return;
  }
  std::vector<std::uint32_t> table(slots, kEmpty);
  for (std::uint32_t id : table_)
  {
    if (id == kEmpty)
      continue;
    std::size_t s = hash(key(id)) & mask;
    while (table[s] != kEmpty)
      s = (s + 1) & mask;
    table[s] = id;
  }
  table_.swap(table);
}

bool ConfigurationQueue::LowerPriority::arenaKeyGreater(const Entry& a, const Entry& b) const
{
  // Lower priority: the larger ranks (lexicographically), i.e. the larger packed key.
  const std::uint64_t* ka = queue->key(static_cast<std::uint32_t>(a.key));
  const std::uint64_t* kb = queue->key(static_cast<std::uint32_t>(b.key));
  for (std::size_t k = 0; k < queue->words_; ++k)
    if (ka[k] != kb[k])
      return ka[k] > kb[k];
  return false;
}

bool ConfigurationQueue::insert(const std::vector<int>& ranks)
{
  if (!bitmap_.empty())
  {
    std::uint64_t index = 0;
    for (std::size_t i = 0; i < strides_.size(); ++i)
      index += strides_[i] * static_cast<std::uint64_t>(ranks[i]);
    std::uint64_t& word = bitmap_[index / 64];
    const std::uint64_t bit = std::uint64_t(1) << (index % 64);
    if (word & bit)
      return false;
    word |= bit;
    ++keys_;
    pack(ranks, scratch_.data());
    return true;
  }
  pack(ranks, scratch_.data());
  const std::uint64_t h = hash(scratch_.data());
  if (inline_)
  {
    if (2 * (keys_ + 1) > inline_table_.size())
      rehash(slotsFor(keys_ + 1));
    const std::size_t mask = inline_table_.size() - 1;
    std::size_t s = h & mask;
    while (inline_table_[s] != kEmptyKey)
    {
      ++probes_;
      if (inline_table_[s] == scratch_[0])
        return false;
      s = (s + 1) & mask;
    }
    inline_table_[s] = scratch_[0];
    ++keys_;
    return true;
  }
  if (2 * (keys_ + 1) > table_.size())
    rehash(slotsFor(keys_ + 1));
  const std::size_t mask = table_.size() - 1;
  std::size_t s = h & mask;
  while (table_[s] != kEmpty)
  {
    ++probes_;
    if (equal(key(table_[s]), scratch_.data()))
      return false;
    s = (s + 1) & mask;
  }
  std::uint32_t id;
  std::uint64_t* stored = allocate(&id);
  std::copy(scratch_.begin(), scratch_.end(), stored);
  table_[s] = id;
  return true;
}

void ConfigurationQueue::enqueue(const ScaledProbability& probability)
{
  heap_.push_back(Entry{probability, inline_ ? scratch_[0] : static_cast<std::uint64_t>(keys_ - 1)});
  std::push_heap(heap_.begin(), heap_.end(), LowerPriority{this});
}

void ConfigurationQueue::pop(ScaledProbability* probability, std::vector<int>* ranks)
{
  std::pop_heap(heap_.begin(), heap_.end(), LowerPriority{this});
  const Entry e = heap_.back();
  heap_.pop_back();
  *probability = e.probability;
  unpack(words(e), ranks);
}

const std::uint64_t* ConfigurationQueue::words(const Entry& e) const
{
  return inline_ ? &e.key : key(static_cast<std::uint32_t>(e.key));
}

void ConfigurationQueue::unpack(const std::uint64_t* words, std::vector<int>* ranks) const
{
  ranks->assign(bits_.size(), 0);
  std::size_t pos = 0;
  for (std::size_t i = 0; i < bits_.size(); ++i)
  {
    const int b = bits_[i];
    if (b == 0)
      continue;
    const std::size_t word = pos / 64;
    const int used = static_cast<int>(pos % 64);
    const int room = 64 - used;
    const std::uint64_t mask = (std::uint64_t(1) << b) - 1;
    std::uint64_t v;
    if (b <= room)
      v = words[word] >> (room - b);
    else
      v = (words[word] << (b - room)) | (words[word + 1] >> (64 - (b - room)));
    (*ranks)[i] = static_cast<int>(v & mask);
    pos += static_cast<std::size_t>(b);
  }
}

void ConfigurationQueue::peek(std::size_t count, std::vector<std::vector<int>>* ranks) const
{
  // The first `count` of a binary heap without changing it: a small heap of heap positions,
  // starting at the root; each one taken offers its two children.
  ranks->clear();
  const auto lower = [this](std::size_t a, std::size_t b) { return LowerPriority{this}(heap_[a], heap_[b]); };
  std::vector<std::size_t> frontier;
  if (!heap_.empty())
    frontier.push_back(0);
  while (!frontier.empty() && ranks->size() < count)
  {
    std::pop_heap(frontier.begin(), frontier.end(), lower);
    const std::size_t at = frontier.back();
    frontier.pop_back();
    ranks->emplace_back();
    unpack(words(heap_[at]), &ranks->back());
    for (std::size_t child = 2 * at + 1; child <= 2 * at + 2 && child < heap_.size(); ++child)
    {
      frontier.push_back(child);
      std::push_heap(frontier.begin(), frontier.end(), lower);
    }
  }
}

double ConfigurationQueue::remainingProbability() const
{
  double sum = 0.0;
  for (const Entry& e : heap_)
    sum += e.probability.value();
  return sum;
}

std::size_t ConfigurationQueue::bytes() const
{
  return chunks_.size() * keys_per_chunk_ * words_ * sizeof(std::uint64_t) + chunks_.capacity() * sizeof(chunks_[0]) +
         heap_.capacity() * sizeof(Entry) + table_.capacity() * sizeof(std::uint32_t) +
         (inline_table_.capacity() + bitmap_.capacity() + strides_.capacity()) * sizeof(std::uint64_t);
}

std::size_t ConfigurationQueue::growthBytes(std::size_t count) const
{
  std::size_t extra = 0;
  if (inline_)
  {
    if (heap_.size() + count > heap_.capacity())
      extra += std::max(2 * heap_.capacity(), heap_.size() + count) * sizeof(Entry);
    if (bitmap_.empty() && 2 * (keys_ + count) > inline_table_.size())
      extra += slotsFor(keys_ + count) * sizeof(std::uint64_t);
    return extra;
  }
  const std::size_t chunks = (keys_ + count + keys_per_chunk_ - 1) / keys_per_chunk_;
  if (chunks > chunks_.size())
    extra += (chunks - chunks_.size()) * keys_per_chunk_ * words_ * sizeof(std::uint64_t);
  if (chunks > chunks_.capacity())
    extra += std::max(2 * chunks_.capacity(), chunks) * sizeof(chunks_[0]);
  if (heap_.size() + count > heap_.capacity())
    extra += std::max(2 * heap_.capacity(), heap_.size() + count) * sizeof(Entry);
  if (2 * (keys_ + count) > table_.size())
    extra += slotsFor(keys_ + count) * sizeof(std::uint32_t);
  return extra;
}

bool ConfigurationQueue::full(std::size_t count) const
{
  return keys_ + count > kMaxKeys;
}

}  // namespace core
}  // namespace physics_mapper
