/**
 * @file configuration_queue_test.cpp
 * @brief The packed queue and set give exactly the order of a std::priority_queue of rank
 * vectors (p descending, ranks ascending) and never queue a configuration twice.
 */
#include "physics_mapper/core/search/internal/configuration_queue.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <queue>
#include <random>
#include <set>
#include <vector>

namespace physics_mapper
{
namespace core
{
namespace
{
struct Reference
{
  ScaledProbability p;
  std::vector<int> ranks;
};
struct ReferenceLower
{
  bool operator()(const Reference& a, const Reference& b) const
  {
    if (a.p != b.p)
      return a.p < b.p;
    return a.ranks > b.ranks;
  }
};

/** Pushes random configurations (with repeats and ties) into both and compares every pop. */
void compareWithReference(const std::vector<int>& counts, unsigned seed, int pushes,
                          ConfigurationQueue::Set set = ConfigurationQueue::Set::kAuto)
{
  std::mt19937 rng(seed);
  ConfigurationQueue queue(counts, set);
  std::priority_queue<Reference, std::vector<Reference>, ReferenceLower> reference;
  std::set<std::vector<int>> seen;
  const double levels[] = {0.5, 0.25, 0.125};  // few distinct values: many ties
  for (int k = 0; k < pushes; ++k)
  {
    std::vector<int> ranks(counts.size());
    for (std::size_t i = 0; i < counts.size(); ++i)
      ranks[i] = static_cast<int>(rng() % static_cast<unsigned>(counts[i]));
    if (rng() % 4 == 0)
      ranks.back() = counts.back() - 1;  // extremes of the field
    const ScaledProbability p = ScaledProbability::of(levels[rng() % 3]);
    const bool fresh = seen.insert(ranks).second;
    EXPECT_EQ(queue.push(p, ranks), fresh);
    if (fresh)
      reference.push(Reference{p, ranks});
    if (rng() % 3 == 0 && !reference.empty())
    {
      ScaledProbability got;
      std::vector<int> got_ranks;
      queue.pop(&got, &got_ranks);
      EXPECT_TRUE(got == reference.top().p);
      EXPECT_EQ(got_ranks, reference.top().ranks);
      reference.pop();
    }
  }
  EXPECT_EQ(queue.seen(), seen.size());
  while (!reference.empty())
  {
    ASSERT_FALSE(queue.empty());
    ScaledProbability got;
    std::vector<int> got_ranks;
    queue.pop(&got, &got_ranks);
    EXPECT_TRUE(got == reference.top().p);
    EXPECT_EQ(got_ranks, reference.top().ranks);
    reference.pop();
  }
  EXPECT_TRUE(queue.empty());
}
}  // namespace

TEST(ConfigurationQueueTest, SameOrderAsAPriorityQueueOfRankVectors)
{
  for (ConfigurationQueue::Set set : {ConfigurationQueue::Set::kAuto, ConfigurationQueue::Set::kHashed})
  {
    compareWithReference({4, 4, 4}, 1, 2000, set);
    compareWithReference({10, 1, 3, 7}, 2, 2000, set);
    compareWithReference(std::vector<int>(8, 5), 6, 20000, set);  // the YCB pile's space
    compareWithReference({1, 1, 1}, 7, 50, set);
  }
  EXPECT_TRUE(ConfigurationQueue({4, 4, 4}).bitmap());
  EXPECT_TRUE(ConfigurationQueue(std::vector<int>(8, 5)).bitmap());
  EXPECT_FALSE(ConfigurationQueue(std::vector<int>(8, 5), ConfigurationQueue::Set::kHashed).bitmap());
  // 10^8 configurations: more than the bitmap takes; 21 x 3 bits: one word, held in the entries.
  EXPECT_FALSE(ConfigurationQueue(std::vector<int>(8, 10)).bitmap());
  compareWithReference(std::vector<int>(8, 10), 8, 5000);
  compareWithReference(std::vector<int>(21, 8), 9, 5000);
}

TEST(ConfigurationQueueTest, AnExhaustiveSearchOfTheYcbSpacePopsTheSameOrderWithEitherSet)
{
  // Every configuration of 8 objects x 5 hypotheses, popped in priority order, each pop pushing
  // its 8 children as the search does (probabilities of a random HypothesisOrder-like product,
  // with ties): the bitmap and the hashed table give the same pops; the bitmap probes nothing,
  // and the probability is asked for once per configuration, not once per parent.
  const std::vector<int> counts(8, 5);
  std::mt19937 rng(11);
  std::vector<std::vector<double>> weight(8);
  for (auto& w : weight)
  {
    for (int k = 0; k < 5; ++k)
      w.push_back(0.125 * static_cast<double>(1 + rng() % 8));
    std::sort(w.rbegin(), w.rend());
  }
  const auto probability = [&](const std::vector<int>& ranks)
  {
    ScaledProbability p = ScaledProbability::of(1.0);
    for (std::size_t i = 0; i < ranks.size(); ++i)
      p = p * ScaledProbability::of(weight[i][ranks[i]]);
    return p;
  };
  ConfigurationQueue bitmap(counts);
  ConfigurationQueue hashed(counts, ConfigurationQueue::Set::kHashed);
  ASSERT_TRUE(bitmap.bitmap());
  std::size_t asked = 0;
  std::size_t pops = 0;
  std::size_t pushes = 1;
  const std::vector<int> root(8, 0);
  bitmap.push(root,
              [&]
              {
                ++asked;
                return probability(root);
              });
  hashed.push(probability(root), root);
  std::vector<int> a, b;
  while (!bitmap.empty())
  {
    ASSERT_FALSE(hashed.empty());
    ScaledProbability pa, pb;
    bitmap.pop(&pa, &a);
    hashed.pop(&pb, &b);
    ++pops;
    ASSERT_EQ(a, b) << "pop " << pops;
    ASSERT_TRUE(pa == pb);
    std::vector<int> child = a;
    for (std::size_t i = 0; i < child.size(); ++i)
    {
      if (child[i] + 1 >= counts[i])
        continue;
      ++child[i];
      const bool fresh = bitmap.push(child,
                                     [&]
                                     {
                                       ++asked;
                                       return probability(child);
                                     });
      EXPECT_EQ(hashed.push(probability(child), child), fresh);
      ++pushes;
      --child[i];
    }
  }
  EXPECT_TRUE(hashed.empty());
  EXPECT_EQ(pops, 390625u);
  EXPECT_EQ(asked, 390625u);
  EXPECT_EQ(pushes, 2500001u);  // 1 + 8 * 4/5 * 390,625: each configuration from each of its parents
  EXPECT_EQ(bitmap.probes(), 0u);
  EXPECT_LT(hashed.probes(), 2 * pushes);
}

TEST(ConfigurationQueueTest, FieldsStraddlingWordsKeepTheOrder)
{
  // 17 + 2 + 17 + 3 + 0 + 17 + 17 = 73 bits: fields cross the 64-bit boundary.
  compareWithReference({100000, 3, 100000, 7, 1, 100000, 100000}, 3, 3000);
  // 200 objects of 10 hypotheses: 800 bits in 13 words.
  compareWithReference(std::vector<int>(200, 10), 4, 3000);
}

TEST(ConfigurationQueueTest, OneHypothesisEachIsOneConfiguration)
{
  ConfigurationQueue queue({1, 1, 1});
  EXPECT_TRUE(queue.push(ScaledProbability::of(1.0), {0, 0, 0}));
  EXPECT_FALSE(queue.push(ScaledProbability::of(1.0), {0, 0, 0}));
  EXPECT_EQ(queue.size(), 1u);
}

TEST(ConfigurationQueueTest, KeysOfASmallSceneSpreadOverTheTable)
{
  // 10 x 10 x 10 configurations (12 bits at the top of one word), each pushed by the search as
  // the child of up to 3 parents: a hash that sent them all to one slot compared about n^2 / 2
  // keys (about 500,000 here) instead of about one per push.
  for (const std::vector<int>& counts :
       {std::vector<int>{10, 10, 10}, std::vector<int>{5, 5, 5, 5, 5}, std::vector<int>(8, 5)})
  {
    ConfigurationQueue queue(counts, ConfigurationQueue::Set::kHashed);
    std::size_t pushes = 0;
    std::vector<int> ranks(counts.size(), 0);
    for (;;)
    {
      for (int twice = 0; twice < 2; ++twice, ++pushes)
        queue.push(ScaledProbability::of(1.0), ranks);
      std::size_t i = 0;
      while (i < ranks.size() && ++ranks[i] == counts[i])
        ranks[i++] = 0;
      if (i == ranks.size())
        break;
    }
    EXPECT_LT(queue.probes(), 3 * pushes) << counts.size() << " objects";
  }
}

TEST(ConfigurationQueueTest, CompactAndAccounted)
{
  ConfigurationQueue queue(std::vector<int>(200, 10));
  std::mt19937 rng(5);
  std::size_t pushed = 0;
  while (pushed < 20000)
  {
    std::vector<int> ranks(200);
    for (int& r : ranks)
      r = static_cast<int>(rng() % 10);
    const std::size_t before = queue.bytes();
    const std::size_t growth = queue.growthBytes(1);
    if (queue.push(ScaledProbability::of(0.5), ranks))
      ++pushed;
    EXPECT_LE(queue.bytes(), before + growth) << "growthBytes bounds what one push adds";
  }
  // 104 bytes of key, a 24-byte heap entry and two 4-byte slots, with the containers' slack.
  EXPECT_LT(queue.bytes() / pushed, 320u);
  EXPECT_NEAR(queue.remainingProbability(), 0.5 * pushed, 1e-6 * pushed);
}

}  // namespace core
}  // namespace physics_mapper
