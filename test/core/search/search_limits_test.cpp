/**
 * @file search_limits_test.cpp
 * @brief The search's hard limits: its memory bound, its time budget in every phase, and the
 * cancellation hook. Scenes are the large ones that once blew both (200 and 1000 touching
 * 10 cm cubes, two objects with 100000 hypotheses each, a 60 s settle).
 */
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>

#include "physics_mapper/core/common/input_error.h"
#include "physics_mapper/core/search/configuration_search.h"
#include "test_scenes.h"

namespace physics_mapper
{
namespace core
{
namespace
{
using Clock = std::chrono::steady_clock;

/** @brief `count` 10 cm cubes on the ground in rows of `per_row`, each touching its neighbours
 *  (centres 10 cm plus `gap` apart), M hypotheses each (noise of `sigma` in x and y, random
 *  weights). */
Scene touchingCubes(int count, int per_row, int hypotheses, unsigned seed, double sigma = 0.002, double gap = 0.0)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  std::uniform_real_distribution<double> weight(0.1, 1.0);
  Scene scene;
  for (int k = 0; k < count; ++k)
  {
    const double x = (0.1 + gap) * (k % per_row);
    const double y = (0.1 + gap) * (k / per_row);
    std::vector<Hypothesis> h;
    for (int m = 0; m < hypotheses; ++m)
      h.emplace_back(test::at(x + noise(rng), y + noise(rng), 0.05), weight(rng));
    scene.objects.push_back(test::cubeObject("cube_" + std::to_string(k), h, 0.1));
  }
  return scene;
}

double secondsSince(Clock::time_point start)
{
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/** @brief Builds and runs the search, timing both (the answer's latency). */
SearchResult timedSearch(const Scene& scene, const PhysicsParameters& physics, const SearchParameters& search,
                         double* seconds, const SearchHooks& hooks = SearchHooks())
{
  const Clock::time_point start = Clock::now();
  SearchResult r = ConfigurationSearch(scene, physics, search, hooks).run();
  *seconds = secondsSince(start);
  return r;
}

long statusKb(const std::string& field)
{
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.compare(0, field.size() + 1, field + ":") == 0)
      return std::stol(line.substr(field.size() + 1));
  return -1;
}

void expectConsistent(const SearchResult& r)
{
  std::size_t collision = 0, unstable = 0, valid = 0;
  for (const TraceEntry& e : r.trace)
  {
    collision += e.outcome == Outcome::kCollision;
    unstable += e.outcome == Outcome::kUnstable;
    valid += e.outcome == Outcome::kValid;
  }
  EXPECT_EQ(r.configurations_tested, r.trace.size());
  EXPECT_EQ(r.rejected_collision, collision);
  EXPECT_EQ(r.rejected_unstable, unstable);
  EXPECT_EQ(r.valid, valid > 0);
  EXPECT_EQ(r.selected.size(), r.poses.size());
  EXPECT_EQ(r.settled_poses.size(), r.poses.size());
}

/** What a child process measured of one search. */
struct ChildReport
{
  int ok = 0;  ///< 1 when the search returned
  double seconds = 0.0;
  long rss_growth_kb = 0;  ///< peak RSS during the search minus RSS before it
  long rss_after_kb = 0;   ///< RSS after the search returned, minus RSS before it
  std::size_t accounted = 0;
  int memory_limit = 0;
  int timed_out = 0;
  std::size_t tested = 0;
};

/**
 * Runs the search in a child process whose address space is limited to what it has plus
 * `limit_mb`, so that a search that does not hold its bound fails there (std::bad_alloc) instead
 * of taking the machine's memory. Peak RSS is reset before the search (/proc/self/clear_refs).
 */
ChildReport searchInChild(const Scene& scene, const SearchParameters& search, long limit_mb)
{
  int fds[2];
  EXPECT_EQ(pipe(fds), 0);
  const pid_t pid = fork();
  if (pid == 0)
  {
    close(fds[0]);
    ChildReport report;
    struct rlimit limit;
    const long vm_kb = statusKb("VmSize");
    limit.rlim_cur = limit.rlim_max = static_cast<rlim_t>(vm_kb + limit_mb * 1024) * 1024;
    setrlimit(RLIMIT_AS, &limit);
    try
    {
      std::ofstream("/proc/self/clear_refs") << "5";
      const long before = statusKb("VmRSS");
      double seconds = 0.0;
      {
        const SearchResult r = timedSearch(scene, PhysicsParameters(), search, &seconds);
        report.accounted = r.peak_memory_bytes;
        report.memory_limit = r.memory_limit_reached;
        report.timed_out = r.timed_out;
        report.tested = r.configurations_tested;
      }
      report.rss_growth_kb = statusKb("VmHWM") - before;
      report.rss_after_kb = statusKb("VmRSS") - before;
      report.seconds = seconds;
      report.ok = 1;
    }
    catch (...)
    {
      report.ok = 0;
    }
    const ssize_t written = write(fds[1], &report, sizeof(report));
    _exit(written == sizeof(report) ? 0 : 1);
  }
  close(fds[1]);
  ChildReport report;
  const ssize_t got = read(fds[0], &report, sizeof(report));
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_EQ(got, static_cast<ssize_t>(sizeof(report))) << "the child died (status " << status << ")";
  return report;
}
}  // namespace

// ---------------------------------------------------------------------------------------------
// Memory
// ---------------------------------------------------------------------------------------------

TEST(SearchLimitsTest, TwoHundredTouchingCubesStayUnderTheDefaultMemoryBound)
{
  // 200 touching cubes x 10 hypotheses, 60 s, no node limit: the queue and the set of queued
  // configurations once took 6.7 GB here, and kept it after the answer.
  const Scene scene = touchingCubes(200, 20, 10, 1);
  SearchParameters search;
  search.time_budget_sec = 60.0;
  search.max_configurations = INT_MAX;
  const double bound_mb = search.max_search_memory_mb;
  ASSERT_LT(bound_mb, 1024.0) << "the default bound is under 1 GB";
  const ChildReport r = searchInChild(scene, search, static_cast<long>(bound_mb) + 256);
  ASSERT_EQ(r.ok, 1) << "the search ran out of the address space it was given";
  std::printf("[          ] %zu tested in %.2f s, accounted peak %.1f MB, RSS growth %.1f MB, %.1f MB after\n",
              r.tested, r.seconds, r.accounted / 1048576.0, r.rss_growth_kb / 1024.0, r.rss_after_kb / 1024.0);
  EXPECT_LE(r.seconds, search.time_budget_sec + 1.0);
  EXPECT_LE(static_cast<double>(r.accounted), bound_mb * 1048576.0);
  EXPECT_LE(r.rss_growth_kb / 1024.0, bound_mb) << "peak RSS growth during the search";
  EXPECT_TRUE(r.memory_limit || r.timed_out);
  EXPECT_LE(r.rss_after_kb / 1024.0, 0.25 * bound_mb) << "the memory is released after the search";
}

TEST(SearchLimitsTest, ASmallMemoryBoundStopsTheSearchAndSaysSo)
{
  const Scene scene = touchingCubes(200, 20, 10, 2);
  SearchParameters search;
  search.time_budget_sec = 60.0;
  search.max_configurations = 0;
  search.max_search_memory_mb = 4.0;
  double seconds = 0.0;
  const SearchResult r = timedSearch(scene, PhysicsParameters(), search, &seconds);
  EXPECT_TRUE(r.memory_limit_reached);
  EXPECT_FALSE(r.node_limit_reached);
  EXPECT_FALSE(r.timed_out);
  EXPECT_GT(r.configurations_tested, 0u);
  EXPECT_LE(r.peak_memory_bytes, static_cast<std::size_t>(4.0 * 1048576.0));
  EXPECT_GT(r.peak_memory_bytes, static_cast<std::size_t>(2.0 * 1048576.0)) << "it stopped near the bound";
  EXPECT_GT(r.unexplored_probability, 0.0);
  EXPECT_LT(seconds, 60.0);
  expectConsistent(r);

  // The same search with a larger bound goes further along the same order.
  search.max_search_memory_mb = 8.0;
  const SearchResult more = ConfigurationSearch(scene, PhysicsParameters(), search).run();
  ASSERT_GT(more.trace.size(), r.trace.size());
  for (std::size_t k = 0; k < r.trace.size(); ++k)
    EXPECT_EQ(more.trace[k].ranks, r.trace[k].ranks) << k;
}

TEST(SearchLimitsTest, MemoryBoundIsValidated)
{
  SearchParameters search;
  for (double bad : {-1.0, std::nan(""), static_cast<double>(INFINITY)})
  {
    search.max_search_memory_mb = bad;
    EXPECT_NE(search.validate().find("max_search_memory_mb"), std::string::npos) << bad;
  }
  search.max_search_memory_mb = 0.0;
  EXPECT_EQ(search.validate(), "") << "0: no bound";
}

// ---------------------------------------------------------------------------------------------
// Time budget: every phase
// ---------------------------------------------------------------------------------------------

TEST(SearchLimitsTest, TwoObjectsWithOneHundredThousandHypothesesAnswerWithinTheBudget)
{
  // Hypotheses on two interleaved grids: the objects' extents overlap but no two boxes do, so
  // an all-pairs interaction graph compares 10^10 box pairs before the first budget check.
  Scene scene;
  for (int o = 0; o < 2; ++o)
  {
    std::vector<Hypothesis> h;
    for (int k = 0; k < 100000; ++k)
    {
      const double x = 0.5 * (k % 316) + 0.25 * o;
      const double y = 0.5 * (k / 316) + 0.25 * o;
      h.emplace_back(test::at(x, y, 0.05), 1.0 / (1.0 + k));
    }
    scene.objects.push_back(test::cubeObject("cube_" + std::to_string(o), h, 0.1));
  }
  SearchParameters search;
  search.time_budget_sec = 1.0;
  double seconds = 0.0;
  const SearchResult r = timedSearch(scene, PhysicsParameters(), search, &seconds);
  std::printf("[          ] answered in %.2f s, %zu tested, %zu clusters\n", seconds, r.configurations_tested,
              r.clusters);
  EXPECT_LE(seconds, search.time_budget_sec + 1.0);
  EXPECT_TRUE(r.timed_out || r.node_limit_reached);
  // Each cube rests on the ground at its first hypothesis, unless a loaded machine spent the
  // budget before a cluster's first test, and then the result says so.
  EXPECT_TRUE(r.valid || !r.unchecked.empty()) << r.unchecked;
  EXPECT_EQ(r.clusters, 2u) << "the graph was built exactly within the budget";
}

TEST(SearchLimitsTest, ThousandTouchingCubesAnswerWithinTwoSecondsAtAOneSecondBudget)
{
  // Collision-free (0.5 mm noise, 2 mm gaps): the root is settled, all 1000 cubes at once.
  const Scene scene = touchingCubes(1000, 40, 3, 3, 0.0005, 0.002);
  SearchParameters search;
  search.time_budget_sec = 1.0;
  double seconds = 0.0;
  const SearchResult r = timedSearch(scene, PhysicsParameters(), search, &seconds);
  std::printf("[          ] answered in %.2f s, %zu tested (refinement %.2f s: %s); unchecked: %s\n", seconds,
              r.configurations_tested, r.refine_elapsed_sec, r.refine_outcome.c_str(), r.unchecked.c_str());
  EXPECT_LE(seconds, 2.0);
  EXPECT_TRUE(r.timed_out);
  EXPECT_FALSE(r.unchecked.empty()) << "the answer says what the budget left unchecked";
  EXPECT_EQ(r.selected.size(), 1000u) << "anytime: a selection or fallback is always returned";
  expectConsistent(r);
}

TEST(SearchLimitsTest, ALongSettleIsCutByATinyBudget)
{
  // 50 resting cubes, settle_time_sec 60 (30000 steps of 2 ms), a 1 ms budget: the root's
  // settle, and its confirmation by the full settle, once ran to the end (5.4 s).
  const Scene scene = touchingCubes(50, 10, 1, 4, 0.0, 0.0005);
  PhysicsParameters physics;
  physics.settle_time_sec = 60.0;
  for (Strategy strategy : {Strategy::kFast, Strategy::kPaper})
  {
    SearchParameters search;
    search.strategy = strategy;
    search.time_budget_sec = 0.001;
    double seconds = 0.0;
    const SearchResult r = timedSearch(scene, physics, search, &seconds);
    std::printf("[          ] %s answered in %.3f s; unchecked: %s\n", toString(strategy).c_str(), seconds,
                r.unchecked.c_str());
    EXPECT_LE(seconds, search.time_budget_sec + 1.0) << toString(strategy);
    EXPECT_TRUE(r.timed_out) << toString(strategy);
    EXPECT_FALSE(r.valid) << "the root's settle was cut: nothing was shown valid";
    EXPECT_TRUE(r.trace.empty()) << "a configuration without a verdict is not in the trace";
    EXPECT_NE(r.unchecked.find("settle"), std::string::npos) << r.unchecked;
    EXPECT_GT(r.unexplored_probability, 0.0) << "the root's p counts as unexplored";
    EXPECT_EQ(r.selected.size(), 50u);
    expectConsistent(r);
  }
}

TEST(SearchLimitsTest, TheConfirmationSettleIsCutByTheBudget)
{
  // A settle of 20 s: the early verdict accepts the resting root after 0.06 s; the full settle
  // that confirms it (10000 steps of 3 cubes) does not fit in a 50 ms budget.
  const Scene scene = touchingCubes(3, 3, 1, 5, 0.0, 0.0005);
  PhysicsParameters physics;
  physics.settle_time_sec = 20.0;
  SearchParameters search;
  search.time_budget_sec = 0.05;
  double seconds = 0.0;
  const SearchResult r = timedSearch(scene, physics, search, &seconds);
  EXPECT_LE(seconds, search.time_budget_sec + 1.0);
  EXPECT_TRUE(r.timed_out);
  ASSERT_EQ(r.trace.size(), 1u);
  EXPECT_TRUE(r.valid) << "the early verdict stands";
  EXPECT_NE(r.unchecked.find("confirming the selection"), std::string::npos) << r.unchecked;
}

TEST(SearchLimitsTest, ShouldStopEndsTheSearchLikeTheBudget)
{
  const Scene scene = touchingCubes(50, 10, 4, 6, 0.0, 0.0005);
  PhysicsParameters physics;
  physics.settle_time_sec = 60.0;
  SearchParameters search;
  search.time_budget_sec = 600.0;
  std::atomic<int> calls{0};
  SearchHooks hooks;
  hooks.should_stop = [&calls] { return ++calls > 200; };
  double seconds = 0.0;
  const SearchResult r = timedSearch(scene, physics, search, &seconds, hooks);
  EXPECT_TRUE(r.cancelled);
  EXPECT_FALSE(r.timed_out);
  EXPECT_LT(seconds, 10.0);
  EXPECT_FALSE(r.unchecked.empty());
  EXPECT_EQ(r.selected.size(), 50u);
}

TEST(SearchLimitsTest, WithoutLimitsTheSearchIsUnchanged)
{
  // The hooks cost nothing when they do not fire: same trace with and without a should_stop
  // that never stops and with and without a memory bound.
  const Scene scene = test::randomColumnScene(3, 3, 4);
  SearchParameters plain;
  plain.time_budget_sec = 600.0;
  plain.max_configurations = 0;
  plain.max_search_memory_mb = 0.0;
  SearchParameters bounded = plain;
  bounded.max_search_memory_mb = 64.0;
  SearchHooks hooks;
  hooks.should_stop = [] { return false; };
  const SearchResult a = ConfigurationSearch(scene, PhysicsParameters(), plain).run();
  const SearchResult b = ConfigurationSearch(scene, PhysicsParameters(), bounded, hooks).run();
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (std::size_t k = 0; k < a.trace.size(); ++k)
  {
    EXPECT_EQ(a.trace[k].ranks, b.trace[k].ranks);
    EXPECT_EQ(a.trace[k].detail, b.trace[k].detail);
  }
  EXPECT_EQ(a.selected, b.selected);
  EXPECT_EQ(a.jitter, b.jitter);
  EXPECT_TRUE(a.unchecked.empty());
  EXPECT_FALSE(a.memory_limit_reached || b.memory_limit_reached || b.cancelled);
}

}  // namespace core
}  // namespace physics_mapper
