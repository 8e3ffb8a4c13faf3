/**
 * @file collision_cache_test.cpp
 * @brief CollisionCache: pair and static verdicts are stored once and found again, with no key
 * collisions anywhere in the allowed ranges (InputCheck::kMaxObjects, kMaxHypothesesPerObject).
 */
#include "physics_mapper/core/search/internal/collision_cache.h"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>
#include <string>
#include <tuple>

#include "physics_mapper/core/model/input_check.h"

namespace physics_mapper
{
namespace core
{
namespace
{
TEST(CollisionCacheTest, EmptyCacheFindsNothing)
{
  const CollisionCache cache;
  EXPECT_EQ(cache.size(), 0u);
  EXPECT_EQ(cache.findPair(0, 0, 1, 0), nullptr);
  EXPECT_EQ(cache.findStatic(0, 0), nullptr);
}

TEST(CollisionCacheTest, StoresAndFindsPairAndStaticEntries)
{
  CollisionCache cache;
  cache.storePair(0, 2, 1, 3, 0.031);
  cache.storeStatic(2, 4, 0.012, "hole_block");
  ASSERT_NE(cache.findPair(0, 2, 1, 3), nullptr);
  EXPECT_DOUBLE_EQ(cache.findPair(0, 2, 1, 3)->depth, 0.031);
  ASSERT_NE(cache.findStatic(2, 4), nullptr);
  EXPECT_DOUBLE_EQ(cache.findStatic(2, 4)->depth, 0.012);
  EXPECT_EQ(cache.findStatic(2, 4)->static_id, "hole_block");
  EXPECT_EQ(cache.size(), 2u);
  // Neighbouring keys are distinct entries.
  EXPECT_EQ(cache.findPair(0, 3, 1, 2), nullptr);
  EXPECT_EQ(cache.findPair(0, 2, 1, 2), nullptr);
  EXPECT_EQ(cache.findPair(0, 2, 2, 3), nullptr);
  EXPECT_EQ(cache.findStatic(0, 2), nullptr);
  EXPECT_EQ(cache.findStatic(2, 3), nullptr);
}

TEST(CollisionCacheTest, APairIsUnordered)
{
  // (i, a, j, b) and (j, b, i, a) are the same pair of placed objects.
  CollisionCache cache;
  cache.storePair(3, 7, 1, 2, 0.04);
  ASSERT_NE(cache.findPair(1, 2, 3, 7), nullptr);
  EXPECT_DOUBLE_EQ(cache.findPair(1, 2, 3, 7)->depth, 0.04);
  ASSERT_NE(cache.findPair(3, 7, 1, 2), nullptr);
  EXPECT_EQ(cache.findPair(1, 7, 3, 2), nullptr);
  cache.storePair(1, 2, 3, 7, 0.05);
  EXPECT_EQ(cache.size(), 1u) << "storing the same pair again replaces it";
  EXPECT_DOUBLE_EQ(cache.findPair(3, 7, 1, 2)->depth, 0.05);
}

TEST(CollisionCacheTest, StaticAndPairEntriesAreSeparate)
{
  CollisionCache cache;
  cache.storeStatic(0, 0, 0.5, "ground");
  EXPECT_EQ(cache.findPair(0, 0, 0, 0), nullptr);
  EXPECT_EQ(cache.findPair(0, 0, 1, 0), nullptr);
  cache.storePair(0, 0, 1, 0, 0.0);
  ASSERT_NE(cache.findStatic(0, 0), nullptr);
  EXPECT_DOUBLE_EQ(cache.findStatic(0, 0)->depth, 0.5);
  ASSERT_NE(cache.findPair(0, 0, 1, 0), nullptr);
  EXPECT_DOUBLE_EQ(cache.findPair(0, 0, 1, 0)->depth, 0.0) << "a zero depth (apart) is a verdict too";
}

TEST(CollisionCacheTest, ClearForgetsEverything)
{
  CollisionCache cache;
  cache.storePair(1, 1, 2, 2, 0.1);
  cache.storeStatic(1, 1, 0.2, "ground");
  cache.clear();
  EXPECT_EQ(cache.size(), 0u);
  EXPECT_EQ(cache.findPair(1, 1, 2, 2), nullptr);
  EXPECT_EQ(cache.findStatic(1, 1), nullptr);
}

TEST(CollisionCacheTest, NoKeyCollisionsAcrossTheAllowedRanges)
{
  // Keys pack (i, a, j, b) into 64 bits; every tuple within the input limits must stay distinct,
  // including the extremes.
  const int max_object = InputCheck::kMaxObjects - 1;
  const int max_hypothesis = InputCheck::kMaxHypothesesPerObject - 1;
  std::mt19937 rng(2024);
  std::uniform_int_distribution<int> object(0, max_object);
  std::uniform_int_distribution<int> hypothesis(0, max_hypothesis);
  std::set<std::tuple<int, int, int, int>> pairs;
  std::set<std::pair<int, int>> statics;
  std::vector<std::tuple<int, int, int, int>> extremes{{0, 0, 1, 0},
                                                       {0, 0, max_object, max_hypothesis},
                                                       {max_object - 1, max_hypothesis, max_object, max_hypothesis},
                                                       {0, max_hypothesis, 1, max_hypothesis},
                                                       {1, 0, 2, 0},
                                                       {0, 1, 2, 0}};
  for (const auto& t : extremes)
  {
    pairs.insert(t);
  }
  while (pairs.size() < 20000)
  {
    int i = object(rng);
    int j = object(rng);
    if (i == j)
    {
      continue;
    }
    if (i > j)
    {
      std::swap(i, j);
    }
    pairs.insert(std::make_tuple(i, hypothesis(rng), j, hypothesis(rng)));
  }
  statics.insert({max_object, max_hypothesis});
  statics.insert({0, max_hypothesis});
  while (statics.size() < 5000)
  {
    statics.insert({object(rng), hypothesis(rng)});
  }
  CollisionCache cache;
  double value = 0.0;
  std::map<std::tuple<int, int, int, int>, double> pair_depth;
  for (const auto& t : pairs)
  {
    value += 1.0;
    pair_depth[t] = value;
    cache.storePair(std::get<0>(t), std::get<1>(t), std::get<2>(t), std::get<3>(t), value);
  }
  std::map<std::pair<int, int>, double> static_depth;
  for (const auto& s : statics)
  {
    value += 1.0;
    static_depth[s] = value;
    cache.storeStatic(s.first, s.second, value, "s" + std::to_string(s.first));
  }
  EXPECT_EQ(cache.size(), pairs.size() + statics.size());
  for (const auto& entry : pair_depth)
  {
    const auto& t = entry.first;
    const CollisionCache::Entry* found = cache.findPair(std::get<0>(t), std::get<1>(t), std::get<2>(t), std::get<3>(t));
    ASSERT_NE(found, nullptr);
    EXPECT_EQ(found->depth, entry.second)
        << std::get<0>(t) << "," << std::get<1>(t) << "," << std::get<2>(t) << "," << std::get<3>(t);
  }
  for (const auto& entry : static_depth)
  {
    const CollisionCache::Entry* found = cache.findStatic(entry.first.first, entry.first.second);
    ASSERT_NE(found, nullptr);
    EXPECT_EQ(found->depth, entry.second);
    EXPECT_EQ(found->static_id, "s" + std::to_string(entry.first.first));
  }
}

TEST(CollisionCacheTest, LookupsThroughTheSlotTableAgreeWithAMap)
{
  // Far more keys than the table in front of the maps has slots, looked up in random order and
  // overwritten: every answer is the map's (a slot never answers for another key, nor with a
  // stale value), and nothing is found after clear().
  CollisionCache cache;
  std::map<std::tuple<int, int, int, int>, double> pairs;
  std::map<std::pair<int, int>, std::string> statics;
  std::mt19937 rng(17);
  for (int k = 0; k < 60000; ++k)
  {
    const int i = static_cast<int>(rng() % 40);
    const int a = static_cast<int>(rng() % 30);
    const int j = static_cast<int>(rng() % 40);
    const int b = static_cast<int>(rng() % 30);
    const auto key = i < j ? std::make_tuple(i, a, j, b) : std::make_tuple(j, b, i, a);
    const CollisionCache::Entry* found = cache.findPair(i, a, j, b);
    const auto expected = pairs.find(key);
    if (expected == pairs.end())
      ASSERT_EQ(found, nullptr);
    else
    {
      ASSERT_NE(found, nullptr);
      ASSERT_EQ(found->depth, expected->second);
    }
    if (rng() % 3 == 0)
    {
      const double depth = 1e-3 * static_cast<double>(k);
      cache.storePair(i, a, j, b, depth);
      pairs[key] = depth;
    }
    const CollisionCache::Entry* s = cache.findStatic(i, a);
    const auto expected_static = statics.find({i, a});
    ASSERT_EQ(s != nullptr, expected_static != statics.end());
    if (s)
    {
      ASSERT_EQ(s->static_id, expected_static->second);
    }
    if (rng() % 5 == 0)
    {
      const std::string id = "part" + std::to_string(k);
      cache.storeStatic(i, a, 0.0, id);
      statics[{i, a}] = id;
    }
  }
  cache.clear();
  for (const auto& p : pairs)
    ASSERT_EQ(cache.findPair(std::get<0>(p.first), std::get<1>(p.first), std::get<2>(p.first), std::get<3>(p.first)),
              nullptr);
  for (const auto& p : statics)
    ASSERT_EQ(cache.findStatic(p.first.first, p.first.second), nullptr);
}

}  // namespace
}  // namespace core
}  // namespace physics_mapper
