// Tests of the `fast` strategy's exact decomposition, memoised stability and early verdicts
// against the reference: exactness, not speed.
#include <gtest/gtest.h>

#include <random>

#include "physics_mapper/core/model/input_check.h"
#include "physics_mapper/core/search/configuration_search.h"
#include "physics_mapper/core/search/hypothesis_order.h"
#include "test_scenes.h"

namespace physics_mapper
{
namespace core
{
namespace
{
using test::at;

SearchParameters exhaustive(Strategy strategy, Selection selection)
{
  SearchParameters s;
  s.strategy = strategy;
  s.selection = selection;
  s.probability_threshold = 0.0;
  s.time_budget_sec = 600.0;
  s.max_configurations = 0;
  return s;
}

/** Groups of objects far apart: a 2-cube stack, a single cube and a pyramid's worth of noise.
 *  Each object has M noisy hypotheses around a resting pose, the true one among them. */
Scene multiClusterScene(unsigned seed, int hypotheses)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.012);
  std::uniform_real_distribution<double> weight(0.1, 1.0);
  const std::vector<Eigen::Vector3d> truth = {{0, 0, 0.1}, {0, 0, 0.3}, {1.5, 0, 0.1}, {0, 1.5, 0.1}};
  Scene scene;
  for (std::size_t i = 0; i < truth.size(); ++i)
  {
    std::vector<Hypothesis> h;
    const int true_slot = static_cast<int>(rng() % hypotheses);
    for (int k = 0; k < hypotheses; ++k)
    {
      Eigen::Vector3d p = truth[i];
      if (k != true_slot)
        p += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      h.emplace_back(Pose(p, Eigen::Quaterniond::Identity()), weight(rng));
    }
    scene.objects.push_back(test::cubeObject("cube_" + std::to_string(i), h));
  }
  return scene;
}

/** Brute force with the report's physics: every configuration, full settle of the whole scene. */
struct BruteForce
{
  bool any_valid = false;
  std::vector<int> most_probable;  ///< indices as given
  double min_jitter = std::numeric_limits<double>::infinity();
  std::vector<int> least_jitter;
  std::map<std::vector<int>, bool> valid;
  std::map<std::vector<int>, double> jitter;
};

BruteForce bruteForce(const Scene& scene)
{
  BruteForce out;
  PhysicsValidator validator(scene, PhysicsParameters());
  const HypothesisOrder order(validator.scene(), false);
  std::vector<int> counts;
  for (const SceneObject& o : scene.objects)
    counts.push_back(static_cast<int>(o.hypotheses.size()));
  double best_log = -std::numeric_limits<double>::infinity();
  for (const test::Ranks& ranks : test::allConfigurations(counts))
  {
    const std::vector<int> c = order.indices(ranks);
    bool ok = validator.checkVolumeSeparation(c, true).separated;
    double j = 0.0;
    if (ok)
    {
      const StabilityReport s = validator.checkStability(c);
      ok = s.stable;
      j = s.total_peak_jitter;
    }
    out.valid[c] = ok;
    out.jitter[c] = j;
    if (!ok)
      continue;
    out.any_valid = true;
    const double lp = order.logProbability(ranks);
    if (lp > best_log)
    {
      best_log = lp;
      out.most_probable = c;
    }
    if (j < out.min_jitter)
    {
      out.min_jitter = j;
      out.least_jitter = c;
    }
  }
  return out;
}

TEST(ClusterSearchTest, DecomposesFarApartGroupsIntoClusters)
{
  const Scene scene = multiClusterScene(1, 3);
  const SearchResult r =
      ConfigurationSearch(scene, PhysicsParameters(), exhaustive(Strategy::kFast, Selection::kMinJitter)).run();
  EXPECT_EQ(r.clusters, 3u);  // the stack, and two singles
  // Each cluster's configurations are listed with the ranks of the other objects at -1.
  for (const TraceEntry& e : r.trace)
  {
    int known = 0;
    for (int rank : e.ranks)
      known += rank >= 0 ? 1 : 0;
    EXPECT_EQ(known, e.cluster == 0 ? 2 : 1) << "cluster " << e.cluster;
  }
  // Exhaustive per cluster: 3^2 + 3 + 3 instead of 3^4.
  EXPECT_EQ(r.configurations_tested, 15u);
}

TEST(ClusterSearchTest, MaxProbabilityEqualsBruteForceOnMultiClusterScenes)
{
  for (unsigned seed = 1; seed <= 4; ++seed)
  {
    const Scene scene = multiClusterScene(seed, 3);
    const BruteForce reference = bruteForce(scene);
    const SearchResult r =
        ConfigurationSearch(scene, PhysicsParameters(), exhaustive(Strategy::kFast, Selection::kMaxProbability)).run();
    ASSERT_EQ(r.valid, reference.any_valid) << "seed " << seed;
    if (reference.any_valid)
    {
      EXPECT_EQ(r.selected, reference.most_probable) << "seed " << seed;
    }
  }
}

TEST(ClusterSearchTest, MinJitterEqualsBruteForceOnMultiClusterScenes)
{
  for (unsigned seed = 1; seed <= 4; ++seed)
  {
    const Scene scene = multiClusterScene(seed, 3);
    const BruteForce reference = bruteForce(scene);
    const SearchResult r =
        ConfigurationSearch(scene, PhysicsParameters(), exhaustive(Strategy::kFast, Selection::kMinJitter)).run();
    ASSERT_EQ(r.valid, reference.any_valid) << "seed " << seed;
    if (!reference.any_valid)
      continue;
    EXPECT_TRUE(reference.valid.at(r.selected)) << "seed " << seed << ": the choice is valid for the full settle";
    // Jitter adds up over clusters; the choice is the minimum up to the settles' sub-mm noise.
    EXPECT_NEAR(reference.jitter.at(r.selected), reference.min_jitter, 1e-3) << "seed " << seed;
  }
}

TEST(ClusterSearchTest, DecompositionOffGivesTheSameChoice)
{
  const Scene scene = multiClusterScene(2, 3);
  SearchParameters whole = exhaustive(Strategy::kFast, Selection::kMaxProbability);
  whole.decompose = false;
  const SearchResult a = ConfigurationSearch(scene, PhysicsParameters(), whole).run();
  const SearchResult b =
      ConfigurationSearch(scene, PhysicsParameters(), exhaustive(Strategy::kFast, Selection::kMaxProbability)).run();
  EXPECT_EQ(a.clusters, 1u);
  EXPECT_EQ(a.selected, b.selected);
  EXPECT_EQ(a.valid, b.valid);
  EXPECT_LT(b.configurations_tested, a.configurations_tested);
}

TEST(ClusterSearchTest, ThresholdIsSharedThroughTheOtherClustersRoots)
{
  // Two singles with probabilities 0.6 / 0.4 each. Globally p(C_11) = 0.36; with T = 0.3 only
  // the root is expanded. Per cluster, T_k = T / 0.6 = 0.5: again only each root is expanded.
  Scene scene = test::cubesScene({at(0, 0, 0.1), at(2, 0, 0.1)});
  for (SceneObject& o : scene.objects)
  {
    o.hypotheses[0].probability = 0.6;
    o.hypotheses.emplace_back(
        Pose(o.hypotheses[0].pose.position + Eigen::Vector3d(0, 0, 0.05), Eigen::Quaterniond::Identity()), 0.4);
  }
  SearchParameters s = exhaustive(Strategy::kFast, Selection::kMinJitter);
  s.probability_threshold = 0.3;
  const SearchResult r = ConfigurationSearch(scene, PhysicsParameters(), s).run();
  ASSERT_EQ(r.clusters, 2u);
  ASSERT_EQ(r.trace.size(), 4u);
  for (const TraceEntry& e : r.trace)
  {
    const int rank = e.ranks[e.cluster == 0 ? 0 : 1];
    EXPECT_EQ(e.expanded, rank == 0);
  }
  EXPECT_EQ(r.selected, (std::vector<int>{0, 0}));  // the hovering alternatives are unstable
}

TEST(ClusterSearchTest, UnchangedComponentIsSimulatedOnce)
{
  // One cluster: cube A rests; cube B has one hypothesis beside A (linking them) and four far
  // away. Whenever B is far, A's component is the same and its verdict comes from the memo.
  Scene scene = test::cubesScene({at(0, 0, 0.1), at(0.201, 0, 0.1)});
  for (int k = 1; k <= 4; ++k)
    scene.objects[1].hypotheses.emplace_back(at(0.201 + 0.3 * k, 0, 0.1), 1.0 - 0.1 * k);
  const SearchResult fast =
      ConfigurationSearch(scene, PhysicsParameters(), exhaustive(Strategy::kFast, Selection::kMinJitter)).run();
  const SearchResult paper =
      ConfigurationSearch(scene, PhysicsParameters(), exhaustive(Strategy::kPaper, Selection::kMinJitter)).run();
  EXPECT_EQ(fast.clusters, 1u);
  EXPECT_GE(fast.stability_cache_hits, 3u);
  ASSERT_EQ(fast.trace.size(), paper.trace.size());
  for (std::size_t k = 0; k < fast.trace.size(); ++k)
  {
    EXPECT_EQ(fast.trace[k].ranks, paper.trace[k].ranks);
    EXPECT_EQ(fast.trace[k].outcome, paper.trace[k].outcome);
  }
  EXPECT_EQ(fast.selected, paper.selected);
}

TEST(ClusterSearchTest, MemoOffSimulatesEveryComponent)
{
  Scene scene = test::cubesScene({at(0, 0, 0.1), at(0.201, 0, 0.1)});
  for (int k = 1; k <= 4; ++k)
    scene.objects[1].hypotheses.emplace_back(at(0.201 + 0.3 * k, 0, 0.1), 1.0 - 0.1 * k);
  SearchParameters s = exhaustive(Strategy::kFast, Selection::kMinJitter);
  s.memoise_stability = false;
  const SearchResult r = ConfigurationSearch(scene, PhysicsParameters(), s).run();
  EXPECT_EQ(r.stability_cache_hits, 0u);
}

TEST(EarlyVerdictTest, AgreesWithTheFullSettleOnTheReportsExamples)
{
  struct Example
  {
    const char* name;
    Scene scene;
    bool stable;
  };
  std::vector<Example> examples = {
      {"column", test::columnScene(), true},
      {"pyramid", test::pyramidScene(), true},
      {"hovering cube", test::cubesScene({at(0, 0, 0.1), at(0, 0, 0.3 + test::kHover)}), false},
      {"top cube off the pyramid's edge", test::cubesScene({at(-0.101, 0, 0.1), at(0.101, 0, 0.1), at(0.26, 0, 0.3)}),
       false},
      {"sphere on the slope",
       test::grooveScene(Eigen::Vector3d::Zero(), test::sphereOnGrooveFace(Eigen::Vector3d::Zero(), 0.1, 0.05)), false},
  };
  for (const Example& e : examples)
  {
    PhysicsValidator validator(e.scene, PhysicsParameters());
    const std::vector<int> c = test::firstHypotheses(e.scene);
    const StabilityReport full = validator.checkStability(c);
    const StabilityReport early = validator.checkStability(c, {}, true);
    EXPECT_EQ(full.stable, e.stable) << e.name;
    EXPECT_EQ(early.stable, full.stable) << e.name;
    EXPECT_TRUE(early.early_stop) << e.name;
    EXPECT_LT(early.steps, full.steps) << e.name;
    EXPECT_FALSE(full.early_stop) << e.name;
  }
}

TEST(EarlyVerdictTest, RejectIsExactBecauseTheVerdictUsesThePeakJitter)
{
  // A cube hovering 5 cm drops past the threshold: the full settle records that peak too.
  const Scene scene = test::cubesScene({at(0, 0, 0.1 + test::kHover)});
  PhysicsValidator validator(scene, PhysicsParameters());
  const StabilityReport full = validator.checkStability({0});
  ASSERT_EQ(full.peak_jitter.size(), 1u);
  EXPECT_GT(full.peak_jitter[0], validator.parameters().jitter_threshold);
  EXPECT_GE(full.peak_jitter[0], full.jitter[0] - 1e-12);
  EXPECT_FALSE(full.stable);
}

TEST(EarlyVerdictTest, SettleShorterThanTheMinimumRestTimeIsTheFullSettle)
{
  PhysicsParameters physics;
  physics.settle_time_sec = 0.04;  // below min_rest_time_sec (0.06): never accepted early
  EXPECT_EQ(physics.validate(), "");
  PhysicsValidator validator(test::columnScene(), physics);
  const StabilityReport early = validator.checkStability({0, 0, 0}, {}, true);
  const StabilityReport full = validator.checkStability({0, 0, 0});
  EXPECT_TRUE(early.stable);
  EXPECT_EQ(early.steps, full.steps);
  EXPECT_EQ(early.total_jitter, full.total_jitter);
}

TEST(EarlyVerdictTest, FullSettleStaysAvailable)
{
  const Scene scene = test::columnScene();
  SearchParameters s = exhaustive(Strategy::kFast, Selection::kMinJitter);
  s.early_verdicts = false;
  const SearchResult r = ConfigurationSearch(scene, PhysicsParameters(), s).run();
  SearchParameters p = exhaustive(Strategy::kPaper, Selection::kMinJitter);
  const SearchResult q = ConfigurationSearch(scene, PhysicsParameters(), p).run();
  EXPECT_TRUE(r.valid);
  EXPECT_EQ(r.jitter, q.jitter) << "same full settle, bit for bit";
  EXPECT_EQ(r.settled_poses[2].position, q.settled_poses[2].position);
}

TEST(EarlyVerdictTest, FastEqualsPaperOnTheReportsThreeCubeScenes)
{
  // The report's Fig. 4 set-up: 3 cubes, 5 noisy hypotheses each, T = 0.0002.
  for (const bool pyramid : {false, true})
    for (unsigned seed = 1; seed <= 3; ++seed)
    {
      std::mt19937 rng(seed);
      std::normal_distribution<double> noise(0.0, 0.01);
      std::uniform_real_distribution<double> weight(0.05, 1.0);
      const std::vector<Eigen::Vector3d> truth =
          pyramid ? std::vector<Eigen::Vector3d>{{-0.101, 0, 0.1}, {0.101, 0, 0.1}, {0, 0, 0.3}}
                  : std::vector<Eigen::Vector3d>{{0, 0, 0.1}, {0, 0, 0.3}, {0, 0, 0.5}};
      Scene scene;
      for (std::size_t i = 0; i < truth.size(); ++i)
      {
        std::vector<Hypothesis> h;
        for (int k = 0; k < 5; ++k)
          h.emplace_back(
              Pose(truth[i] + (k == 2 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(noise(rng), noise(rng), noise(rng))),
                   Eigen::Quaterniond::Identity()),
              weight(rng));
        scene.objects.push_back(test::cubeObject("cube_" + std::to_string(i), h));
      }
      SearchParameters f = exhaustive(Strategy::kFast, Selection::kMinJitter);
      f.probability_threshold = 0.0002;
      SearchParameters p = f;
      p.strategy = Strategy::kPaper;
      const SearchResult a = ConfigurationSearch(scene, PhysicsParameters(), f).run();
      const SearchResult b = ConfigurationSearch(scene, PhysicsParameters(), p).run();
      ASSERT_EQ(a.trace.size(), b.trace.size());
      for (std::size_t k = 0; k < a.trace.size(); ++k)
      {
        EXPECT_EQ(a.trace[k].ranks, b.trace[k].ranks);
        EXPECT_EQ(a.trace[k].outcome, b.trace[k].outcome) << "seed " << seed << " entry " << k;
        EXPECT_EQ(a.trace[k].expanded, b.trace[k].expanded);
      }
      EXPECT_EQ(a.selected, b.selected) << (pyramid ? "pyramid" : "stack") << " seed " << seed;
      EXPECT_LE(a.component_simulations, b.component_simulations + 4);
    }
}

}  // namespace
}  // namespace core
}  // namespace physics_mapper
