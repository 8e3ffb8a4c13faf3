#include "both_cores_benchmark.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <iomanip>
#include <limits>
#include <string>
#include <vector>

#include "benchmark_mapping.h"
#include "benchmark_scenes.h"
#include "benchmark_stats.h"
#include "mesh_benchmark.h"
#include "physics_mapper/core/physics/internal/settle_pool.h"
#include "physics_mapper/core/physics/physics_validator.h"
#include "physics_mapper/core/result/internal/search_result_codec.h"

namespace physics_mapper
{
namespace benchmark
{
namespace
{
using Clock = std::chrono::steady_clock;

/** CPU time (ms) of this process and of its reaped children (the workers); `self_ms` this
 *  process's alone. */
double cpuMs(double* self_ms = nullptr)
{
  const auto ms = [](const timeval& t) { return 1e3 * static_cast<double>(t.tv_sec) + 1e-3 * t.tv_usec; };
  rusage self{}, children{};
  getrusage(RUSAGE_SELF, &self);
  getrusage(RUSAGE_CHILDREN, &children);
  if (self_ms)
    *self_ms = ms(self.ru_utime) + ms(self.ru_stime);
  return ms(self.ru_utime) + ms(self.ru_stime) + ms(children.ru_utime) + ms(children.ru_stime);
}

double sinceMs(Clock::time_point start)
{
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

/** Every field but the wall times and the refinement, which runs after the search under a time
 *  limit (refine_time_limit_sec) and stops at a different iteration on a loaded machine. */
std::string comparable(core::SearchResult r)
{
  r.elapsed_sec = 0.0;
  r.refined_poses.clear();
  r.refined_valid = false;
  r.refine_outcome.clear();
  r.refine_iterations = 0;
  r.refine_elapsed_sec = 0.0;
  return core::SearchResultCodec::encode(r);
}

struct Mode
{
  const char* name;
  int threads;
  double min_ms;  ///< parallel_settle_min_ms
};
/** min_ms < 0: the default (no parallel settles). */
const Mode kModes[] = {{"threads 1", 1, -1.0},
                       {"threads 2, pool always", 2, 0.0},
                       {"threads 2, pool at 1 ms", 2, 1.0},
                       {"threads 2, default", 2, -1.0}};

struct Scene
{
  std::string name;
  std::vector<core::Scene> scenes;  ///< one search each (seeds)
  core::PhysicsParameters physics;
  core::SearchParameters search;
};

struct Figures
{
  std::vector<double> wall_ms;  ///< per repeat, the sum over seeds
  std::vector<double> cpu_ms;
  std::vector<double> main_cpu_ms;  ///< this process alone (the search's own path)
  double max_wall_ms = 0.0;
  core::SettlePool::Stats pool;  ///< summed over repeats
  std::size_t pools = 0;
  std::size_t settles = 0;  ///< component simulations (one repeat)
  std::vector<std::string> results;
};

/** Each mode in turn on each seed, so that a change of the machine's load meets every mode. */
std::vector<Figures> run(const Scene& s, int repeats)
{
  const std::size_t modes = sizeof(kModes) / sizeof(kModes[0]);
  std::vector<Figures> f(modes);
  for (int r = 0; r < repeats; ++r)
  {
    for (Figures& m : f)
    {
      m.wall_ms.push_back(0.0);
      m.cpu_ms.push_back(0.0);
      m.main_cpu_ms.push_back(0.0);
      m.results.clear();
      m.settles = 0;
    }
    for (const core::Scene& scene : s.scenes)
      for (std::size_t m = 0; m < modes; ++m)
      {
        core::SearchParameters search = s.search;
        search.threads = kModes[m].threads;
        search.parallel_settle_min_ms = kModes[m].min_ms;
        std::size_t pools0 = 0, pools1 = 0;
        const core::SettlePool::Stats before = core::SettlePool::totals(&pools0);
        double self0 = 0.0, self1 = 0.0;
        const double c0 = cpuMs(&self0);
        const auto t0 = Clock::now();
        const core::SearchResult result = mapScene(scene, s.physics, search);
        const double ms = sinceMs(t0);
        f[m].cpu_ms.back() += cpuMs(&self1) - c0;
        f[m].main_cpu_ms.back() += self1 - self0;
        f[m].wall_ms.back() += ms;
        f[m].max_wall_ms = std::max(f[m].max_wall_ms, ms);
        const core::SettlePool::Stats after = core::SettlePool::totals(&pools1);
        core::SettlePool::Stats delta = after;
        delta.dispatched -= before.dispatched;
        delta.used -= before.used;
        delta.restopped -= before.restopped;
        delta.unused -= before.unused;
        delta.waits -= before.waits;
        delta.wait_sec -= before.wait_sec;
        delta.failures -= before.failures;
        delta.ahead_here -= before.ahead_here;
        delta.start_sec -= before.start_sec;
        f[m].pool.add(delta);
        f[m].pools += pools1 - pools0;
        f[m].settles += result.component_simulations;
        f[m].results.push_back(comparable(result));
      }
  }
  return f;
}

/** Round trip (us) of one settle through a worker, minus the same settle here; `local_us` the
 *  settle itself (stopped after its first step by a zero bound). */
double roundTripMicros(int repeats, double* local_us)
{
  const core::Scene scene = threeCubes("pyramid", 5, 4, HypothesisNoise());
  core::PhysicsValidator validator(scene, core::PhysicsParameters());
  const std::vector<int> configuration(scene.objects.size(), 0);
  core::SettleLimits limits;
  limits.jitter_bound = 0.0;
  auto t0 = Clock::now();
  for (int r = 0; r < repeats; ++r)
    validator.checkStability(configuration, {}, true, limits);
  *local_us = 1e3 * sinceMs(t0) / repeats;
  core::SettlePool pool(validator, 1, 600.0);
  double through = 0.0;
  int counted = 0;
  for (int r = 0; r < repeats; ++r)
  {
    core::StabilityReport report;
    t0 = Clock::now();
    pool.offer(configuration, {}, true, limits, 1);
    const bool given = pool.take(configuration, {}, true, limits, &report);
    const double us = 1e3 * sinceMs(t0);
    if (given)
    {
      through += us;
      ++counted;
    }
  }
  return counted > 0 ? through / counted - *local_us : -1.0;
}
}  // namespace

bool bothCoresRows(bool quick, int repeats, std::ostream& out)
{
  double local_us = 0.0;
  const double rtt = roundTripMicros(quick ? 200 : 2000, &local_us);
  out << std::fixed << std::setprecision(1) << "\nBoth cores within one cluster (SettlePool):\n"
      << "  round trip of a settle through a worker: " << rtt << " us on top of the settle (" << local_us
      << " us for one step of the report pyramid)\n";

  std::vector<Scene> scenes;
  {
    Scene s;
    s.name = "pyramid M=10 2 cm";
    s.physics.penetration_threshold_m = 0.02;
    HypothesisNoise wide;
    wide.position_sigma_m = 0.02;
    wide.yaw_sigma_rad = 0.0175;
    for (int seed = 1; seed <= (quick ? 3 : 20); ++seed)
      s.scenes.push_back(threeCubes("pyramid", 10, 1000 + seed, wide));
    s.search.max_configurations = 0;
    s.search.time_budget_sec = 60.0;
    s.search.refine.enabled = false;
    s.search.jitter_bound = true;
    scenes.push_back(s);
  }
  for (const char* layout : {"stack", "pyramid"})
  {
    Scene s;
    s.name = std::string("report ") + layout;
    s.scenes.push_back(threeCubes(layout, 5, 4, HypothesisNoise()));
    s.search.probability_threshold = 0.0002;
    s.search.max_configurations = 0;
    s.search.time_budget_sec = 60.0;
    s.search.refine.enabled = false;
    s.search.max_search_memory_mb = 0.0;
    s.search.jitter_bound = true;
    scenes.push_back(s);
  }
  core::Scene ycb;
  if (ycbPile(PHYSICS_MAPPER_YCB_DIR, 5, 7, &ycb))
    for (bool bound : {false, true})
    {
      Scene s;
      s.name = std::string("YCB pile M=5") + (bound ? ", bound" : "");
      s.scenes.push_back(ycb);
      s.search.probability_threshold = 0.0;
      s.search.max_configurations = 0;
      s.search.time_budget_sec = 120.0;
      s.search.refine.enabled = false;
      s.search.jitter_bound = bound;
      scenes.push_back(s);
    }

  bool all_same = true;
  out << "  " << std::left << std::setw(22) << "scene" << std::setw(24) << "mode" << std::right << std::setw(10)
      << "wall ms" << std::setw(9) << "max ms" << std::setw(9) << "CPU ms" << std::setw(9) << "main ms" << std::setw(8)
      << "settles" << std::setw(7) << "pools" << std::setw(8) << "handed" << std::setw(7) << "taken" << std::setw(8)
      << "unused" << std::setw(7) << "here" << std::setw(8) << "waits" << std::setw(9) << "wait ms" << std::setw(8)
      << "fork ms" << std::setw(6) << "same"
      << "\n";
  for (const Scene& s : scenes)
  {
    const std::vector<Figures> figures = run(s, repeats);
    for (std::size_t m = 0; m < figures.size(); ++m)
    {
      const Figures& f = figures[m];
      const bool same = f.results == figures.front().results;
      all_same = all_same && same;
      const double n = static_cast<double>(s.scenes.size());
      const double per = 1.0 / (n * repeats);  // pool counts per search
      out << "  " << std::left << std::setw(22) << s.name << std::setw(24) << kModes[m].name << std::right
          << std::setprecision(1) << std::setw(10) << median(f.wall_ms) / n << std::setw(9) << f.max_wall_ms
          << std::setw(9) << median(f.cpu_ms) / n << std::setw(9) << median(f.main_cpu_ms) / n << std::setw(8)
          << f.settles / n << std::setw(7) << f.pools * per << std::setw(8) << f.pool.dispatched * per << std::setw(7)
          << (f.pool.used + f.pool.restopped) * per << std::setw(8) << f.pool.unused * per << std::setw(7)
          << f.pool.ahead_here * per << std::setw(8) << f.pool.waits * per << std::setw(9)
          << 1e3 * f.pool.wait_sec * per << std::setw(8) << std::setprecision(2)
          << 1e3 * f.pool.start_sec / std::max<double>(1.0, f.pools) << std::setw(6) << (same ? "yes" : "NO") << "\n";
    }
  }
  out << "  (per search; wall and CPU medians of " << repeats
      << " repeats; CPU counts the workers, main ms this process alone;\n"
      << "   handed/taken/unused/here/waits: settles per search, here: run ahead by this process while it waited; wait "
         "ms: this process waiting for workers)\n"
      << "  every result bit-identical to threads 1: " << (all_same ? "yes" : "NO") << "\n";
  return all_same;
}

}  // namespace benchmark
}  // namespace physics_mapper
