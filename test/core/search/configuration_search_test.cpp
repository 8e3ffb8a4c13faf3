/**
 * @file configuration_search_test.cpp
 * @brief ConfigurationSearch (Algorithm 1) against brute force: trace order, threshold semantics,
 * anytime limits, selection policies, fast == paper, counts, fallbacks and bad input.
 */
#include "physics_mapper/core/search/configuration_search.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <set>

#include "physics_mapper/core/common/input_error.h"
#include "physics_mapper/core/search/hypothesis_order.h"
#include "test_scenes.h"

namespace physics_mapper
{
namespace core
{
namespace
{
using test::at;
using test::kCube;
using test::kHalf;
using test::kHover;
using test::kOverlap;
using test::Ranks;
using test::ReferenceOrder;

SearchParameters unlimited(Strategy strategy = Strategy::kFast, Selection selection = Selection::kMinJitter)
{
  SearchParameters p;
  p.time_budget_sec = 600.0;  // never the limit in these tests
  p.max_configurations = 0;
  p.strategy = strategy;
  p.selection = selection;
  // The first `fast`: the pair cache only, whose trace must equal `paper`'s bit for bit. The
  // later additions (cluster decomposition, which searches clusters apart and so lists their
  // configurations differently; memoised components and early verdicts, which agree with the
  // full settle on verdicts but not on jitter's last digits) are tested against brute force and
  // `paper` in cluster_search_test.cpp.
  p.decompose = false;
  p.memoise_stability = false;
  p.early_verdicts = false;
  p.jitter_bound = false;
  return p;
}

/** Algorithm 1 literally: the reference for the order tests. `fast` must give the same trace
 *  (docs/performance.md, "Pair cache"); that is tested against `paper` directly further down. */
const std::vector<Strategy> kReference{Strategy::kPaper};

SearchResult runSearch(const Scene& scene, const SearchParameters& search,
                       const PhysicsParameters& physics = PhysicsParameters())
{
  ConfigurationSearch s(scene, physics, search);
  return s.run();
}

std::vector<Ranks> traceRanks(const SearchResult& result)
{
  std::vector<Ranks> out;
  for (const auto& e : result.trace)
  {
    out.push_back(e.ranks);
  }
  return out;
}

/** @brief Random distinct probabilities, given in a shuffled (not sorted) order. */
std::vector<std::vector<double>> randomProbabilities(unsigned seed, const std::vector<int>& counts)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.05, 1.0);
  std::vector<std::vector<double>> p;
  for (int m : counts)
  {
    std::vector<double> object;
    for (int k = 0; k < m; ++k)
    {
      object.push_back(u(rng));
    }
    p.push_back(object);
  }
  return p;
}

/** @brief No two reachable configurations are within a relative 1e-9 of each other, and none
 *  is within 1e-9 of T: the reference order then does not depend on rounding. */
void assertNoNearTies(const ReferenceOrder& order, const std::set<Ranks>& configurations, double threshold)
{
  std::vector<double> p;
  for (const auto& c : configurations)
  {
    p.push_back(order.p(c));
    if (threshold > 0.0)
    {
      ASSERT_GT(std::abs(order.p(c) - threshold), 1e-9 * threshold) << "scene design: p(C) too close to T";
    }
  }
  std::sort(p.begin(), p.end());
  for (std::size_t k = 1; k < p.size(); ++k)
  {
    ASSERT_GT(p[k] - p[k - 1], 1e-9 * p[k]) << "scene design: near-tie in p(C)";
  }
}

/** @brief Counts are consistent with the trace (whatever the scene). */
void expectConsistentCounts(const SearchResult& r)
{
  EXPECT_EQ(r.configurations_tested, r.trace.size());
  std::size_t valid = 0, collision = 0, unstable = 0, simulated = 0;
  for (const auto& e : r.trace)
  {
    valid += e.outcome == Outcome::kValid;
    collision += e.outcome == Outcome::kCollision;
    unstable += e.outcome == Outcome::kUnstable;
    simulated += e.simulated;
    if (e.outcome == Outcome::kCollision)
    {
      EXPECT_FALSE(e.simulated) << "a collision is decided without physics";
    }
  }
  EXPECT_EQ(r.rejected_collision, collision);
  EXPECT_EQ(r.rejected_unstable, unstable);
  EXPECT_EQ(r.rejected_collision + r.rejected_unstable + valid, r.configurations_tested);
  EXPECT_EQ(r.configurations_simulated, simulated);
  EXPECT_EQ(r.valid, valid > 0);
  const std::vector<Ranks> taken = traceRanks(r);
  const std::set<Ranks> unique(taken.begin(), taken.end());
  EXPECT_EQ(unique.size(), r.trace.size()) << "a configuration was tested twice";
}

/** @brief Every trace entry's verdict matches the one PhysicsValidator gives directly. */
void expectTraceMatchesBruteForce(const SearchResult& r, const std::map<Ranks, test::Verdict>& verdicts,
                                  bool compare_jitter)
{
  for (const auto& e : r.trace)
  {
    const test::Verdict& v = verdicts.at(e.ranks);
    if (v.collision)
    {
      EXPECT_EQ(e.outcome, Outcome::kCollision);
    }
    else if (!v.stable)
    {
      EXPECT_EQ(e.outcome, Outcome::kUnstable);
    }
    else
    {
      EXPECT_EQ(e.outcome, Outcome::kValid);
      if (compare_jitter)
      {
        EXPECT_EQ(e.jitter, v.jitter) << "same scene, same configuration: bit-identical jitter";
      }
    }
  }
}

/**
 * @brief A small stacked instance with every kind of verdict: each cube of a 2- or 3-cube column
 * has hypotheses "rests", "drops a few mm" (valid, different jitters), "hovers 5 cm" (unstable),
 * "3 cm into what is below" (collision), in a seeded random order with random probabilities.
 */
Scene mixedColumnScene(unsigned seed, int objects, int hypotheses)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Scene scene;
  for (int i = 0; i < objects; ++i)
  {
    const double base = kHalf + i * kCube;
    std::vector<Hypothesis> h;
    for (int k = 0; k < hypotheses; ++k)
    {
      double z = base;
      double x = 0.0;
      switch (k % 4)
      {
        case 0:
          x = 0.02 * (u(rng) - 0.5);
          break;
        case 1:
          z += 0.003 + 0.01 * u(rng);
          break;
        case 2:
          z += kHover;
          break;
        default:
          z -= kOverlap;
          break;
      }
      h.emplace_back(at(x, 0.0, z), 0.05 + 0.95 * u(rng));
    }
    std::shuffle(h.begin(), h.end(), rng);
    scene.objects.push_back(test::cubeObject("cube_" + std::to_string(i), h));
  }
  return scene;
}

// ---------------------------------------------------------------------------------------------
// Trace order (Algorithm 1: DeleteMax of the max-priority queue)
// ---------------------------------------------------------------------------------------------

TEST(ConfigurationSearchTest, TraceOrderEqualsBruteForceSortOfAllConfigurations)
{
  const Scene scene = test::farApartScene(randomProbabilities(5, {4, 3, 5}));
  const ReferenceOrder order(scene);
  const std::set<Ranks> reachable = order.reachable(0.0);
  ASSERT_EQ(reachable.size(), 60u) << "T = 0: everything is reachable";
  ASSERT_NO_FATAL_FAILURE(assertNoNearTies(order, reachable, 0.0));
  for (Strategy strategy : kReference)
  {
    const SearchResult r = runSearch(scene, unlimited(strategy));
    EXPECT_EQ(traceRanks(r), order.sorted(reachable)) << toString(strategy);
    for (const auto& e : r.trace)
    {
      EXPECT_NEAR(e.probability, order.p(e.ranks), 1e-12 * order.p(e.ranks));
      EXPECT_NEAR(e.log_probability, std::log(order.p(e.ranks)), 1e-9);
      EXPECT_EQ(e.outcome, Outcome::kValid) << "objects far apart on the ground";
      EXPECT_TRUE(e.expanded);
    }
    expectConsistentCounts(r);
    EXPECT_FALSE(r.timed_out);
    EXPECT_FALSE(r.node_limit_reached);
    EXPECT_EQ(r.unexplored_probability, 0.0) << "the search finished";
  }
}

TEST(ConfigurationSearchTest, TraceOrderWithThresholdEqualsBruteForce)
{
  for (unsigned seed : {1u, 2u, 3u})
  {
    const Scene scene = test::farApartScene(randomProbabilities(seed, {5, 4, 4}));
    const ReferenceOrder order(scene);
    const double threshold = 0.3 * order.p({0, 0, 0});
    const std::set<Ranks> reachable = order.reachable(threshold);
    ASSERT_LT(reachable.size(), 80u) << "T must bound something for this test to mean anything";
    ASSERT_NO_FATAL_FAILURE(assertNoNearTies(order, reachable, threshold));
    for (Strategy strategy : kReference)
    {
      SearchParameters params = unlimited(strategy);
      params.probability_threshold = threshold;
      const SearchResult r = runSearch(scene, params);
      EXPECT_EQ(traceRanks(r), order.sorted(reachable)) << "seed " << seed << " " << toString(strategy);
      for (const auto& e : r.trace)
      {
        EXPECT_EQ(e.expanded, order.p(e.ranks) >= threshold) << "seed " << seed;
      }
      EXPECT_EQ(r.unexplored_probability, 0.0);
      expectConsistentCounts(r);
    }
  }
}

TEST(ConfigurationSearchTest, EqualProbabilitiesTieByRanksLexicographically)
{
  // All p = 1: every p(C) ties, so the order is that of the ranks.
  const Scene scene = test::farApartScene({{1, 1, 1}, {1, 1}, {1, 1, 1}});
  for (Strategy strategy : kReference)
  {
    const SearchResult r = runSearch(scene, unlimited(strategy));
    EXPECT_EQ(traceRanks(r), test::allConfigurations({3, 2, 3})) << toString(strategy);
  }
}

TEST(ConfigurationSearchTest, PermutedEqualProbabilitiesTieByRanksLexicographically)
{
  // Three objects with integer weights 4, 3, 2, 1 (used as given): products of small integers are
  // exact, so equal p(C) are real ties, e.g. 4*4*2 = 4*2*4 = 2*4*4 = 32 or 4*3*1 = 3*2*2 = 12.
  // Ties must come in rank order, whatever the rounding of the log sums.
  const std::vector<double> w{4, 3, 2, 1};
  const Scene scene = test::farApartScene({w, w, w});
  const ReferenceOrder order(scene);
  for (Strategy strategy : kReference)
  {
    const SearchResult r = runSearch(scene, unlimited(strategy));
    EXPECT_EQ(traceRanks(r), order.sorted(order.reachable(0.0))) << toString(strategy);
  }
}

TEST(ConfigurationSearchTest, EqualProductsOfDifferentWeightsTieByRanksLexicographically)
{
  // Weights 10, 6, 5, 3, 2, 1: exact integer products tie across different factors, e.g.
  // 10*3*1 = 6*5*1 = 30 or 10*6*1 = 10*3*2 = 6*5*2 = 60. These are ties too.
  const std::vector<double> w{10, 6, 5, 3, 2, 1};
  const Scene scene = test::farApartScene({w, w, w});
  const ReferenceOrder order(scene);
  const SearchResult r = runSearch(scene, unlimited(Strategy::kPaper));
  const std::vector<Ranks> expected = order.sorted(order.reachable(0.0));
  ASSERT_EQ(r.trace.size(), expected.size());
  int misplaced = 0;
  for (std::size_t k = 0; k < expected.size(); ++k)
  {
    if (r.trace[k].ranks != expected[k] && misplaced++ < 3)
    {
      ADD_FAILURE() << "entry " << k << ": ranks " << ::testing::PrintToString(r.trace[k].ranks) << " (p "
                    << order.p(r.trace[k].ranks) << "), expected " << ::testing::PrintToString(expected[k]) << " (p "
                    << order.p(expected[k]) << ")";
    }
  }
  EXPECT_EQ(misplaced, 0);
}

TEST(ConfigurationSearchTest, IndicesAsGivenAndRanksAreBothReported)
{
  // Hypotheses given in a non-sorted order: trace in ranks, selection in indices as given.
  const Scene scene = test::farApartScene({{0.1, 0.7, 0.2}, {0.3, 0.6}});
  SearchParameters params = unlimited(Strategy::kPaper, Selection::kMaxProbability);
  const SearchResult r = runSearch(scene, params);
  ASSERT_TRUE(r.valid);
  EXPECT_EQ(r.selected_ranks, (std::vector<int>{0, 0}));
  EXPECT_EQ(r.selected, (std::vector<int>{1, 1}));
  EXPECT_NEAR(r.probability, 0.7 * 0.6, 1e-12);
  ASSERT_EQ(r.poses.size(), 2u);
  EXPECT_EQ(r.poses[0].position, scene.objects[0].hypotheses[1].pose.position);
  EXPECT_EQ(r.poses[1].position, scene.objects[1].hypotheses[1].pose.position);
  ASSERT_EQ(r.object_jitter.size(), 2u);
  ASSERT_EQ(r.settled_poses.size(), 2u);
  EXPECT_NEAR(r.jitter, r.object_jitter[0] + r.object_jitter[1], 1e-12);
}

TEST(ConfigurationSearchTest, DifferentHypothesisCountsPerObject)
{
  const Scene scene = test::farApartScene({{1.0}, {0.5, 0.3, 0.2}, {0.6, 0.4}});
  const ReferenceOrder order(scene);
  for (Strategy strategy : kReference)
  {
    const SearchResult r = runSearch(scene, unlimited(strategy));
    EXPECT_EQ(traceRanks(r), order.sorted(order.reachable(0.0))) << toString(strategy);
    EXPECT_EQ(r.trace.size(), 6u);
    for (const auto& e : r.trace)
    {
      EXPECT_EQ(e.ranks[0], 0) << "an object with M = 1 never changes";
    }
  }
}

TEST(ConfigurationSearchTest, ProbabilitiesAreUsedAsGivenOrNormalised)
{
  const Scene scene = test::farApartScene({{2.0, 6.0}, {1.0, 1.0, 2.0}});
  SearchParameters params = unlimited(Strategy::kPaper);
  const SearchResult raw = runSearch(scene, params);
  EXPECT_NEAR(raw.trace.front().probability, 12.0, 1e-9) << "particle weights need not sum to one";
  params.normalise_probabilities = true;
  const SearchResult normalised = runSearch(scene, params);
  EXPECT_NEAR(normalised.trace.front().probability, 0.75 * 0.5, 1e-12);
  const ReferenceOrder order(scene, true);
  for (const auto& e : normalised.trace)
  {
    EXPECT_NEAR(e.probability, order.p(e.ranks), 1e-12);
  }
  EXPECT_EQ(traceRanks(raw), traceRanks(normalised)) << "normalising per object keeps the order";
}

TEST(ConfigurationSearchTest, LongProductsAreOrderedInLogSpace)
{
  // 60 objects with p about 1e-7: p(C) underflows to 0 but the order must survive. Every
  // configuration collides (each cube is 1 m below the ground), so no physics runs.
  std::vector<std::vector<double>> p(60, std::vector<double>{1e-7, 4e-8, 2e-8});
  for (int i = 0; i < 60; ++i)
  {
    p[i][1] *= 1.0 + 0.01 * i;  // distinct second ranks
  }
  Scene scene = test::farApartScene(p);
  for (auto& o : scene.objects)
  {
    for (auto& h : o.hypotheses)
    {
      h.pose.position.z() = -1.0;
    }
  }
  SearchParameters params = unlimited(Strategy::kPaper);
  params.max_configurations = 40;
  const SearchResult r = runSearch(scene, params);
  ASSERT_EQ(r.trace.size(), 40u);
  EXPECT_NEAR(r.trace[0].log_probability, 60 * std::log(1e-7), 1e-6);
  for (std::size_t k = 1; k < r.trace.size(); ++k)
  {
    EXPECT_TRUE(std::isfinite(r.trace[k].log_probability));
    EXPECT_LT(r.trace[k].log_probability, r.trace[k - 1].log_probability);
  }
  // After the root: the children, best second rank first (object 59 has the largest).
  for (int k = 1; k <= 20; ++k)
  {
    Ranks expected(60, 0);
    expected[60 - k] = 1;
    EXPECT_EQ(r.trace[k].ranks, expected) << k;
  }
  EXPECT_FALSE(r.valid);
}

// ---------------------------------------------------------------------------------------------
// Threshold semantics (bounded nodes)
// ---------------------------------------------------------------------------------------------

TEST(ConfigurationSearchTest, BoundedConfigurationsAreTestedButNotExpanded)
{
  // p0 = {0.9, 0.3, 0.2}, p1 = {0.8, 0.5, 0.1}, T = 0.3:
  //   (0,0) 0.72 expanded -> (1,0) 0.24 bounded, (0,1) 0.45 expanded -> (1,1) 0.15, (0,2) 0.09.
  // (2,0) is a child of the bounded (1,0) only: never queued. (1,1) is a child of the bounded
  // (1,0) too, but also of the expanded (0,1): it is tested.
  const Scene scene = test::farApartScene({{0.3, 0.9, 0.2}, {0.1, 0.8, 0.5}});
  for (Strategy strategy : kReference)
  {
    SearchParameters params = unlimited(strategy);
    params.probability_threshold = 0.3;
    const SearchResult r = runSearch(scene, params);
    const std::vector<Ranks> expected{{0, 0}, {0, 1}, {1, 0}, {1, 1}, {0, 2}};
    EXPECT_EQ(traceRanks(r), expected) << toString(strategy);
    ASSERT_EQ(r.trace.size(), 5u);
    const std::vector<bool> expanded{true, true, false, false, false};
    for (std::size_t k = 0; k < r.trace.size(); ++k)
    {
      EXPECT_EQ(r.trace[k].expanded, expanded[k]) << k;
      EXPECT_EQ(r.trace[k].outcome, Outcome::kValid) << "bounded nodes are tested too";
    }
    EXPECT_EQ(r.unexplored_probability, 0.0);
  }
}

TEST(ConfigurationSearchTest, ConfigurationAtExactlyTheThresholdIsExpanded)
{
  // Algorithm 1: "if p(v) >= T then Add(V, Children(v))". Powers of two make p(C) == T exact.
  const Scene scene = test::farApartScene({{0.5, 0.25, 0.125, 0.0625}});
  for (Strategy strategy : {Strategy::kPaper, Strategy::kFast})
  {
    SearchParameters params = unlimited(strategy);
    params.probability_threshold = 0.25;
    const SearchResult r = runSearch(scene, params);
    ASSERT_EQ(r.trace.size(), 3u) << toString(strategy);
    EXPECT_TRUE(r.trace[0].expanded);
    EXPECT_TRUE(r.trace[1].expanded) << "p == T is expanded";
    EXPECT_FALSE(r.trace[2].expanded);
  }
}

TEST(ConfigurationSearchTest, ThresholdAboveTheRootTestsOnlyTheRoot)
{
  const Scene scene = test::farApartScene({{0.5, 0.4}, {0.5, 0.4}});
  SearchParameters params = unlimited(Strategy::kPaper);
  params.probability_threshold = 0.5;  // p(root) = 0.25 < T
  const SearchResult r = runSearch(scene, params);
  ASSERT_EQ(r.trace.size(), 1u);
  EXPECT_FALSE(r.trace[0].expanded);
  EXPECT_TRUE(r.valid);
  EXPECT_EQ(r.unexplored_probability, 0.0);
}

TEST(ConfigurationSearchTest, Fig4StackedCubesWithFiveHypothesesAndT00002)
{
  // The report's Fig. 4: three stacked 20 cm cubes, 5 hypotheses each, T = 0.0002.
  const Scene scene = test::randomColumnScene(4, 3, 5);
  // Particle-filter-like weights, given in the (unsorted) order of the scene.
  const std::vector<std::vector<double>> weights{
      {0.021, 0.081, 0.047, 0.033, 0.062}, {0.069, 0.029, 0.077, 0.041, 0.019}, {0.052, 0.093, 0.024, 0.058, 0.037}};
  Scene weighted = scene;
  for (int i = 0; i < 3; ++i)
  {
    for (int k = 0; k < 5; ++k)
    {
      weighted.objects[i].hypotheses[k].probability = weights[i][k];
    }
  }
  const double threshold = 0.0002;
  const ReferenceOrder order(weighted);
  const std::set<Ranks> reachable = order.reachable(threshold);
  ASSERT_NO_FATAL_FAILURE(assertNoNearTies(order, reachable, threshold));
  ASSERT_LT(reachable.size(), 125u);
  SearchParameters params = unlimited(Strategy::kPaper);
  params.probability_threshold = threshold;
  const SearchResult r = runSearch(weighted, params);
  ASSERT_FALSE(r.trace.empty());
  for (std::size_t k = 1; k < r.trace.size(); ++k)
  {
    EXPECT_LE(r.trace[k].probability, r.trace[k - 1].probability) << "non-increasing at " << k;
  }
  bool some_bounded = false;
  for (const auto& e : r.trace)
  {
    EXPECT_EQ(e.expanded, e.probability >= threshold) << "bounded nodes are not expanded";
    some_bounded = some_bounded || !e.expanded;
  }
  EXPECT_TRUE(some_bounded);
  EXPECT_EQ(traceRanks(r), order.sorted(reachable));
  expectConsistentCounts(r);
  // The report's choice: the least jitter among the valid configurations of the tree.
  double least = std::numeric_limits<double>::infinity();
  for (const auto& e : r.trace)
  {
    if (e.outcome == Outcome::kValid)
    {
      least = std::min(least, e.jitter);
    }
  }
  if (r.valid)
  {
    EXPECT_EQ(r.jitter, least);
  }
  else
  {
    EXPECT_TRUE(std::isinf(least));
  }
}

// ---------------------------------------------------------------------------------------------
// Anytime: node limit and time budget
// ---------------------------------------------------------------------------------------------

TEST(ConfigurationSearchTest, NodeLimitGivesExactlyThatManyEntries)
{
  const Scene scene = test::farApartScene(randomProbabilities(9, {4, 4, 4}));
  const ReferenceOrder order(scene);
  ASSERT_NO_FATAL_FAILURE(assertNoNearTies(order, order.reachable(0.0), 0.0));
  const std::vector<Ranks> full = order.sorted(order.reachable(0.0));
  for (Strategy strategy : {Strategy::kPaper, Strategy::kFast})
    for (std::size_t limit : {1u, 2u, 7u, 20u})
    {
      SCOPED_TRACE(toString(strategy) + " limit " + std::to_string(limit));
      SearchParameters params = unlimited(strategy);
      params.max_configurations = limit;
      const SearchResult r = runSearch(scene, params);
      EXPECT_EQ(r.trace.size(), limit);
      if (r.trace.size() != limit)
      {
        continue;
      }
      EXPECT_TRUE(r.node_limit_reached);
      EXPECT_FALSE(r.timed_out);
      EXPECT_EQ(traceRanks(r), std::vector<Ranks>(full.begin(), full.begin() + limit)) << "the best first";
      // What is left in the queue: the root and the children of expanded entries, not tested.
      std::set<Ranks> queued{Ranks(3, 0)};
      for (const auto& e : r.trace)
      {
        for (const auto& child : order.children(e.ranks))
        {
          queued.insert(child);
        }
      }
      double left = 0.0;
      const std::vector<Ranks> taken = traceRanks(r);
      const std::set<Ranks> tested(taken.begin(), taken.end());
      for (const auto& c : queued)
      {
        if (!tested.count(c))
        {
          left += order.p(c);
        }
      }
      EXPECT_GT(r.unexplored_probability, 0.0);
      EXPECT_NEAR(r.unexplored_probability, left, 1e-9 * left) << "limit " << limit;
      expectConsistentCounts(r);
    }
}

TEST(ConfigurationSearchTest, TinyTimeBudgetStopsABigSearchEarly)
{
  // 6 stacked cubes with 8 hypotheses each: 262144 configurations, most needing physics.
  const Scene scene = test::randomColumnScene(17, 6, 8);
  SearchParameters params = unlimited();
  params.time_budget_sec = 1e-3;
  const SearchResult r = runSearch(scene, params);
  EXPECT_TRUE(r.timed_out);
  EXPECT_FALSE(r.node_limit_reached);
  // The budget is hard: even the root may be left untested (its settle cut, or a loaded machine
  // spending the budget before it), and the result then says so.
  EXPECT_TRUE(r.trace.size() >= 1u || !r.unchecked.empty()) << r.unchecked;
  EXPECT_LT(static_cast<double>(r.trace.size()), 0.01 * scene.configurationCount());
  EXPECT_GT(r.unexplored_probability, 0.0);
  expectConsistentCounts(r);
  EXPECT_FALSE(r.selected.empty()) << "anytime: a selection (or fallback) is always returned";
}

TEST(ConfigurationSearchTest, ZeroNodeLimitMeansNoLimit)
{
  const Scene scene = test::farApartScene({{0.5, 0.3, 0.2}, {0.6, 0.4}, {0.7, 0.2, 0.1}});
  const SearchResult r = runSearch(scene, unlimited(Strategy::kPaper));
  EXPECT_EQ(r.trace.size(), 18u);
  EXPECT_FALSE(r.node_limit_reached);
  EXPECT_EQ(r.unexplored_probability, 0.0);
}

// ---------------------------------------------------------------------------------------------
// Selection policies against brute-force enumeration through PhysicsValidator
// ---------------------------------------------------------------------------------------------

struct SmallInstance
{
  unsigned seed;
  int objects;
  int hypotheses;
};

const std::vector<SmallInstance> kSmallInstances{{1, 2, 4}, {2, 3, 3}, {3, 3, 4}, {4, 2, 3}, {5, 3, 4}};

/** @brief Brute force over every configuration through PhysicsValidator, then both strategies:
 *  min_jitter must select the least total jitter found (Algorithm 1, "Jitter(S) > Jitter(v)"). */
void expectMinJitterIsTheTrueMinimum(const Scene& scene, const std::string& what, bool require_mix)
{
  const ReferenceOrder order(scene);
  const auto verdicts = test::bruteForce(scene, PhysicsParameters(), order);
  double least = std::numeric_limits<double>::infinity();
  int valid = 0, collisions = 0, unstable = 0;
  for (const auto& v : verdicts)
  {
    valid += v.second.valid();
    collisions += v.second.collision;
    unstable += !v.second.collision && !v.second.stable;
    if (v.second.valid())
    {
      least = std::min(least, v.second.jitter);
    }
  }
  if (require_mix)
  {
    ASSERT_GT(valid, 1) << "scene design, " << what;
    ASSERT_GT(collisions, 0) << "scene design, " << what;
    ASSERT_GT(unstable, 0) << "scene design, " << what;
  }
  for (Strategy strategy : {Strategy::kPaper, Strategy::kFast})
  {
    SCOPED_TRACE(what + " " + toString(strategy));
    const SearchResult r = runSearch(scene, unlimited(strategy));
    EXPECT_EQ(r.valid, valid > 0);
    EXPECT_EQ(r.fallback, valid == 0);
    EXPECT_EQ(r.trace.size(), verdicts.size()) << "T = 0, no limits: everything is tested";
    if (valid > 0)
    {
      EXPECT_EQ(r.jitter, least);
      EXPECT_EQ(verdicts.at(r.selected_ranks).jitter, least);
      EXPECT_TRUE(verdicts.at(r.selected_ranks).valid());
    }
    EXPECT_EQ(r.selected, order.indices(r.selected_ranks));
    expectTraceMatchesBruteForce(r, verdicts, strategy == Strategy::kPaper);
    expectConsistentCounts(r);
  }
}

TEST(ConfigurationSearchTest, MinJitterPicksTheTrueMinimum)
{
  for (const SmallInstance& instance : kSmallInstances)
  {
    expectMinJitterIsTheTrueMinimum(mixedColumnScene(instance.seed, instance.objects, instance.hypotheses),
                                    "mixed column seed " + std::to_string(instance.seed), true);
  }
}

TEST(ConfigurationSearchTest, MinJitterPicksTheTrueMinimumOnRandomStacks)
{
  for (unsigned seed = 100; seed < 110; ++seed)
  {
    expectMinJitterIsTheTrueMinimum(test::randomColumnScene(seed, 3, 4), "random stack seed " + std::to_string(seed),
                                    false);
  }
}

TEST(ConfigurationSearchTest, MaxProbabilityPicksTheMostProbableValidConfiguration)
{
  for (const SmallInstance& instance : kSmallInstances)
  {
    const Scene scene = mixedColumnScene(instance.seed, instance.objects, instance.hypotheses);
    const ReferenceOrder order(scene);
    const auto verdicts = test::bruteForce(scene, PhysicsParameters(), order);
    Ranks best;
    for (const auto& v : verdicts)
    {
      if (v.second.valid() && (best.empty() || order.p(v.first) > order.p(best)))
      {
        best = v.first;
      }
    }
    ASSERT_FALSE(best.empty());
    for (Strategy strategy : {Strategy::kFast, Strategy::kPaper})
    {
      const SearchResult r = runSearch(scene, unlimited(strategy, Selection::kMaxProbability));
      ASSERT_TRUE(r.valid);
      EXPECT_EQ(r.selected_ranks, best) << "seed " << instance.seed;
      EXPECT_EQ(r.selected, order.indices(best));
      EXPECT_NEAR(r.probability, order.p(best), 1e-12 * order.p(best));
      ASSERT_FALSE(r.trace.empty());
      EXPECT_EQ(r.trace.back().ranks, best) << "it may stop at the first valid configuration";
      for (std::size_t k = 0; k + 1 < r.trace.size(); ++k)
      {
        EXPECT_NE(r.trace[k].outcome, Outcome::kValid) << "an earlier valid one would be more probable";
      }
      expectTraceMatchesBruteForce(r, verdicts, strategy == Strategy::kPaper);
      expectConsistentCounts(r);
    }
  }
}

TEST(ConfigurationSearchTest, SelectedPosesAreTheHypothesesAndTheirFullSettle)
{
  // The selection's jitter and settled poses are those of the stability test of Sec. III-B.2
  // (settle_time_sec under gravity), bit for bit, whichever strategy chose it.
  std::vector<std::pair<std::string, Scene>> scenes{{"column", test::columnScene()},
                                                    {"pyramid", test::pyramidScene()},
                                                    {"mixed 3", mixedColumnScene(3, 3, 4)},
                                                    {"mixed 4", mixedColumnScene(4, 2, 3)}};
  Scene dropped = test::columnScene();
  dropped.objects[2].hypotheses[0].pose.position.z() += 0.008;  // valid after an 8 mm drop
  scenes.emplace_back("dropped", dropped);
  for (const auto& named : scenes)
  {
    for (Strategy strategy : {Strategy::kPaper, Strategy::kFast})
    {
      SCOPED_TRACE(named.first + " " + toString(strategy));
      const Scene& scene = named.second;
      const SearchResult r = runSearch(scene, unlimited(strategy));
      ASSERT_TRUE(r.valid);
      PhysicsValidator validator(scene, PhysicsParameters());
      const StabilityReport full = validator.checkStability(r.selected);
      const std::size_t n = scene.objects.size();
      ASSERT_EQ(r.poses.size(), n);
      ASSERT_EQ(r.settled_poses.size(), n);
      ASSERT_EQ(r.object_jitter.size(), n);
      for (std::size_t i = 0; i < n; ++i)
      {
        EXPECT_EQ(r.poses[i].position, validator.scene().objects[i].hypotheses[r.selected[i]].pose.position);
        EXPECT_EQ(r.settled_poses[i].position, full.settled_poses[i].position) << "object " << i;
        EXPECT_EQ(r.object_jitter[i], full.peak_jitter[i]) << "object " << i;
      }
      EXPECT_EQ(r.jitter, full.total_peak_jitter);
      const ReferenceOrder order(scene);
      EXPECT_NEAR(r.probability, order.p(r.selected_ranks), 1e-12 * order.p(r.selected_ranks));
    }
  }
}

// ---------------------------------------------------------------------------------------------
// fast == paper
// ---------------------------------------------------------------------------------------------

void expectSameSearch(const SearchResult& a, const SearchResult& b, const std::string& what, bool compare_detail)
{
  EXPECT_EQ(a.valid, b.valid) << what;
  EXPECT_EQ(a.fallback, b.fallback) << what;
  EXPECT_EQ(a.selected, b.selected) << what;
  EXPECT_EQ(a.selected_ranks, b.selected_ranks) << what;
  EXPECT_EQ(a.jitter, b.jitter) << what;
  ASSERT_EQ(a.trace.size(), b.trace.size()) << what;
  for (std::size_t k = 0; k < a.trace.size(); ++k)
  {
    EXPECT_EQ(a.trace[k].ranks, b.trace[k].ranks) << what << " entry " << k;
    EXPECT_EQ(a.trace[k].outcome, b.trace[k].outcome) << what << " entry " << k;
    if (compare_detail)
    {
      EXPECT_EQ(a.trace[k].detail, b.trace[k].detail) << what << " entry " << k;
    }
    EXPECT_EQ(a.trace[k].expanded, b.trace[k].expanded) << what << " entry " << k;
    EXPECT_EQ(a.trace[k].probability, b.trace[k].probability) << what << " entry " << k;
  }
  EXPECT_EQ(a.rejected_collision, b.rejected_collision) << what;
  EXPECT_EQ(a.rejected_unstable, b.rejected_unstable) << what;
  EXPECT_EQ(a.node_limit_reached, b.node_limit_reached) << what;
  EXPECT_NEAR(a.unexplored_probability, b.unexplored_probability, 1e-12 + 1e-9 * a.unexplored_probability) << what;
}

TEST(ConfigurationSearchTest, FastEqualsPaperOnRandomScenes)
{
  // Same choice, verdicts and trace order (the pair cache alone) on 30 seeded random stacks of 3 cubes.
  for (unsigned seed = 100; seed < 130; ++seed)
  {
    const Scene scene = test::randomColumnScene(seed, 3, 4);
    for (double threshold : {0.0, 0.1})
    {
      if (threshold > 0.0 && seed >= 105)
      {
        continue;
      }
      SearchParameters paper = unlimited(Strategy::kPaper);
      paper.probability_threshold = threshold;
      SearchParameters fast = paper;
      fast.strategy = Strategy::kFast;
      const SearchResult p = runSearch(scene, paper);
      const SearchResult f = runSearch(scene, fast);
      const std::string what = "seed " + std::to_string(seed) + " T " + std::to_string(threshold);
      expectSameSearch(p, f, what, false);
      EXPECT_EQ(p.cache_hits, 0u) << "paper runs every test afresh";
      EXPECT_LE(f.collision_tests, p.collision_tests) << what;
      expectConsistentCounts(p);
      expectConsistentCounts(f);
    }
  }
}

TEST(ConfigurationSearchTest, FastAndPaperTraceDetailsAgree)
{
  // The trace text (collision pair and depth, jitter) is the same whichever strategy ran.
  for (unsigned seed : {11u, 12u, 13u})
  {
    const Scene scene = test::randomColumnScene(seed, 3, 4);
    const SearchResult p = runSearch(scene, unlimited(Strategy::kPaper));
    const SearchResult f = runSearch(scene, unlimited(Strategy::kFast));
    ASSERT_EQ(p.trace.size(), f.trace.size());
    int differing = 0;
    for (std::size_t k = 0; k < p.trace.size(); ++k)
    {
      if (p.trace[k].detail != f.trace[k].detail)
      {
        if (differing++ < 3)
        {
          ADD_FAILURE() << "seed " << seed << " entry " << k << ": paper '" << p.trace[k].detail << "', fast '"
                        << f.trace[k].detail << "'";
        }
      }
    }
    EXPECT_EQ(differing, 0) << "seed " << seed << ": entries whose detail differs";
  }
}

TEST(ConfigurationSearchTest, FastTraceEqualsPaperOnIndependentObjects)
{
  // Objects far apart never interact; the trace must still be Algorithm 1's (one configuration
  // of all objects per entry, in p(C) order), as for `paper`.
  const Scene scene = test::farApartScene(randomProbabilities(5, {4, 3, 5}));
  for (double threshold : {0.0, 0.05})
  {
    SearchParameters paper = unlimited(Strategy::kPaper);
    paper.probability_threshold = threshold;
    SearchParameters fast = paper;
    fast.strategy = Strategy::kFast;
    expectSameSearch(runSearch(scene, paper), runSearch(scene, fast), "T " + std::to_string(threshold), true);
  }
}

TEST(ConfigurationSearchTest, FastAndPaperAgreeUnderAThresholdOnIndependentObjects)
{
  // Two cubes 2 m apart, each hypothesis 0 hovering 5 cm (p 0.6), hypothesis 1 resting (p 0.4).
  // T = 0.3: the root (0.36) is expanded, (1,0) and (0,1) (0.24) are tested but bounded, so
  // (1,1) (0.16), the only valid configuration, is never reached (Algorithm 1): no valid
  // configuration. A search that pieces (1,1) together from per-object results answers a
  // question Algorithm 1 did not ask.
  Scene scene;
  scene.objects.push_back(
      test::cubeObject("left", {Hypothesis(at(0, 0, kHalf + kHover), 0.6), Hypothesis(at(0, 0, kHalf), 0.4)}));
  scene.objects.push_back(
      test::cubeObject("right", {Hypothesis(at(2, 0, kHalf + kHover), 0.6), Hypothesis(at(2, 0, kHalf), 0.4)}));
  for (Strategy strategy : {Strategy::kPaper, Strategy::kFast})
  {
    SCOPED_TRACE(toString(strategy));
    SearchParameters params = unlimited(strategy);
    params.probability_threshold = 0.3;
    const SearchResult r = runSearch(scene, params);
    EXPECT_FALSE(r.valid);
    EXPECT_TRUE(r.fallback);
    EXPECT_EQ(r.trace.size(), 3u);
    EXPECT_EQ(r.rejected_unstable, 3u);
    EXPECT_EQ(r.selected, (std::vector<int>{0, 0})) << "fallback: the most probable collision-free one";
  }
}

TEST(ConfigurationSearchTest, FastEqualsPaperUnderANodeLimitAndMaxProbability)
{
  for (unsigned seed : {21u, 22u, 23u})
  {
    const Scene scene = test::randomColumnScene(seed, 3, 5);
    SearchParameters paper = unlimited(Strategy::kPaper);
    paper.max_configurations = 30;
    SearchParameters fast = paper;
    fast.strategy = Strategy::kFast;
    expectSameSearch(runSearch(scene, paper), runSearch(scene, fast), "limit, seed " + std::to_string(seed), false);
    paper.max_configurations = 0;
    paper.selection = Selection::kMaxProbability;
    fast.max_configurations = 0;
    fast.selection = Selection::kMaxProbability;
    expectSameSearch(runSearch(scene, paper), runSearch(scene, fast), "max_p, seed " + std::to_string(seed), false);
  }
}

TEST(ConfigurationSearchTest, FastTestsNoPairTwice)
{
  // Every pair verdict is computed at most once per search: at most sum M_i M_j pair tests plus
  // sum M_i static tests, however many configurations are tested.
  const Scene scene = test::randomColumnScene(31, 4, 4);
  const SearchResult r = runSearch(scene, unlimited(Strategy::kFast));
  std::size_t distinct = 0;
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
  {
    distinct += scene.objects[i].hypotheses.size();
    for (std::size_t j = i + 1; j < scene.objects.size(); ++j)
    {
      distinct += scene.objects[i].hypotheses.size() * scene.objects[j].hypotheses.size();
    }
  }
  EXPECT_EQ(r.trace.size(), 256u);
  EXPECT_LE(r.collision_tests, distinct);
  EXPECT_GT(r.cache_hits, 0u);
}

TEST(ConfigurationSearchTest, SearchIsDeterministic)
{
  const Scene scene = test::randomColumnScene(41, 3, 4);
  const SearchResult a = runSearch(scene, unlimited());
  const SearchResult b = runSearch(scene, unlimited());
  expectSameSearch(a, b, "same search twice", true);
  ASSERT_EQ(a.settled_poses.size(), b.settled_poses.size());
  for (std::size_t i = 0; i < a.settled_poses.size(); ++i)
  {
    EXPECT_EQ(a.settled_poses[i].position, b.settled_poses[i].position);
    EXPECT_EQ(a.settled_poses[i].orientation.coeffs(), b.settled_poses[i].orientation.coeffs());
  }
}

// ---------------------------------------------------------------------------------------------
// The default search (SearchParameters() as shipped: fast with every later addition). Whatever
// it does inside, the contract of the headers holds: at most max_configurations are taken,
// nothing below T is expanded, and the selection is reported from the full settle.
// ---------------------------------------------------------------------------------------------

SearchParameters shipped()
{
  SearchParameters p;  // defaults, as the node runs them
  p.time_budget_sec = 600.0;
  return p;
}

TEST(ConfigurationSearchTest, DefaultSearchTakesAtMostMaxConfigurations)
{
  // SearchParameters::max_configurations: "At most this many configurations are taken from the
  // queue". Three independent objects, limits below and above the number of objects.
  const Scene scene = test::farApartScene(randomProbabilities(9, {4, 4, 4}));
  for (std::size_t limit : {1u, 2u, 5u})
  {
    SearchParameters params = shipped();
    params.max_configurations = limit;
    const SearchResult r = runSearch(scene, params);
    EXPECT_LE(r.trace.size(), limit) << "limit " << limit;
    EXPECT_LE(r.configurations_tested, limit) << "limit " << limit;
    EXPECT_FALSE(r.selected.empty());
  }
}

TEST(ConfigurationSearchTest, ThresholdBoundsEachClusterUnderDecomposition)
{
  // The scene of FastAndPaperAgreeUnderAThresholdOnIndependentObjects: with T = 0.3 the only
  // valid configuration (both cubes resting, p = 0.16) lies below two bounded nodes, so
  // Algorithm 1 on the whole scene never reaches it. The default search splits the two far-apart
  // cubes into clusters and shares T as docs/performance.md defines: a cluster's configuration is
  // expanded iff it would be with every other cluster at its most probable hypotheses
  // (T_k = T / 0.6 = 0.5 here). Each cube's root (0.6) is expanded, each cube's resting
  // hypothesis (0.4) is tested, and the combination is valid.
  Scene scene;
  scene.objects.push_back(
      test::cubeObject("left", {Hypothesis(at(0, 0, kHalf + kHover), 0.6), Hypothesis(at(0, 0, kHalf), 0.4)}));
  scene.objects.push_back(
      test::cubeObject("right", {Hypothesis(at(2, 0, kHalf + kHover), 0.6), Hypothesis(at(2, 0, kHalf), 0.4)}));
  SearchParameters params = shipped();
  params.probability_threshold = 0.3;
  const SearchResult decomposed = runSearch(scene, params);
  EXPECT_EQ(decomposed.clusters, 2u);
  EXPECT_TRUE(decomposed.valid);
  EXPECT_EQ(decomposed.selected, (std::vector<int>{1, 1}));
  EXPECT_NEAR(decomposed.probability, 0.16, 1e-12);
  // Without decomposition the default search keeps Algorithm 1's global reachability.
  params.decompose = false;
  const SearchResult whole = runSearch(scene, params);
  EXPECT_EQ(whole.clusters, 1u);
  EXPECT_FALSE(whole.valid) << "selected " << ::testing::PrintToString(whole.selected);
  EXPECT_GE(whole.probability, 0.24 - 1e-12) << "the selection is one Algorithm 1 takes from the queue";
}

TEST(ConfigurationSearchTest, DefaultSearchReportsTheSelectionFromTheFullSettle)
{
  // SearchParameters::early_verdicts: "The selected configuration is always re-simulated in
  // full". Single-stack scenes (one cluster, one contact component): the full settle of the
  // selection is the validator's checkStability, up to rounding.
  std::vector<std::pair<std::string, Scene>> scenes{
      {"column", test::columnScene()}, {"pyramid", test::pyramidScene()}, {"mixed 3", mixedColumnScene(3, 3, 4)}};
  for (Selection selection : {Selection::kMinJitter, Selection::kMaxProbability})
  {
    for (const auto& named : scenes)
    {
      SCOPED_TRACE(named.first + " " + toString(selection));
      SearchParameters params = shipped();
      params.selection = selection;
      const SearchResult r = runSearch(named.second, params);
      ASSERT_TRUE(r.valid);
      PhysicsValidator validator(named.second, PhysicsParameters());
      const StabilityReport full = validator.checkStability(r.selected);
      ASSERT_EQ(r.settled_poses.size(), full.settled_poses.size());
      for (std::size_t i = 0; i < full.settled_poses.size(); ++i)
      {
        EXPECT_LT((r.settled_poses[i].position - full.settled_poses[i].position).norm(), 1e-9) << "object " << i;
        EXPECT_NEAR(r.object_jitter[i], full.peak_jitter[i], 1e-9) << "object " << i;
      }
      EXPECT_NEAR(r.jitter, full.total_peak_jitter, 1e-9);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Collision details, fallbacks, bad input
// ---------------------------------------------------------------------------------------------

TEST(ConfigurationSearchTest, CollisionEntriesNameTheirPair)
{
  // cube_1's best hypothesis is 3 cm into cube_0: the root collides, naming both.
  Scene scene;
  scene.objects.push_back(test::cubeObject("lower", {Hypothesis(at(0, 0, kHalf), 0.9)}));
  scene.objects.push_back(test::cubeObject(
      "upper", {Hypothesis(at(0, 0, kHalf + kCube - kOverlap), 0.6), Hypothesis(at(0, 0, kHalf + kCube), 0.4)}));
  const SearchResult r = runSearch(scene, unlimited());
  ASSERT_EQ(r.trace.size(), 2u);
  EXPECT_EQ(r.trace[0].outcome, Outcome::kCollision);
  EXPECT_NE(r.trace[0].detail.find("lower"), std::string::npos) << r.trace[0].detail;
  EXPECT_NE(r.trace[0].detail.find("upper"), std::string::npos) << r.trace[0].detail;
  EXPECT_FALSE(r.trace[0].simulated);
  EXPECT_EQ(r.trace[1].outcome, Outcome::kValid);
  EXPECT_TRUE(r.trace[1].simulated);
  EXPECT_TRUE(r.valid);
  EXPECT_EQ(r.selected, (std::vector<int>{0, 1}));
}

TEST(ConfigurationSearchTest, NothingValidFallsBackToTheMostProbableCollisionFreeConfiguration)
{
  // Root: cube 3 cm into the ground (collision). Next: hovering 5 cm (unstable). Last: hovering
  // 8 cm (unstable). The fallback is the most probable collision-free one tested.
  Scene scene;
  scene.objects.push_back(
      test::cubeObject("cube", {Hypothesis(at(0, 0, kHalf + 0.08), 0.2), Hypothesis(at(0, 0, kHalf - kOverlap), 0.5),
                                Hypothesis(at(0, 0, kHalf + kHover), 0.3)}));
  const SearchResult r = runSearch(scene, unlimited());
  ASSERT_EQ(r.trace.size(), 3u);
  EXPECT_EQ(r.trace[0].outcome, Outcome::kCollision);
  EXPECT_EQ(r.trace[1].outcome, Outcome::kUnstable);
  EXPECT_EQ(r.trace[2].outcome, Outcome::kUnstable);
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(r.fallback);
  EXPECT_EQ(r.selected, (std::vector<int>{2}));
  EXPECT_EQ(r.selected_ranks, (std::vector<int>{1}));
  ASSERT_EQ(r.settled_poses.size(), 1u);
  EXPECT_NEAR(r.settled_poses[0].position.z(), kHalf, 0.003) << "where the hovering cube comes to rest";
  EXPECT_EQ(r.rejected_collision, 1u);
  EXPECT_EQ(r.rejected_unstable, 2u);
}

TEST(ConfigurationSearchTest, AllCollidingFallsBackToTheRoot)
{
  Scene scene;
  scene.objects.push_back(
      test::cubeObject("a", {Hypothesis(at(0, 0, kHalf), 0.4), Hypothesis(at(0.01, 0, kHalf), 0.6)}));
  scene.objects.push_back(
      test::cubeObject("b", {Hypothesis(at(0.1, 0, kHalf), 0.7), Hypothesis(at(0.12, 0, kHalf), 0.3)}));
  const SearchResult r = runSearch(scene, unlimited());
  EXPECT_EQ(r.trace.size(), 4u);
  EXPECT_EQ(r.rejected_collision, 4u);
  EXPECT_EQ(r.configurations_simulated, 0u);
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(r.fallback);
  EXPECT_EQ(r.selected, (std::vector<int>{1, 0})) << "the root, in indices as given";
  ASSERT_EQ(r.settled_poses.size(), 2u);
  EXPECT_EQ(r.settled_poses[0].position, r.poses[0].position) << "not simulated: settled = hypothesised";
}

TEST(ConfigurationSearchTest, SphereOnASlopeFallsBackToWhereItComesToRest)
{
  // Sec. IV-C: the only hypothesis puts the sphere on the slope; nothing is valid, and the
  // result shows where the simulator says the sphere really is: at the groove's minimum.
  const Eigen::Vector3d origin(0.0, 0.0, 0.1);
  const Scene scene = test::grooveScene(origin, test::sphereOnGrooveFace(origin, 0.1, test::kSphereRadius));
  const SearchResult r = runSearch(scene, unlimited());
  ASSERT_EQ(r.trace.size(), 1u);
  EXPECT_EQ(r.trace[0].outcome, Outcome::kUnstable);
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(r.fallback);
  ASSERT_EQ(r.settled_poses.size(), 1u);
  EXPECT_NEAR(r.settled_poses[0].position.y(), origin.y(), 0.01) << "at the groove's minimum";
  EXPECT_TRUE(r.settled_at_rest) << "the fallback's settle to rest finished";

  // Two such grooves 1 m apart are two clusters, settled apart: never at rest together.
  Scene two = scene;
  const Eigen::Vector3d far(1.0, 0.0, 0.1);
  const Scene other = test::grooveScene(far, test::sphereOnGrooveFace(far, 0.1, test::kSphereRadius));
  two.static_world.objects.push_back(other.static_world.objects[0]);
  two.static_world.objects.back().id = "groove_2";
  two.objects.push_back(other.objects[0]);
  two.objects.back().id = "ball_2";
  SearchParameters decomposed;  // the default `fast`: clusters searched apart
  decomposed.time_budget_sec = 600.0;
  decomposed.max_configurations = 0;
  const SearchResult both = runSearch(two, decomposed);
  ASSERT_EQ(both.clusters, 2u);
  EXPECT_TRUE(both.fallback);
  EXPECT_NEAR(both.settled_poses[1].position.y(), far.y(), 0.01);
  EXPECT_FALSE(both.settled_at_rest);
}

TEST(ConfigurationSearchTest, PegInTheHoleThroughTheSearch)
{
  // Fig. 3 and 9 as hypotheses: through the wall (most probable), released above the hole,
  // standing in it (least probable). Only the last is valid.
  Scene scene;
  scene.static_world.objects.push_back(test::holeBlock());
  scene.objects.push_back(test::makeObject("peg", test::pegModel(),
                                           {Hypothesis(at(0, 0, 0.075), 0.2), Hypothesis(at(0.03, 0, 0.075), 0.5),
                                            Hypothesis(at(0, 0, test::kHoleHeight + 0.075 + 0.02), 0.3)}));
  for (Strategy strategy : {Strategy::kPaper, Strategy::kFast})
  {
    SCOPED_TRACE(toString(strategy));
    const SearchResult r = runSearch(scene, unlimited(strategy));
    ASSERT_EQ(r.trace.size(), 3u);
    EXPECT_EQ(r.trace[0].outcome, Outcome::kCollision);
    EXPECT_NE(r.trace[0].detail.find("hole_block"), std::string::npos) << r.trace[0].detail;
    EXPECT_EQ(r.trace[1].outcome, Outcome::kUnstable);
    EXPECT_EQ(r.trace[2].outcome, Outcome::kValid);
    ASSERT_TRUE(r.valid);
    EXPECT_EQ(r.selected, (std::vector<int>{0}));
  }
}

TEST(ConfigurationSearchTest, SphereAtTheMinimumIsPreferredToTheMoreProbableSlope)
{
  // Sec. IV-C with two hypotheses: on the slope (p 0.7) and at the groove's minimum (p 0.3).
  const Eigen::Vector3d origin(0.0, 0.0, 0.1);
  Scene scene = test::grooveScene(origin, test::sphereOnGrooveFace(origin, 0.1, test::kSphereRadius));
  scene.objects[0].hypotheses[0].probability = 0.7;
  scene.objects[0].hypotheses.emplace_back(
      Pose(origin + Eigen::Vector3d(0, 0, test::kSphereRadius / std::cos(test::kGrooveSlope)),
           Eigen::Quaterniond::Identity()),
      0.3);
  for (Selection selection : {Selection::kMinJitter, Selection::kMaxProbability})
  {
    const SearchResult r = runSearch(scene, unlimited(Strategy::kPaper, selection));
    ASSERT_TRUE(r.valid) << toString(selection);
    EXPECT_EQ(r.selected, (std::vector<int>{1})) << toString(selection);
    EXPECT_EQ(r.trace.front().outcome, Outcome::kUnstable);
    EXPECT_FALSE(r.settled_at_rest) << "a valid selection's settle has a fixed length";
  }
}

TEST(ConfigurationSearchTest, ZeroProbabilitiesAreRankedLastAndStillSearched)
{
  // Particle weights of zero: p(C) = 0 (log p = -inf). With T = 0 every configuration is still
  // reached, in rank order among the zero ones; with T > 0 a zero configuration is not expanded.
  const Scene scene = test::farApartScene({{0.0, 0.5}, {0.0, 0.0, 1.0}});
  const HypothesisOrder order(scene, false);
  EXPECT_EQ(order.index(0, 0), 1);
  EXPECT_EQ(order.index(1, 0), 2);
  const SearchResult all = runSearch(scene, unlimited(Strategy::kPaper));
  const std::vector<Ranks> expected{{0, 0}, {0, 1}, {0, 2}, {1, 0}, {1, 1}, {1, 2}};
  EXPECT_EQ(traceRanks(all), expected);
  EXPECT_EQ(all.trace[1].probability, 0.0);
  EXPECT_FALSE(std::isnan(all.trace[1].log_probability));
  SearchParameters bounded = unlimited(Strategy::kPaper);
  bounded.probability_threshold = 0.1;
  const SearchResult r = runSearch(scene, bounded);
  EXPECT_EQ(traceRanks(r), (std::vector<Ranks>{{0, 0}, {0, 1}, {1, 0}}));
  for (std::size_t k = 1; k < r.trace.size(); ++k)
  {
    EXPECT_FALSE(r.trace[k].expanded);
  }
}

TEST(ConfigurationSearchTest, MaxProbabilityStopsAtTheFirstValidAndLeavesMassUnexplored)
{
  const Scene scene = test::farApartScene({{0.5, 0.3, 0.2}, {0.6, 0.4}});
  const SearchResult r = runSearch(scene, unlimited(Strategy::kPaper, Selection::kMaxProbability));
  ASSERT_EQ(r.trace.size(), 1u) << "the root is valid";
  EXPECT_TRUE(r.valid);
  EXPECT_NEAR(r.unexplored_probability, 0.3 * 0.6 + 0.5 * 0.4, 1e-12) << "its two children stay queued";
  EXPECT_FALSE(r.timed_out);
  EXPECT_FALSE(r.node_limit_reached);
}

TEST(ConfigurationSearchTest, BadInputsAreInputErrors)
{
  const Scene good = test::columnScene();
  Scene bad = good;
  bad.objects[1].hypotheses[0].pose.orientation = Eigen::Quaterniond(0, 0, 0, 0);
  try
  {
    ConfigurationSearch search(bad, PhysicsParameters(), SearchParameters());
    ADD_FAILURE() << "zero quaternion accepted";
  }
  catch (const InputError& e)
  {
    EXPECT_EQ(e.object(), "cube_1");
    EXPECT_EQ(e.hypothesis(), 0);
  }
  EXPECT_THROW(ConfigurationSearch(Scene(), PhysicsParameters(), SearchParameters()), InputError);
  SearchParameters negative_t;
  negative_t.probability_threshold = -1.0;
  EXPECT_THROW(ConfigurationSearch(good, PhysicsParameters(), negative_t), InputError);
  SearchParameters no_time;
  no_time.time_budget_sec = 0.0;
  EXPECT_THROW(ConfigurationSearch(good, PhysicsParameters(), no_time), InputError);
  PhysicsParameters bad_physics;
  bad_physics.jitter_threshold = -0.1;
  EXPECT_THROW(ConfigurationSearch(good, bad_physics, SearchParameters()), InputError);
  bad_physics = PhysicsParameters();
  bad_physics.settle_time_sec = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ConfigurationSearch(good, bad_physics, SearchParameters()), InputError);
}

TEST(ConfigurationSearchTest, ReportExamplesThroughTheSearch)
{
  // Column and pyramid: the hypothesised poses are valid. The hovering/embedded variants of
  // Fig. 1 are not, and the search prefers the valid ones even when less probable.
  Scene column = test::columnScene();
  column.objects[2].hypotheses.emplace_back(at(0, 0, 0.5 + kHover), 2.0);       // more probable, hovering
  column.objects[1].hypotheses.emplace_back(at(0.03, 0, 0.3 - kOverlap), 3.0);  // embedded
  const SearchResult r = runSearch(column, unlimited());
  ASSERT_TRUE(r.valid);
  EXPECT_EQ(r.selected, (std::vector<int>{0, 0, 0}));
  EXPECT_EQ(r.trace.front().outcome, Outcome::kCollision);
  const SearchResult pyramid = runSearch(test::pyramidScene(), unlimited());
  ASSERT_TRUE(pyramid.valid);
  EXPECT_EQ(pyramid.trace.size(), 1u);
}

}  // namespace
}  // namespace core
}  // namespace physics_mapper
