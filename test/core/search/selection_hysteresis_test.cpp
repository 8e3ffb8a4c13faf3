/**
 * @file selection_hysteresis_test.cpp
 * @brief SelectionHysteresis: the previous selection is kept when a valid configuration tested
 * has it, within the distance, jitter and probability margins, per cluster; confirmed by a
 * full settle.
 */
#include "physics_mapper/core/search/selection_hysteresis.h"

#include <gtest/gtest.h>

#include <vector>

#include "physics_mapper/core/physics/physics_validator.h"
#include "physics_mapper/core/search/configuration_search.h"
#include "test_scenes.h"

namespace physics_mapper
{
namespace core
{
namespace
{
using Poses = SelectionHysteresis::Poses;

/** A cube resting at x (most probable, least jitter) or hovering 3 mm at x + 0.5. */
SceneObject twoPlaces(const std::string& id, double x, double p_rest, double p_hover)
{
  return test::cubeObject(id, {Hypothesis(test::at(x, 0.0, test::kHalf), p_rest),
                               Hypothesis(test::at(x + 0.5, 0.0, test::kHalf + 0.003), p_hover)});
}

SearchResult search(const Scene& scene)
{
  SearchParameters parameters;
  parameters.time_budget_sec = 600.0;
  parameters.max_configurations = 0;
  return ConfigurationSearch(scene, PhysicsParameters(), parameters).run();
}

Scene oneCube(double p_rest = 0.6, double p_hover = 0.4)
{
  Scene scene;
  scene.objects.push_back(twoPlaces("cube", 0.0, p_rest, p_hover));
  return scene;
}

TEST(SelectionHysteresisTest, PoseDistanceAddsPositionAndRotation)
{
  EXPECT_NEAR(SelectionHysteresis::poseDistance(test::at(0, 0, 0), test::at(0.03, 0.04, 0)), 0.05, 1e-12);
  EXPECT_NEAR(SelectionHysteresis::poseDistance(test::at(0, 0, 0), test::atYaw(0, 0, 0, 0.2)), 0.02, 1e-9);
}

TEST(SelectionHysteresisTest, KeepsThePreviousPoseWhenItIsStillValid)
{
  const Scene scene = oneCube();
  SearchResult result = search(scene);
  ASSERT_TRUE(result.valid);
  ASSERT_EQ(result.selected, std::vector<int>{0});  // least jitter: resting on the ground
  const double chosen_jitter = result.jitter;

  // Previous map: the cube 1 cm from the hovering hypothesis (within 2 cm).
  const Poses previous = {{"cube", test::at(0.51, 0.0, test::kHalf)}};
  EXPECT_TRUE(SelectionHysteresis(SelectionHysteresis::Parameters())
                  .apply(scene, PhysicsParameters(), false, previous, &result));
  EXPECT_EQ(result.selected, std::vector<int>{1});
  EXPECT_EQ(result.selected_ranks, std::vector<int>{1});
  EXPECT_NEAR(result.poses[0].position.x(), 0.5, 1e-12);
  EXPECT_NEAR(result.probability, 0.4, 1e-12);
  // Confirmed by a full settle: it drops about 3 mm onto the ground.
  EXPECT_GT(result.jitter, chosen_jitter);
  EXPECT_NEAR(result.settled_poses[0].position.z(), test::kHalf, 0.002);
  EXPECT_NEAR(result.object_jitter[0], result.jitter, 1e-12);
  // The kept selection reports the jitter a selection is ranked by: its full settle's peaks.
  const StabilityReport settle = PhysicsValidator(scene, PhysicsParameters()).checkStability(result.selected);
  EXPECT_EQ(result.jitter, settle.total_peak_jitter);
}

TEST(SelectionHysteresisTest, KeepsTheChoiceWhenItIsThePreviousOrNothingIsNearIt)
{
  const Scene scene = oneCube();
  const SelectionHysteresis hysteresis{SelectionHysteresis::Parameters()};
  SearchResult result = search(scene);
  const SearchResult original = result;
  EXPECT_FALSE(
      hysteresis.apply(scene, PhysicsParameters(), false, {{"cube", test::at(0.005, 0, test::kHalf)}}, &result));
  EXPECT_EQ(result.selected, original.selected);
  EXPECT_FALSE(hysteresis.apply(scene, PhysicsParameters(), false, {{"cube", test::at(0.3, 0, test::kHalf)}}, &result));
  EXPECT_FALSE(hysteresis.apply(scene, PhysicsParameters(), false, {}, &result));
  EXPECT_FALSE(
      hysteresis.apply(scene, PhysicsParameters(), false, {{"other", test::at(0.5, 0, test::kHalf)}}, &result));
  EXPECT_EQ(result.selected, original.selected);
  EXPECT_EQ(result.jitter, original.jitter);
}

TEST(SelectionHysteresisTest, RespectsTheJitterAndProbabilityMargins)
{
  const Poses previous = {{"cube", test::at(0.5, 0.0, test::kHalf)}};
  {
    const Scene scene = oneCube();
    SearchResult result = search(scene);
    SelectionHysteresis::Parameters tight;
    tight.jitter_margin_m = 0.0005;  // the hovering cube jitters about 3 mm more
    EXPECT_FALSE(SelectionHysteresis(tight).apply(scene, PhysicsParameters(), false, previous, &result));
    EXPECT_EQ(result.selected, std::vector<int>{0});
  }
  {
    const Scene scene = oneCube(0.95, 0.05);  // 0.05 < 0.1 * 0.95
    SearchResult result = search(scene);
    EXPECT_FALSE(SelectionHysteresis(SelectionHysteresis::Parameters())
                     .apply(scene, PhysicsParameters(), false, previous, &result));
    SelectionHysteresis::Parameters lenient;
    lenient.probability_ratio = 0.05;
    EXPECT_TRUE(SelectionHysteresis(lenient).apply(scene, PhysicsParameters(), false, previous, &result));
    EXPECT_EQ(result.selected, std::vector<int>{1});
  }
}

TEST(SelectionHysteresisTest, DecidesPerClusterOfAFastSearch)
{
  Scene scene;
  scene.objects.push_back(twoPlaces("left", -2.0, 0.6, 0.4));
  scene.objects.push_back(twoPlaces("right", 2.0, 0.6, 0.4));
  SearchResult result = search(scene);
  ASSERT_EQ(result.clusters, 2u);
  ASSERT_EQ(result.selected, (std::vector<int>{0, 0}));
  // The previous map had `right` at its hovering place and `left` where it is chosen now.
  const Poses previous = {{"left", test::at(-2.0, 0.0, test::kHalf)}, {"right", test::at(2.5, 0.0, test::kHalf)}};
  EXPECT_TRUE(SelectionHysteresis(SelectionHysteresis::Parameters())
                  .apply(scene, PhysicsParameters(), false, previous, &result));
  EXPECT_EQ(result.selected, (std::vector<int>{0, 1}));
  EXPECT_NEAR(result.probability, 0.6 * 0.4, 1e-12);
  EXPECT_NEAR(result.poses[1].position.x(), 2.5, 1e-12);
}

TEST(SelectionHysteresisTest, ChangedComparesPosesWithinTheDistance)
{
  const SelectionHysteresis hysteresis{SelectionHysteresis::Parameters()};
  const Poses a = {{"cube", test::at(0, 0, 0)}};
  EXPECT_FALSE(hysteresis.changed(a, {{"cube", test::at(0.01, 0, 0)}}));
  EXPECT_TRUE(hysteresis.changed(a, {{"cube", test::at(0.06, 0, 0)}}));
  EXPECT_TRUE(hysteresis.changed(a, {{"cube", test::at(0, 0, 0)}, {"other", test::at(0, 0, 0)}}));
  EXPECT_TRUE(hysteresis.changed(a, {{"other", test::at(0, 0, 0)}}));
}

}  // namespace
}  // namespace core
}  // namespace physics_mapper
