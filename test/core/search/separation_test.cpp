/**
 * @file separation_test.cpp
 * @brief Separation: the pair cache's verdict is the validator's (first colliding pair included),
 * each depth is computed once per search, pairs that cannot touch are never asked, and depths
 * found ahead of the search are used without changing its counts.
 */
#include "physics_mapper/core/search/internal/separation.h"

#include <gtest/gtest.h>

#include "test_scenes.h"

namespace physics_mapper
{
namespace core
{
namespace
{
using test::at;

/** Three cubes in a column, each with a resting, an overlapping and a sideways hypothesis, on
 *  the ground and beside the hole block (so static-world collisions occur too). */
Scene columnWithAlternatives()
{
  Scene scene;
  scene.static_world.objects.push_back(test::holeBlock());
  const double x = 0.5;
  for (int k = 0; k < 3; ++k)
  {
    const double z = test::kHalf + k * test::kCube;
    scene.objects.push_back(test::cubeObject(
        "cube_" + std::to_string(k), {Hypothesis(at(x, 0, z), 0.5), Hypothesis(at(x, 0, z - test::kOverlap), 0.3),
                                      Hypothesis(at(x - 0.45, 0, z), 0.2)}));
  }
  return scene;
}

TEST(SeparationTest, VerdictAndFirstPairAreTheValidatorsOnEveryConfiguration)
{
  PhysicsValidator validator(columnWithAlternatives(), PhysicsParameters());
  CollisionCache cache;
  Separation separation(validator, cache);
  const double threshold = validator.parameters().penetration_threshold_m;
  int colliding = 0;
  int separated = 0;
  int with_static = 0;
  for (const test::Ranks& c : test::allConfigurations({3, 3, 3}))
  {
    SearchResult counts;
    const SeparationVerdict verdict = separation.check(c, threshold, counts);
    const CollisionReport report = validator.checkVolumeSeparation(c, false);
    ASSERT_EQ(verdict.separated, report.separated);
    if (report.separated)
    {
      ++separated;
      continue;
    }
    ++colliding;
    with_static += verdict.first.second < 0 ? 1 : 0;
    EXPECT_EQ(verdict.first.first, report.colliding.front().first);
    EXPECT_EQ(verdict.first.second, report.colliding.front().second);
    EXPECT_EQ(verdict.first.static_id, report.colliding.front().static_id);
    EXPECT_EQ(verdict.first.depth, report.colliding.front().depth);
  }
  EXPECT_GT(separated, 0);
  EXPECT_GT(colliding, 0);
  EXPECT_GT(with_static, 0);
}

TEST(SeparationTest, StaticWorldCollisionNamesThePart)
{
  Scene scene;
  scene.static_world.objects.push_back(test::holeBlock());
  scene.objects.push_back(test::cubeObject("cube", {Hypothesis(at(0, 0, test::kHoleHeight), 1.0)}));
  PhysicsValidator validator(scene, PhysicsParameters());
  CollisionCache cache;
  Separation separation(validator, cache);
  SearchResult counts;
  const SeparationVerdict verdict = separation.check({0}, validator.parameters().penetration_threshold_m, counts);
  EXPECT_FALSE(verdict.separated);
  EXPECT_EQ(verdict.first.first, 0);
  EXPECT_EQ(verdict.first.second, -1);
  EXPECT_EQ(verdict.first.static_id, "hole_block");
  EXPECT_GT(verdict.first.depth, validator.parameters().penetration_threshold_m);
}

TEST(SeparationTest, EachDepthIsComputedOncePerSearch)
{
  PhysicsValidator validator(test::columnScene(), PhysicsParameters());
  CollisionCache cache;
  Separation separation(validator, cache);
  const double threshold = validator.parameters().penetration_threshold_m;
  SearchResult counts;
  EXPECT_TRUE(separation.check({0, 0, 0}, threshold, counts).separated);
  // Three objects against the static world and the two touching pairs (0-1, 1-2); 0-2 are apart.
  EXPECT_EQ(counts.collision_tests, 5u);
  EXPECT_EQ(counts.cache_hits, 0u);
  EXPECT_EQ(cache.size(), 5u);
  EXPECT_EQ(separation.maxNewEntries(), 5u);
  EXPECT_TRUE(separation.check({0, 0, 0}, threshold, counts).separated);
  EXPECT_EQ(counts.collision_tests, 5u);
  EXPECT_EQ(counts.cache_hits, 5u);
}

TEST(SeparationTest, ObjectsThatCannotTouchAreNeverPaired)
{
  PhysicsValidator validator(test::cubesScene({at(0, 0, 0.1), at(1, 0, 0.1), at(2, 0, 0.1)}), PhysicsParameters());
  CollisionCache cache;
  Separation separation(validator, cache);
  EXPECT_EQ(separation.maxNewEntries(), 3u) << "no pair can touch: only the static world";
  SearchResult counts;
  EXPECT_TRUE(separation.check({0, 0, 0}, validator.parameters().penetration_threshold_m, counts).separated);
  EXPECT_EQ(counts.collision_tests, 3u);
  EXPECT_EQ(cache.findPair(0, 0, 1, 0), nullptr);
}

TEST(SeparationTest, LookingAheadLeavesTheSearchsCacheAndCountsAlone)
{
  PhysicsValidator validator(columnWithAlternatives(), PhysicsParameters());
  const double threshold = validator.parameters().penetration_threshold_m;
  CollisionCache cache;
  CollisionCache ahead;
  Separation separation(validator, cache);
  separation.setAhead(&ahead);
  EXPECT_TRUE(separation.separatedAhead({0, 0, 0}, threshold));
  EXPECT_FALSE(separation.separatedAhead({0, 1, 0}, threshold));
  EXPECT_EQ(cache.size(), 0u);
  EXPECT_GT(ahead.size(), 0u);

  // The search then counts exactly what one without the look-ahead counts.
  SearchResult with_ahead;
  EXPECT_TRUE(separation.check({0, 0, 0}, threshold, with_ahead).separated);
  CollisionCache alone_cache;
  Separation alone(validator, alone_cache);
  SearchResult without;
  EXPECT_TRUE(alone.check({0, 0, 0}, threshold, without).separated);
  EXPECT_EQ(with_ahead.collision_tests, without.collision_tests);
  EXPECT_EQ(with_ahead.cache_hits, without.cache_hits);
  EXPECT_EQ(cache.size(), alone_cache.size());
}

TEST(SeparationTest, DepthsFoundAheadAreUsedBeforeAskingTheValidator)
{
  // A depth planted in the look-ahead cache for a touching pair is what check() reports.
  PhysicsValidator validator(test::columnScene(), PhysicsParameters());
  CollisionCache cache;
  CollisionCache ahead;
  ahead.storePair(0, 0, 1, 0, 0.5);
  Separation separation(validator, cache);
  separation.setAhead(&ahead);
  SearchResult counts;
  const SeparationVerdict verdict = separation.check({0, 0, 0}, validator.parameters().penetration_threshold_m, counts);
  EXPECT_FALSE(verdict.separated);
  EXPECT_EQ(verdict.first.first, 0);
  EXPECT_EQ(verdict.first.second, 1);
  EXPECT_EQ(verdict.first.depth, 0.5);
  ASSERT_NE(cache.findPair(0, 0, 1, 0), nullptr);
  EXPECT_EQ(cache.findPair(0, 0, 1, 0)->depth, 0.5);
}

}  // namespace
}  // namespace core
}  // namespace physics_mapper
