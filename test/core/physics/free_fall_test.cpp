/**
 * @file free_fall_test.cpp
 * @brief The free-fall verdict (no simulation) against the settle it replaces.
 */
#include "physics_mapper/core/physics/internal/free_fall.h"

#include <gtest/gtest.h>

#include <random>

#include "physics_mapper/core/search/configuration_search.h"
#include "test_scenes.h"

namespace physics_mapper
{
namespace core
{
namespace
{
Scene oneCube(double z, const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity())
{
  Scene scene;
  scene.objects.push_back(test::cubeObject("cube", {Hypothesis(Pose(Eigen::Vector3d(0, 0, z), q), 1.0)}, 0.1));
  return scene;
}

BoundingBox boxOf(const Scene& scene)
{
  return BoundingBox::of(scene.objects[0].model, scene.objects[0].hypotheses[0].pose);
}
}  // namespace

TEST(FreeFallTest, OnlyWhatHasNothingWithinReachFalls)
{
  const PhysicsParameters physics;  // threshold 2 cm: margin 2.1 cm
  double drop = 0.0;
  const Scene hovering = oneCube(0.05 + 0.05);
  EXPECT_TRUE(FreeFall(hovering, physics).falls(boxOf(hovering), &drop));
  EXPECT_GT(drop, physics.jitter_threshold);
  EXPECT_LT(drop, physics.jitter_threshold + 0.002) << "the first step past the threshold";
  const Scene resting = oneCube(0.05);
  EXPECT_FALSE(FreeFall(resting, physics).falls(boxOf(resting), &drop));
  const Scene near = oneCube(0.05 + 0.015);
  EXPECT_FALSE(FreeFall(near, physics).falls(boxOf(near), &drop)) << "within the margin of the ground";

  Scene on_block = oneCube(0.2 + 0.05 + 0.01);
  on_block.static_world.objects.push_back(test::holeBlock());
  on_block.static_world.objects.back().pose = test::at(0, 0, 0.1);
  EXPECT_FALSE(FreeFall(on_block, physics).falls(boxOf(on_block), &drop)) << "a static part within reach";

  PhysicsParameters short_settle;
  short_settle.settle_time_sec = 0.05;  // drops 13 mm in 25 steps: not rejected by the settle
  EXPECT_FALSE(FreeFall(hovering, short_settle).falls(boxOf(hovering), &drop));
  PhysicsParameters no_gravity;
  no_gravity.gravity = 0.0;
  if (no_gravity.validate().empty())
  {
    EXPECT_FALSE(FreeFall(hovering, no_gravity).falls(boxOf(hovering), &drop));
  }
}

TEST(FreeFallTest, TheSettleAgreesAndReportsTheSameJitter)
{
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> gap(0.0215, 0.3);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  const PhysicsParameters physics;
  int falls = 0;
  for (int k = 0; k < 100; ++k)
  {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(angle(rng), Eigen::Vector3d(1, 2, 3).normalized()));
    Scene scene = oneCube(0.0, q);
    const BoundingBox at_origin = boxOf(scene);
    scene.objects[0].hypotheses[0].pose.position.z() = -at_origin.min.z() + gap(rng);
    double drop = 0.0;
    if (!FreeFall(scene, physics).falls(boxOf(scene), &drop))
      continue;
    ++falls;
    PhysicsValidator validator(scene, physics);
    const StabilityReport full = validator.checkStability({0});
    const StabilityReport early = validator.checkStability({0}, {}, true);
    EXPECT_FALSE(full.stable) << k;
    EXPECT_FALSE(early.stable) << k;
    EXPECT_NEAR(early.jitter[0], drop, 1e-9) << k;
  }
  EXPECT_GT(falls, 90) << "every gap beyond the margin falls";
}

TEST(FreeFallTest, TheSearchKeepsTheFullSettlesVerdicts)
{
  // Singles with hypotheses up to 6 cm above their true pose: some fall without simulation.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> lift(0.0, 0.06);
  std::uniform_real_distribution<double> weight(0.1, 1.0);
  Scene scene;
  for (int i = 0; i < 4; ++i)
  {
    std::vector<Hypothesis> h;
    for (int m = 0; m < 5; ++m)
      h.emplace_back(test::at(0.5 * i, 0.0, 0.05 + (m == 0 ? 0.0 : lift(rng))), weight(rng));
    scene.objects.push_back(test::cubeObject("cube_" + std::to_string(i), h, 0.1));
  }
  SearchParameters fast;
  fast.time_budget_sec = 600.0;
  fast.max_configurations = 0;
  SearchParameters full = fast;
  full.early_verdicts = false;
  const SearchResult a = ConfigurationSearch(scene, PhysicsParameters(), fast).run();
  const SearchResult b = ConfigurationSearch(scene, PhysicsParameters(), full).run();
  EXPECT_GT(a.free_fall_verdicts, 0u);
  EXPECT_EQ(b.free_fall_verdicts, 0u) << "the full-settle search steps every settle";
  EXPECT_EQ(a.selected, b.selected);
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (std::size_t k = 0; k < a.trace.size(); ++k)
  {
    EXPECT_EQ(a.trace[k].ranks, b.trace[k].ranks) << k;
    EXPECT_EQ(a.trace[k].outcome, b.trace[k].outcome) << k;
  }
}

}  // namespace core
}  // namespace physics_mapper
