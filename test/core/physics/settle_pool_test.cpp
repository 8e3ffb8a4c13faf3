/**
 * @file settle_pool_test.cpp
 * @brief Both cores within one cluster: settles run ahead in worker processes (SettlePool) give
 * the search of one process bit for bit, with and without the jitter bound, when a limit cuts
 * the search, and when a worker dies.
 */
#include "physics_mapper/core/physics/internal/settle_pool.h"

#include <dirent.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <thread>

#include "physics_mapper/core/result/internal/search_result_codec.h"
#include "physics_mapper/core/search/configuration_search.h"
#include "test_scenes.h"

namespace physics_mapper
{
namespace core
{
namespace
{
SearchParameters parameters(int threads, bool bound)
{
  SearchParameters s;
  s.time_budget_sec = 600.0;
  s.max_configurations = 0;
  s.threads = threads;
  s.parallel_settle_min_ms = 0.0;  // the pool from the first configuration, however cheap
  s.refine.enabled = false;
  s.jitter_bound = bound;
  return s;
}

/** Process ids whose parent is `parent` (from /proc). */
std::vector<pid_t> childrenOf(pid_t parent)
{
  std::vector<pid_t> out;
  DIR* proc = opendir("/proc");
  if (!proc)
    return out;
  while (dirent* e = readdir(proc))
  {
    const pid_t pid = static_cast<pid_t>(std::atoi(e->d_name));
    if (pid <= 0)
      continue;
    std::ifstream stat(std::string("/proc/") + e->d_name + "/stat");
    std::string line;
    std::getline(stat, line);
    const std::size_t close = line.rfind(')');
    if (close == std::string::npos)
      continue;
    std::istringstream fields(line.substr(close + 2));
    char state = 0;
    pid_t ppid = 0;
    fields >> state >> ppid;
    if (ppid == parent && state != 'Z')
      out.push_back(pid);
  }
  closedir(proc);
  return out;
}

std::string comparable(SearchResult r)
{
  r.elapsed_sec = 0.0;  // wall time
  return SearchResultCodec::encode(r);
}

/** threads 1 against 2: every field, every trace entry, every counter. */
SearchResult expectIdentical(const Scene& scene, const PhysicsParameters& physics, SearchParameters search,
                             const std::string& what, bool expect_pool = true)
{
  SCOPED_TRACE(what);
  search.threads = 1;
  const SearchResult one = ConfigurationSearch(scene, physics, search).run();
  search.threads = 2;
  std::size_t pools_before = 0;
  const SettlePool::Stats before = SettlePool::totals(&pools_before);
  const SearchResult two = ConfigurationSearch(scene, physics, search).run();
  std::size_t pools_after = 0;
  const SettlePool::Stats after = SettlePool::totals(&pools_after);
  if (expect_pool)
  {
    EXPECT_EQ(pools_after, pools_before + 1) << "the search ran a pool";
    EXPECT_GT(after.used + after.restopped, before.used + before.restopped) << "and took settles from it";
  }
  EXPECT_FALSE(one.timed_out);
  EXPECT_EQ(one.trace.size(), two.trace.size());
  if (one.trace.size() != two.trace.size())
    return one;
  for (std::size_t k = 0; k < one.trace.size(); ++k)
  {
    EXPECT_EQ(one.trace[k].outcome, two.trace[k].outcome) << k;
    EXPECT_EQ(one.trace[k].jitter, two.trace[k].jitter) << k;
    EXPECT_EQ(one.trace[k].detail, two.trace[k].detail) << k;
  }
  EXPECT_EQ(one.simulated_steps, two.simulated_steps);
  EXPECT_EQ(one.component_simulations, two.component_simulations);
  EXPECT_EQ(one.selected, two.selected);
  EXPECT_EQ(one.jitter, two.jitter);
  EXPECT_EQ(comparable(one), comparable(two)) << "bit for bit";
  return one;
}
}  // namespace

TEST(SettlePoolTest, ReportCodecKeepsEveryBit)
{
  PhysicsValidator validator(test::pyramidScene(), PhysicsParameters());
  std::vector<double> sums;
  SettleLimits limits;
  limits.peak_sums = &sums;
  const StabilityReport r = validator.checkStability(test::firstHypotheses(validator.scene()), {}, false, limits);
  ASSERT_EQ(sums.size(), static_cast<std::size_t>(r.steps)) << "one sum per step without an early verdict";
  const std::string bytes = SettlePool::encodeReport(42, r, sums);
  std::uint64_t id = 0;
  StabilityReport back;
  std::vector<double> back_sums;
  ASSERT_TRUE(SettlePool::decodeReport(bytes.substr(4), &id, &back, &back_sums));
  EXPECT_EQ(id, 42u);
  EXPECT_EQ(back.stable, r.stable);
  EXPECT_EQ(back.steps, r.steps);
  EXPECT_EQ(back.jitter, r.jitter);
  EXPECT_EQ(back.peak_jitter, r.peak_jitter);
  EXPECT_EQ(back.total_peak_jitter, r.total_peak_jitter);
  EXPECT_EQ(back.total_jitter, r.total_jitter);
  EXPECT_EQ(back.worst_object, r.worst_object);
  ASSERT_EQ(back.settled_poses.size(), r.settled_poses.size());
  for (std::size_t i = 0; i < r.settled_poses.size(); ++i)
  {
    EXPECT_EQ(back.settled_poses[i].position, r.settled_poses[i].position);
    EXPECT_EQ(back.settled_poses[i].orientation.coeffs(), r.settled_poses[i].orientation.coeffs());
  }
  EXPECT_EQ(back_sums, sums);
  EXPECT_FALSE(SettlePool::decodeReport(bytes.substr(4, bytes.size() - 5), &id, &back, &back_sums));
}

TEST(SettlePoolTest, SettleUnderALowerBoundIsTheOneThisProcessWouldRun)
{
  // Handed out under a loose bound, asked under tighter ones: the answer is the settle under the
  // bound asked for, step count and jitter bit for bit.
  const Scene scene = test::noisyCubes(true, 4, 3, 0.004);
  PhysicsValidator validator(scene, PhysicsParameters());
  SettlePool pool(validator, 1, 60.0);
  ASSERT_EQ(pool.running(), 1);
  const std::vector<int> configuration = {1, 2, 3};
  SettleLimits loose;
  loose.jitter_bound = std::numeric_limits<double>::infinity();
  const StabilityReport free = validator.checkStability(configuration, {}, true, loose);
  ASSERT_GT(free.total_peak_jitter, 0.0);
  std::size_t restopped = 0;
  for (double fraction : {2.0, 0.9, 0.5, 0.1, 0.0})
  {
    SCOPED_TRACE(fraction);
    SettleLimits asked;
    asked.jitter_bound = fraction * free.total_peak_jitter;
    ASSERT_TRUE(pool.offer(configuration, {}, true, loose, 4));
    EXPECT_TRUE(pool.offered(configuration, {}, true, loose));
    StabilityReport got;
    ASSERT_TRUE(pool.take(configuration, {}, true, asked, &got));
    EXPECT_FALSE(pool.offered(configuration, {}, true, loose)) << "taken once";
    const StabilityReport here = validator.checkStability(configuration, {}, true, asked);
    EXPECT_EQ(got.bounded, here.bounded);
    EXPECT_EQ(got.stable, here.stable);
    EXPECT_EQ(got.steps, here.steps);
    EXPECT_EQ(got.total_peak_jitter, here.total_peak_jitter);
    EXPECT_EQ(got.early_stop, here.early_stop);
    if (!here.bounded)
    {
      EXPECT_EQ(got.peak_jitter, here.peak_jitter);
      EXPECT_EQ(got.jitter, here.jitter);
    }
    restopped += here.bounded ? 1 : 0;
  }
  EXPECT_GE(restopped, 3u);
  EXPECT_EQ(pool.stats().restopped + pool.stats().used, 5u);
  // Handed out under a bound lower than the one asked: not given, run here.
  SettleLimits tight;
  tight.jitter_bound = 0.0;
  ASSERT_TRUE(pool.offer(configuration, {}, true, tight, 4));
  StabilityReport got;
  EXPECT_FALSE(pool.take(configuration, {}, true, loose, &got));
}

TEST(SettlePoolTest, AKilledWorkerFallsBackToThisProcess)
{
  const Scene scene = test::noisyCubes(true, 4, 5, 0.004);
  PhysicsValidator validator(scene, PhysicsParameters());
  SettlePool pool(validator, 1, 60.0);
  ASSERT_EQ(pool.running(), 1);
  const std::vector<pid_t> pids = pool.pids();
  ASSERT_EQ(pids.size(), 1u);
  ASSERT_EQ(kill(pids.front(), SIGKILL), 0);
  SettleLimits limits;
  for (int a = 0; a < 4; ++a)
    pool.offer({a, 0, 1}, {}, true, limits, 4);  // handed out, or refused once the death is seen
  for (int a = 0; a < 4; ++a)
  {
    StabilityReport got;
    EXPECT_FALSE(pool.take({a, 0, 1}, {}, true, limits, &got)) << a;
  }
  EXPECT_EQ(pool.running(), 0);
  EXPECT_GE(pool.stats().failures, 1u);
}

TEST(SettlePoolTest, ASearchWhoseWorkerIsKilledKeepsTheResultOfOneProcess)
{
  PhysicsParameters wide;
  wide.penetration_threshold_m = 0.02;
  const Scene scene = test::noisyCubes(true, 8, 11, 0.02);
  SearchParameters search = parameters(1, true);
  const SearchResult one = ConfigurationSearch(scene, wide, search).run();
  // Another thread kills every child of this process (the pool's worker) as soon as it sees one.
  std::atomic<bool> done(false);
  std::atomic<int> killed(0);
  std::thread killer(
      [&]
      {
        while (!done)
        {
          for (pid_t child : childrenOf(getpid()))
            if (kill(child, SIGKILL) == 0)
              ++killed;
          std::this_thread::sleep_for(std::chrono::microseconds(200));
        }
      });
  search.threads = 2;
  const SearchResult two = ConfigurationSearch(scene, wide, search).run();
  done = true;
  killer.join();
  EXPECT_GE(killed.load(), 1) << "the worker was killed during the search";
  EXPECT_EQ(comparable(one), comparable(two)) << "bit for bit";
}

TEST(SettlePoolTest, ThreadsOneAndTwoAreBitIdentical)
{
  const SettlePool::Stats before = SettlePool::totals();
  PhysicsParameters wide;
  wide.penetration_threshold_m = 0.02;  // the 2 cm protocol: most configurations collision-free
  for (unsigned seed : {1u, 2u})
  {
    expectIdentical(test::noisyCubes(true, 6, seed, 0.02), wide, parameters(2, true),
                    "2 cm pyramid, bound, seed " + std::to_string(seed));
    expectIdentical(test::noisyCubes(true, 6, seed, 0.02), wide, parameters(2, false),
                    "2 cm pyramid, no bound, seed " + std::to_string(seed));
  }
  expectIdentical(test::noisyCubes(false, 5, 3, 0.01), PhysicsParameters(), parameters(2, true), "stack, bound");
  expectIdentical(test::noisyCubes(false, 5, 3, 0.01), PhysicsParameters(), parameters(2, false), "stack, no bound");
  SearchParameters max_probability = parameters(2, false);
  max_probability.selection = Selection::kMaxProbability;
  expectIdentical(test::noisyCubes(true, 5, 4, 0.01), PhysicsParameters(), max_probability, "max_probability", false);
  SearchParameters no_memo = parameters(2, true);
  no_memo.memoise_stability = false;
  expectIdentical(test::noisyCubes(true, 5, 4, 0.02), wide, no_memo, "without the memo");
  const SettlePool::Stats after = SettlePool::totals();
  EXPECT_GT(after.ahead_here, before.ahead_here) << "some run ahead here while a worker was busy";
}

TEST(SettlePoolTest, LimitsCutTheSearchWhereOneProcessWould)
{
  PhysicsParameters wide;
  wide.penetration_threshold_m = 0.02;
  const Scene scene = test::noisyCubes(true, 8, 7, 0.02);
  for (bool bound : {true, false})
  {
    SearchParameters limited = parameters(2, bound);
    limited.max_configurations = 37;
    EXPECT_TRUE(expectIdentical(scene, wide, limited, std::string("node limit, bound ") + (bound ? "on" : "off"))
                    .node_limit_reached);
    // Half of what the whole search holds (the accounting depends on the queue's layout).
    SearchParameters whole = parameters(1, bound);
    whole.max_search_memory_mb = 0.0;
    const SearchResult full = ConfigurationSearch(scene, wide, whole).run();
    ASSERT_GT(full.peak_memory_bytes, 0u);
    SearchParameters small = parameters(2, bound);
    small.max_search_memory_mb = 0.5 * static_cast<double>(full.peak_memory_bytes) / (1024.0 * 1024.0);
    const SearchResult cut =
        expectIdentical(scene, wide, small, std::string("memory bound, bound ") + (bound ? "on" : "off"));
    EXPECT_TRUE(cut.memory_limit_reached);
    EXPECT_GT(cut.unexplored_probability, 0.0);
  }
}

TEST(SettlePoolTest, OffByDefaultAndUnderTheBoundAndValidated)
{
  PhysicsParameters wide;
  wide.penetration_threshold_m = 0.02;
  const Scene scene = test::noisyCubes(true, 6, 1, 0.02);
  std::size_t pools_before = 0, pools_after = 0;
  SettlePool::totals(&pools_before);
  SearchParameters by_default = parameters(2, false);
  by_default.parallel_settle_min_ms = SearchParameters().parallel_settle_min_ms;
  ConfigurationSearch(scene, wide, by_default).run();
  SearchParameters bounded = parameters(2, true);
  bounded.parallel_settle_min_ms = 1e-9;  // any settle is slow enough, but the bound keeps one process
  ConfigurationSearch(scene, wide, bounded).run();
  SettlePool::totals(&pools_after);
  EXPECT_EQ(pools_after, pools_before);
  SearchParameters bad;
  bad.parallel_settle_min_ms = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(bad.validate().find("parallel_settle_min_ms"), std::string::npos) << bad.validate();
  EXPECT_EQ(SearchParameters().validate(), "");
}

}  // namespace core
}  // namespace physics_mapper
