/**
 * @file depth_search_test.cpp
 * @brief The search with the depth fit as its data term: `best_fit` picks the configuration the
 * image shows among several physically valid ones (seeded scenes, analytic noisy images),
 * min_depth_fit rejects as mismatch, and without a scorer best_fit is min_jitter.
 */
#include <gtest/gtest.h>

#include <random>

#include "depth/depth_test_images.h"
#include "physics_mapper/core/depth/depth_fit.h"
#include "physics_mapper/core/search/configuration_search.h"
#include "test_scenes.h"

namespace physics_mapper
{
namespace core
{
namespace
{
DepthCamera camera()
{
  return DepthCamera::lookAt(Eigen::Vector3d(1.1, -0.9, 1.0), Eigen::Vector3d(0.0, 0.0, 0.1), 160, 120, 1.1);
}

SearchParameters allConfigurations(Selection selection)
{
  SearchParameters p;
  p.time_budget_sec = 600.0;
  p.max_configurations = 0;
  p.selection = selection;
  return p;
}

/** The image of boxes at `poses` (20 cm cubes), noisy, 5 % missing. */
DepthImage observe(const std::vector<Pose>& poses, unsigned seed)
{
  std::vector<test::AnalyticShape> shapes;
  for (const Pose& p : poses)
  {
    test::AnalyticShape box;
    box.pose = p;
    box.size = Eigen::Vector3d::Constant(test::kCube);
    shapes.push_back(box);
  }
  DepthImage image = test::analyticImage(camera(), shapes);
  test::addNoise(&image, 0.003, 0.05, seed);
  return image;
}

TEST(DepthSearch, BestFitPicksTheConfigurationTheImageShows)
{
  // Two cubes, two resting hypotheses each, all four configurations valid (the hypotheses are
  // at least 30 cm apart); probabilities and the truth are drawn at random, and the image shows
  // the truth displaced by up to 1 cm and 3 degrees (hypotheses are estimates).
  const int kSeeds = 20;
  int correct = 0;
  int min_jitter_correct = 0;
  int decomposed = 0;
  for (int seed = 0; seed < kSeeds; ++seed)
  {
    std::mt19937 rng(1000 + seed);
    std::uniform_real_distribution<double> xy(-0.4, 0.4), yaw(-M_PI, M_PI), prob(0.2, 1.0), small(-1.0, 1.0);
    std::vector<Eigen::Vector2d> spots;
    while (spots.size() < 4)
    {
      const Eigen::Vector2d p(xy(rng), xy(rng));
      bool apart = true;
      for (const Eigen::Vector2d& q : spots)
        apart = apart && (p - q).norm() > 0.3;
      if (apart)
        spots.push_back(p);
    }
    Scene scene;
    for (int k = 0; k < 2; ++k)
    {
      std::vector<Hypothesis> hs;
      for (int h = 0; h < 2; ++h)
        hs.emplace_back(test::atYaw(spots[2 * k + h].x(), spots[2 * k + h].y(), test::kHalf, yaw(rng)), prob(rng));
      scene.objects.push_back(test::cubeObject("cube_" + std::to_string(k), hs));
    }
    const std::vector<int> truth = {static_cast<int>(rng() % 2), static_cast<int>(rng() % 2)};
    std::vector<Pose> shown;
    for (int k = 0; k < 2; ++k)
    {
      const Pose& h = scene.objects[k].hypotheses[truth[k]].pose;
      shown.push_back(
          Pose(h.position + Eigen::Vector3d(0.01 * small(rng), 0.01 * small(rng), 0.0),
               h.orientation * Eigen::Quaterniond(Eigen::AngleAxisd(0.05 * small(rng), Eigen::Vector3d::UnitZ()))));
    }
    const DepthFit fit(scene, camera(), observe(shown, seed));
    const SearchParameters search = allConfigurations(Selection::kBestFit);
    SearchHooks hooks;
    hooks.configuration_scorer = fit.scorer();
    const SearchResult r = ConfigurationSearch(scene, PhysicsParameters(), search, hooks).run();
    int valid = 0;
    for (const TraceEntry& e : r.trace)
    {
      valid += e.outcome == Outcome::kValid ? 1 : 0;
      if (e.outcome == Outcome::kValid)
      {
        EXPECT_GE(e.depth_fit, 0.0);
      }
    }
    EXPECT_EQ(valid, 4) << "seed " << seed << ": the scene should be ambiguous to physics";
    ASSERT_TRUE(r.valid);
    correct += r.selected == truth ? 1 : 0;
    EXPECT_GT(r.depth_fit, 0.0);
    // The cubes are apart, so the search scores each cluster alone; scoring whole
    // configurations (no decomposition) must choose the same.
    SearchParameters whole = search;
    whole.decompose = false;
    const SearchResult undivided = ConfigurationSearch(scene, PhysicsParameters(), whole, hooks).run();
    EXPECT_EQ(undivided.clusters, 1u);
    EXPECT_EQ(undivided.selected, r.selected) << "seed " << seed;
    EXPECT_NEAR(undivided.depth_fit, r.depth_fit, 1e-12);
    decomposed += r.clusters > 1 ? 1 : 0;

    const SearchResult physics_only =
        ConfigurationSearch(scene, PhysicsParameters(), allConfigurations(Selection::kMinJitter)).run();
    min_jitter_correct += physics_only.selected == truth ? 1 : 0;
  }
  EXPECT_GE(correct, (95 * kSeeds + 99) / 100) << correct << " of " << kSeeds;
  EXPECT_GT(decomposed, kSeeds / 2);  // the cluster path was exercised
  RecordProperty("best_fit_correct", correct);
  RecordProperty("min_jitter_correct", min_jitter_correct);
  // Physics alone cannot tell: min_jitter is right about as often as chance (1 in 4).
  EXPECT_LT(min_jitter_correct, kSeeds - 2);
}

TEST(DepthSearch, StackOrBesideIsDecidedByTheImage)
{
  // Cube b rests either on cube a or beside it: both valid; the image shows it beside.
  Scene scene;
  scene.objects.push_back(test::cubeObject("a", {Hypothesis(test::at(0.0, 0.0, test::kHalf), 1.0)}));
  scene.objects.push_back(test::cubeObject(
      "b", {Hypothesis(test::at(0.0, 0.0, 3 * test::kHalf), 0.9), Hypothesis(test::at(0.0, 0.35, test::kHalf), 0.1)}));
  const DepthFit fit(scene, camera(), observe({test::at(0.0, 0.0, test::kHalf), test::at(0.0, 0.35, test::kHalf)}, 7));
  SearchParameters search = allConfigurations(Selection::kBestFit);
  SearchHooks hooks;
  hooks.configuration_scorer = fit.scorer();
  for (Strategy strategy : {Strategy::kFast, Strategy::kPaper})
  {
    search.strategy = strategy;
    const SearchResult r = ConfigurationSearch(scene, PhysicsParameters(), search, hooks).run();
    ASSERT_TRUE(r.valid);
    EXPECT_EQ(r.selected, (std::vector<int>{0, 1})) << toString(strategy);
    ASSERT_EQ(r.trace.size(), 2u);
    EXPECT_EQ(r.trace[0].outcome, Outcome::kValid);  // the stack is valid too, but fits worse
    EXPECT_LT(r.trace[0].depth_fit, r.trace[1].depth_fit);
  }
  // Without the scorer the stack (more probable, both at rest) is chosen.
  const SearchResult plain =
      ConfigurationSearch(scene, PhysicsParameters(), allConfigurations(Selection::kBestFit)).run();
  const SearchResult jitter =
      ConfigurationSearch(scene, PhysicsParameters(), allConfigurations(Selection::kMinJitter)).run();
  EXPECT_EQ(plain.selected, jitter.selected);
  EXPECT_EQ(plain.jitter, jitter.jitter);
  EXPECT_EQ(plain.depth_fit, -1.0);
  EXPECT_EQ(plain.trace[0].depth_fit, -1.0);
}

TEST(DepthSearch, MinDepthFitRejectsAsMismatch)
{
  // The image shows cube b where neither hypothesis puts it: every configuration contradicts it.
  Scene scene;
  scene.objects.push_back(test::cubeObject("a", {Hypothesis(test::at(0.0, 0.0, test::kHalf), 1.0)}));
  scene.objects.push_back(test::cubeObject(
      "b", {Hypothesis(test::at(0.0, 0.0, 3 * test::kHalf), 0.9), Hypothesis(test::at(0.0, 0.35, test::kHalf), 0.1)}));
  const DepthFit fit(scene, camera(), observe({test::at(0.0, 0.0, test::kHalf), test::at(0.35, -0.1, test::kHalf)}, 8));
  for (Selection selection : {Selection::kBestFit, Selection::kMaxProbability, Selection::kMinJitter})
  {
    SearchParameters search = allConfigurations(selection);
    search.min_depth_fit = 0.8;
    SearchHooks hooks;
    hooks.configuration_scorer = fit.scorer();
    const SearchResult r = ConfigurationSearch(scene, PhysicsParameters(), search, hooks).run();
    EXPECT_FALSE(r.valid) << toString(selection);
    EXPECT_EQ(r.rejected_mismatch, 2u);
    for (const TraceEntry& e : r.trace)
    {
      EXPECT_EQ(e.outcome, Outcome::kMismatch);
      EXPECT_LT(e.depth_fit, 0.8);
      EXPECT_NE(e.detail.find("min_depth_fit"), std::string::npos) << e.detail;
    }
  }
  SearchParameters bad = allConfigurations(Selection::kBestFit);
  bad.min_depth_fit = 1.5;
  EXPECT_NE(bad.validate().find("min_depth_fit"), std::string::npos);
  Selection parsed;
  ASSERT_TRUE(parseSelection("best_fit", &parsed));
  EXPECT_EQ(parsed, Selection::kBestFit);
  EXPECT_EQ(toString(Selection::kBestFit), "best_fit");
}

}  // namespace
}  // namespace core
}  // namespace physics_mapper
