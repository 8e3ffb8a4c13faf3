/**
 * @file stability_memo_test.cpp
 * @brief StabilityMemo: an unchanged contact component is answered from the memo with the very
 * report of its settle; it misses when it must (a cut settle, a stop at a lower jitter bound than
 * today's, a full settle asked of an acceptance at rest); a lone object out of reach falls
 * without a settle.
 */
#include "physics_mapper/core/search/internal/stability_memo.h"

#include <gtest/gtest.h>

#include <limits>

#include "test_scenes.h"

namespace physics_mapper
{
namespace core
{
namespace
{
using test::at;

/** Two contact components far apart: a 2-cube stack (the top with a resting and a shifted
 *  hypothesis) and a lone cube on the ground (resting, or shifted sideways). */
Scene twoComponents()
{
  Scene scene;
  scene.objects.push_back(test::cubeObject("bottom", {Hypothesis(at(0, 0, 0.1), 1.0)}));
  scene.objects.push_back(test::cubeObject("top", {Hypothesis(at(0, 0, 0.3), 0.6), Hypothesis(at(0.01, 0, 0.3), 0.4)}));
  scene.objects.push_back(
      test::cubeObject("lone", {Hypothesis(at(2, 0, 0.1), 0.6), Hypothesis(at(2.02, 0, 0.1), 0.4)}));
  return scene;
}

/** A cube hovering 5 cm above the ground: it falls beyond the jitter threshold. */
Scene hoveringCube()
{
  return test::cubesScene({at(0, 0, test::kHalf + test::kHover)});
}

void expectSameReport(const StabilityReport& a, const StabilityReport& b)
{
  EXPECT_EQ(a.stable, b.stable);
  EXPECT_EQ(a.jitter, b.jitter);
  EXPECT_EQ(a.peak_jitter, b.peak_jitter);
  EXPECT_EQ(a.total_jitter, b.total_jitter);
  EXPECT_EQ(a.total_peak_jitter, b.total_peak_jitter);
  ASSERT_EQ(a.settled_poses.size(), b.settled_poses.size());
  for (std::size_t i = 0; i < a.settled_poses.size(); ++i)
  {
    EXPECT_EQ(a.settled_poses[i].position, b.settled_poses[i].position);
    EXPECT_EQ(a.settled_poses[i].orientation.coeffs(), b.settled_poses[i].orientation.coeffs());
  }
}

TEST(StabilityMemoTest, AnUnchangedComponentIsAnsweredWithItsOwnSettle)
{
  PhysicsValidator validator(twoComponents(), PhysicsParameters());
  StabilityMemo memo(validator, PhysicsParameters(), false, true);
  SearchResult counts;
  bool simulated = false;
  const StabilityReport first = memo.check({0, 0, 0}, SettleLimits(), &simulated, counts);
  EXPECT_TRUE(simulated);
  EXPECT_TRUE(first.stable);
  EXPECT_EQ(counts.component_simulations, 2u) << "the stack and the lone cube";
  EXPECT_EQ(counts.stability_cache_hits, 0u);
  const std::size_t bytes = memo.bytes();
  EXPECT_GT(bytes, 0u);
  EXPECT_LE(bytes, StabilityMemo::growthBytes(3));

  // Only the lone cube changed: the stack's part is the memo's, bit for bit.
  const StabilityReport second = memo.check({0, 0, 1}, SettleLimits(), &simulated, counts);
  EXPECT_TRUE(simulated);
  EXPECT_EQ(counts.component_simulations, 3u);
  EXPECT_EQ(counts.stability_cache_hits, 1u);
  for (int i : {0, 1})
  {
    EXPECT_EQ(second.jitter[i], first.jitter[i]);
    EXPECT_EQ(second.settled_poses[i].position, first.settled_poses[i].position);
  }

  // Nothing changed: no settle at all, the same report, no memory added.
  const std::size_t steps = counts.simulated_steps;
  const std::size_t held = memo.bytes();
  const StabilityReport again = memo.check({0, 0, 0}, SettleLimits(), &simulated, counts);
  EXPECT_FALSE(simulated);
  EXPECT_EQ(counts.component_simulations, 3u);
  EXPECT_EQ(counts.stability_cache_hits, 3u);
  EXPECT_EQ(counts.simulated_steps, steps);
  EXPECT_EQ(memo.bytes(), held);
  expectSameReport(again, first);
}

TEST(StabilityMemoTest, TheCombinedReportIsMadeOfEachComponentsSettle)
{
  // Each object's jitter and rest pose are its component's settle's; the verdict is the whole
  // configuration's; the ranked jitter sums the peaks in object order.
  PhysicsValidator validator(twoComponents(), PhysicsParameters());
  StabilityMemo memo(validator, PhysicsParameters(), false, true);
  for (const test::Ranks& c : test::allConfigurations({1, 2, 2}))
  {
    SearchResult counts;
    bool simulated = false;
    const StabilityReport parts = memo.check(c, SettleLimits(), &simulated, counts);
    EXPECT_EQ(parts.stable, validator.checkStability(c).stable);
    for (const std::vector<int>& component : {std::vector<int>{0, 1}, std::vector<int>{2}})
    {
      const StabilityReport alone = validator.checkStability(c, component);
      for (int i : component)
      {
        EXPECT_EQ(parts.jitter[i], alone.jitter[i]);
        EXPECT_EQ(parts.peak_jitter[i], alone.peak_jitter[i]);
        EXPECT_EQ(parts.settled_poses[i].position, alone.settled_poses[i].position);
      }
    }
    EXPECT_EQ(parts.total_peak_jitter, parts.peak_jitter[0] + parts.peak_jitter[1] + parts.peak_jitter[2]);
  }
}

TEST(StabilityMemoTest, WithoutMemoisingEveryCheckSettles)
{
  PhysicsValidator validator(twoComponents(), PhysicsParameters());
  StabilityMemo memo(validator, PhysicsParameters(), false, false);
  SearchResult counts;
  bool simulated = false;
  const StabilityReport first = memo.check({0, 0, 0}, SettleLimits(), &simulated, counts);
  EXPECT_TRUE(simulated);
  const StabilityReport second = memo.check({0, 0, 0}, SettleLimits(), &simulated, counts);
  EXPECT_TRUE(simulated);
  EXPECT_EQ(counts.component_simulations, 2u) << "one settle of the whole configuration each";
  EXPECT_EQ(counts.stability_cache_hits, 0u);
  EXPECT_EQ(memo.bytes(), 0u);
  expectSameReport(second, first);
  EXPECT_EQ(memo.unsettled({0, 0, 0}, SettleLimits()), std::vector<std::vector<int>>{std::vector<int>()});
}

TEST(StabilityMemoTest, ACutSettleIsNotRemembered)
{
  PhysicsValidator validator(hoveringCube(), PhysicsParameters());
  StabilityMemo memo(validator, PhysicsParameters(), false, true);
  SearchResult counts;
  bool simulated = false;
  SettleLimits cut;
  cut.stop = [] { return true; };
  EXPECT_TRUE(memo.check({0}, cut, &simulated, counts).cut);
  EXPECT_EQ(memo.bytes(), 0u);
  const StabilityReport report = memo.check({0}, SettleLimits(), &simulated, counts);
  EXPECT_TRUE(simulated) << "the cut settle must be run again";
  EXPECT_FALSE(report.cut);
  EXPECT_FALSE(report.stable);
  EXPECT_EQ(counts.stability_cache_hits, 0u);
}

TEST(StabilityMemoTest, AStopAtTheBoundAnswersOnlyAsLowOrLowerABound)
{
  PhysicsValidator validator(hoveringCube(), PhysicsParameters());
  StabilityMemo memo(validator, PhysicsParameters(), false, true);
  SearchResult counts;
  bool simulated = false;
  SettleLimits low;
  low.jitter_bound = 0.001;
  const StabilityReport stopped = memo.check({0}, low, &simulated, counts);
  EXPECT_TRUE(simulated);
  EXPECT_TRUE(stopped.bounded);
  EXPECT_FALSE(stopped.stable);
  EXPECT_GT(stopped.total_peak_jitter, low.jitter_bound) << "a lower bound of its jitter, above the bound";
  EXPECT_LT(stopped.total_peak_jitter, test::kHover);

  // The same bound, or a lower one: conclusive, from the memo.
  SettleLimits lower;
  lower.jitter_bound = 0.0005;
  for (const SettleLimits& limits : {low, lower})
  {
    const StabilityReport hit = memo.check({0}, limits, &simulated, counts);
    EXPECT_FALSE(simulated);
    EXPECT_TRUE(hit.bounded);
    EXPECT_EQ(hit.total_peak_jitter, stopped.total_peak_jitter);
  }
  EXPECT_EQ(counts.stability_cache_hits, 2u);
  EXPECT_TRUE(memo.unsettled({0}, lower).empty());

  // No bound: the stop says nothing of the verdict, so it must miss.
  EXPECT_EQ(memo.unsettled({0}, SettleLimits()).size(), 1u);
  const StabilityReport full = memo.check({0}, SettleLimits(), &simulated, counts);
  EXPECT_TRUE(simulated);
  EXPECT_FALSE(full.bounded);
  EXPECT_FALSE(full.stable);
  EXPECT_GT(full.total_peak_jitter, PhysicsParameters().jitter_threshold);
  EXPECT_EQ(counts.component_simulations, 2u);
}

TEST(StabilityMemoTest, AFullSettleReplacesAnAcceptanceAtRest)
{
  PhysicsValidator validator(test::columnScene(), PhysicsParameters());
  StabilityMemo memo(validator, PhysicsParameters(), true, true);
  SearchResult counts;
  bool simulated = false;
  const StabilityReport early = memo.check({0, 0, 0}, SettleLimits(), &simulated, counts);
  EXPECT_TRUE(early.stable);
  EXPECT_TRUE(early.early_stop) << "accepted at rest";
  memo.check({0, 0, 0}, SettleLimits(), &simulated, counts);
  EXPECT_FALSE(simulated);

  SettleLimits full_limits;
  full_limits.accept_at_rest = false;
  const StabilityReport full = memo.check({0, 0, 0}, full_limits, &simulated, counts, true);
  EXPECT_TRUE(simulated);
  EXPECT_TRUE(full.stable);
  EXPECT_FALSE(full.early_stop);
  expectSameReport(full, validator.checkStability({0, 0, 0}, {}, true, full_limits));

  // From now on the memo answers with the full settle.
  const StabilityReport after = memo.check({0, 0, 0}, SettleLimits(), &simulated, counts);
  EXPECT_FALSE(simulated);
  expectSameReport(after, full);
  memo.check({0, 0, 0}, full_limits, &simulated, counts, true);
  EXPECT_FALSE(simulated) << "a full settle is not asked for twice";
}

TEST(StabilityMemoTest, ALoneObjectOutOfReachFallsWithoutASettle)
{
  const PhysicsParameters physics;
  PhysicsValidator validator(hoveringCube(), physics);
  StabilityMemo memo(validator, physics, true, true);
  EXPECT_TRUE(memo.unsettled({0}, SettleLimits()).empty()) << "nothing to settle ahead";
  SearchResult counts;
  bool simulated = true;
  const StabilityReport report = memo.check({0}, SettleLimits(), &simulated, counts);
  EXPECT_FALSE(simulated);
  EXPECT_EQ(counts.free_fall_verdicts, 1u);
  EXPECT_EQ(counts.component_simulations, 0u);
  EXPECT_FALSE(report.stable);
  const StabilityReport settled = validator.checkStability({0}, {}, true);
  EXPECT_FALSE(settled.stable);
  EXPECT_NEAR(report.jitter[0], settled.jitter[0], 1e-9);
  EXPECT_NEAR(report.settled_poses[0].position.z(), test::kHalf + test::kHover - report.jitter[0], 1e-12);
}

TEST(StabilityMemoTest, UnsettledListsTheComponentsACheckWouldSimulate)
{
  PhysicsValidator validator(twoComponents(), PhysicsParameters());
  StabilityMemo memo(validator, PhysicsParameters(), false, true);
  const std::vector<std::vector<int>> both = memo.unsettled({0, 0, 0}, SettleLimits());
  ASSERT_EQ(both.size(), 2u);
  EXPECT_EQ(both[0], (std::vector<int>{0, 1}));
  EXPECT_EQ(both[1], (std::vector<int>{2}));
  SearchResult counts;
  bool simulated = false;
  memo.check({0, 0, 0}, SettleLimits(), &simulated, counts);
  EXPECT_TRUE(memo.unsettled({0, 0, 0}, SettleLimits()).empty());
  EXPECT_EQ(memo.unsettled({0, 0, 1}, SettleLimits()), (std::vector<std::vector<int>>{{2}}));
}

}  // namespace
}  // namespace core
}  // namespace physics_mapper
