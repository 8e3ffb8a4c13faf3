/**
 * @file physics_mapper_benchmark.cpp
 * @brief Runs the `paper` (Algorithm 1 literally) and `fast` strategies side by side on the
 * report's scenes and on random tabletops, and measures how often early stability verdicts
 * agree with the full settle. Prints a table; `--json FILE` also writes the figures.
 *
 * Usage: physics_mapper_benchmark [--repeats R] [--paper-budget S] [--corpus K] [--quick]
 *                                 [--json FILE]
 */
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "benchmark_scenes.h"
#include "physics_mapper/core/configuration_search.h"
#include "physics_mapper/core/physics_validator.h"

using namespace physics_mapper;
using core::SearchParameters;
using core::SearchResult;
using core::Strategy;

namespace
{
struct Case
{
  std::string name;
  core::Scene scene;
  double threshold;
};

struct Run
{
  double median_ms = 0.0;
  SearchResult result;
};

Run measure(const Case& c, Strategy strategy, double budget, int repeats)
{
  SearchParameters search;
  search.strategy = strategy;
  search.probability_threshold = c.threshold;
  search.time_budget_sec = budget;
  search.max_configurations = 0;
  search.refine.enabled = false;  // the search alone; refinement is measured apart (refinementRows)
  std::vector<double> times;
  Run run;
  for (int r = 0; r < repeats; ++r)
  {
    const auto start = std::chrono::steady_clock::now();
    run.result = core::ConfigurationSearch(c.scene, core::PhysicsParameters(), search).run();
    times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    if (run.result.timed_out)
      break;  // a search cut by its budget takes the budget every time
  }
  std::sort(times.begin(), times.end());
  run.median_ms = times[times.size() / 2];
  return run;
}

bool sameTraceOrder(const SearchResult& a, const SearchResult& b)
{
  if (a.trace.size() != b.trace.size())
    return false;
  for (std::size_t k = 0; k < a.trace.size(); ++k)
    if (a.trace[k].ranks != b.trace[k].ranks || a.trace[k].outcome != b.trace[k].outcome)
      return false;
  return true;
}

std::string json(const std::string& s)
{
  return "\"" + s + "\"";
}

/** Random collision-free 3-cube configurations near a stack or a pyramid (the corpus of
 *  docs/performance.md): the early verdict against the full settle. */
struct Agreement
{
  int total = 0;
  int agree = 0;
  double full_ms = 0.0;
  double early_ms = 0.0;
  double full_steps = 0.0;
  double early_steps = 0.0;
};

void compareVerdicts(core::PhysicsValidator& v, const std::vector<int>& c, Agreement& a)
{
  const auto t0 = std::chrono::steady_clock::now();
  const core::StabilityReport full = v.checkStability(c);
  const auto t1 = std::chrono::steady_clock::now();
  const core::StabilityReport early = v.checkStability(c, {}, true);
  const auto t2 = std::chrono::steady_clock::now();
  ++a.total;
  a.agree += full.stable == early.stable ? 1 : 0;
  a.full_ms += std::chrono::duration<double, std::milli>(t1 - t0).count();
  a.early_ms += std::chrono::duration<double, std::milli>(t2 - t1).count();
  a.full_steps += full.steps;
  a.early_steps += early.steps;
}

Agreement randomCorpus(int count, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Agreement a;
  const double sigmas[] = {0.002, 0.005, 0.01, 0.02};
  while (a.total < count)
  {
    const int kind = static_cast<int>(rng() % 4);
    const double sigma = sigmas[rng() % 4];
    std::normal_distribution<double> n(0.0, sigma);
    std::normal_distribution<double> r(0.0, 2.0 * sigma);
    std::vector<Eigen::Vector3d> c;
    if (kind == 0)
      c = {{0, 0, 0.1}, {0, 0, 0.3}, {0, 0, 0.5}};
    else if (kind == 1)
      c = {{-0.101, 0, 0.1}, {0.101, 0, 0.1}, {0, 0, 0.3}};
    else if (kind == 2)  // pyramid, top cube anywhere from well supported to off the edge
      c = {{-0.101, 0, 0.1}, {0.101, 0, 0.1}, {(unit(rng) - 0.5) * 0.5, 0, 0.3}};
    else  // leaning tower
      c = {{0, 0, 0.1}, {(unit(rng) - 0.5) * 0.3, 0, 0.3}, {(unit(rng) - 0.5) * 0.3, 0, 0.5}};
    core::Scene scene;
    for (std::size_t i = 0; i < c.size(); ++i)
    {
      core::SceneObject o;
      o.id = "cube_" + std::to_string(i);
      o.model = core::ObjectModel::cube("cube_20cm", 0.2, 1.0);
      const Eigen::Quaterniond q = Eigen::AngleAxisd(r(rng), Eigen::Vector3d::UnitZ()) *
                                   Eigen::AngleAxisd(r(rng), Eigen::Vector3d::UnitX()) *
                                   Eigen::AngleAxisd(r(rng), Eigen::Vector3d::UnitY());
      o.hypotheses.emplace_back(core::Pose(c[i] + Eigen::Vector3d(n(rng), n(rng), 0.5 * n(rng)), q.normalized()), 1.0);
      scene.objects.push_back(o);
    }
    core::PhysicsValidator v(scene, core::PhysicsParameters());
    if (v.checkVolumeSeparation({0, 0, 0}).separated)
      compareVerdicts(v, {0, 0, 0}, a);
  }
  return a;
}

/** Every collision-free configuration of the report's 3-cube scenes over `seeds` seeds. */
Agreement reportScenes(int seeds)
{
  Agreement a;
  for (const char* layout : {"stack", "pyramid"})
    for (int s = 1; s <= seeds; ++s)
    {
      core::PhysicsValidator v(benchmark::threeCubes(layout, 5, s, benchmark::HypothesisNoise()),
                               core::PhysicsParameters());
      for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 5; ++j)
          for (int k = 0; k < 5; ++k)
            if (v.checkVolumeSeparation({i, j, k}, true).separated)
              compareVerdicts(v, {i, j, k}, a);
    }
  return a;
}
/** Time the refinement adds after the `fast` search (median over repeats), per case. */
void refinementRows(const std::vector<Case>& cases, int repeats)
{
  std::cout << "\nRefinement after the fast search (median ms over " << repeats << " runs):\n"
            << std::left << std::setw(22) << "scene" << std::right << std::setw(11) << "search ms" << std::setw(11)
            << "refine ms" << std::setw(8) << "ratio" << std::setw(7) << "iters" << std::setw(9) << "refined"
            << "  outcome\n";
  for (const Case& c : cases)
  {
    SearchParameters search;
    search.probability_threshold = c.threshold;
    search.time_budget_sec = 60.0;
    search.max_configurations = 0;
    std::vector<double> search_ms;
    std::vector<double> refine_ms;
    SearchResult r;
    for (int k = 0; k < repeats; ++k)
    {
      r = core::ConfigurationSearch(c.scene, core::PhysicsParameters(), search).run();
      refine_ms.push_back(1000.0 * r.refine_elapsed_sec);
      search_ms.push_back(1000.0 * (r.elapsed_sec - r.refine_elapsed_sec));
    }
    std::sort(search_ms.begin(), search_ms.end());
    std::sort(refine_ms.begin(), refine_ms.end());
    const double s = search_ms[search_ms.size() / 2];
    const double f = refine_ms[refine_ms.size() / 2];
    std::cout << std::left << std::setw(22) << c.name << std::right << std::fixed << std::setprecision(2)
              << std::setw(11) << s << std::setw(11) << f << std::setw(8) << f / std::max(s, 1e-6) << std::setw(7)
              << r.refine_iterations << std::setw(9) << (r.refined_valid ? "valid" : "invalid") << "  "
              << r.refine_outcome << "\n";
  }
}
}  // namespace

int main(int argc, char** argv)
{
  int repeats = 5;
  double paper_budget = 10.0;
  int corpus = 1000;
  bool quick = false;
  std::string json_path;
  for (int k = 1; k < argc; ++k)
  {
    const std::string arg = argv[k];
    if (arg == "--quick")
      quick = true;
    else if (k + 1 < argc && arg == "--repeats")
      repeats = std::max(1, std::atoi(argv[++k]));
    else if (k + 1 < argc && arg == "--paper-budget")
      paper_budget = std::atof(argv[++k]);
    else if (k + 1 < argc && arg == "--corpus")
      corpus = std::atoi(argv[++k]);
    else if (k + 1 < argc && arg == "--json")
      json_path = argv[++k];
    else
    {
      std::cerr << "usage: " << argv[0]
                << " [--repeats R] [--paper-budget S] [--corpus K] [--quick] [--json FILE]\n";
      return 2;
    }
  }
  if (quick)
  {
    repeats = 1;
    paper_budget = std::min(paper_budget, 2.0);
    corpus = std::min(corpus, 200);
  }

  const benchmark::HypothesisNoise noise;
  std::vector<Case> cases;
  cases.push_back({"report stack", benchmark::threeCubes("stack", 5, 4, noise), 0.0002});
  cases.push_back({"report pyramid", benchmark::threeCubes("pyramid", 5, 4, noise), 0.0002});
  cases.push_back({"sphere in groove", benchmark::sphereInGroove(5, 1), 0.0});
  for (int n : {5, 10, 20, 50})
    for (int m : {5, 10})
    {
      if (quick && n > 10)
        continue;
      cases.push_back({"tabletop N=" + std::to_string(n) + " M=" + std::to_string(m),
                       benchmark::tabletop(n, m, 100 + n, noise), 0.0});
    }

  std::ostringstream records;
  std::cout << std::left << std::setw(22) << "scene" << std::right << std::setw(4) << "N" << std::setw(4) << "M"
            << std::setw(8) << "T" << std::setw(7) << "strat" << std::setw(11) << "median ms" << std::setw(10)
            << "tested" << std::setw(8) << "sims" << std::setw(9) << "comp." << std::setw(9) << "coll." << std::setw(5)
            << "done" << std::setw(9) << "J (m)" << std::setw(6) << "valid" << std::setw(9) << "paper/f" << std::setw(7)
            << "agree" << "\n";
  bool all_agree = true;
  for (const Case& c : cases)
  {
    const Run fast = measure(c, Strategy::kFast, 60.0, repeats);
    const Run paper = measure(c, Strategy::kPaper, paper_budget, repeats);
    const bool both = !fast.result.timed_out && !paper.result.timed_out;
    std::string agree = "-";
    if (both)
    {
      bool same = fast.result.selected == paper.result.selected && fast.result.valid == paper.result.valid;
      if (fast.result.clusters == 1)
        same = same && sameTraceOrder(fast.result, paper.result);
      agree = same ? "yes" : "NO";
      all_agree = all_agree && same;
    }
    const double ratio = paper.median_ms / std::max(fast.median_ms, 1e-6);
    for (const Run* r : {&paper, &fast})
    {
      const bool is_fast = r == &fast;
      const SearchResult& s = r->result;
      std::cout << std::left << std::setw(22) << c.name << std::right << std::setw(4) << c.scene.objects.size()
                << std::setw(4) << c.scene.objects.front().hypotheses.size() << std::setw(8) << std::defaultfloat
                << c.threshold
                << std::setw(7) << (is_fast ? "fast" : "paper") << std::setw(11) << std::fixed << std::setprecision(2)
                << r->median_ms << std::setw(10) << s.configurations_tested << std::setw(8)
                << s.configurations_simulated << std::setw(9) << s.component_simulations << std::setw(9)
                << s.collision_tests << std::setw(5) << (s.timed_out ? "no" : "yes") << std::setw(9)
                << std::setprecision(4) << s.jitter << std::setw(6) << (s.valid ? "yes" : "no") << std::setw(9)
                << std::setprecision(1) << (is_fast ? ratio : 1.0) << std::setw(7) << (is_fast ? agree : "")
                << "\n";
      records << (records.tellp() > 0 ? ",\n" : "") << "  {\"scene\": " << json(c.name)
              << ", \"objects\": " << c.scene.objects.size()
              << ", \"hypotheses\": " << c.scene.objects.front().hypotheses.size() << ", \"threshold\": " << c.threshold
              << ", \"strategy\": " << json(is_fast ? "fast" : "paper") << ", \"median_ms\": " << r->median_ms
              << ", \"tested\": " << s.configurations_tested << ", \"simulated\": " << s.configurations_simulated
              << ", \"component_simulations\": " << s.component_simulations
              << ", \"collision_tests\": " << s.collision_tests << ", \"clusters\": " << s.clusters
              << ", \"finished\": " << (s.timed_out ? "false" : "true") << ", \"jitter\": " << s.jitter
              << ", \"valid\": " << (s.valid ? "true" : "false") << ", \"ratio_paper_over_fast\": " << ratio
              << ", \"agree\": " << json(agree) << "}";
    }
  }

  refinementRows(cases, repeats);

  // Stability throughput on the 3-cube pyramid and agreement of the early verdicts.
  const Agreement random = randomCorpus(corpus, 1);
  const Agreement report = reportScenes(quick ? 3 : 20);
  std::cout << std::setprecision(2) << "\nEarly verdicts vs full settle:\n"
            << "  random 3-cube corpus: " << random.agree << "/" << random.total << " agree ("
            << 100.0 * random.agree / random.total << "%), " << random.early_steps / random.total << " vs "
            << random.full_steps / random.total << " steps per configuration\n"
            << "  report's scenes (" << (quick ? 3 : 20) << " seeds each, every collision-free configuration): "
            << report.agree << "/" << report.total << " agree (" << 100.0 * report.agree / report.total << "%)\n"
            << "Stability throughput on one core (3-cube configurations per second): early verdicts "
            << std::setprecision(0) << 1000.0 * random.total / random.early_ms << ", full settle "
            << 1000.0 * random.total / random.full_ms << "\n"
            << "Both strategies agree wherever both finish: " << (all_agree ? "yes" : "NO") << "\n";

  if (!json_path.empty())
  {
    std::ofstream out(json_path);
    out << "{\n\"cases\": [\n" << records.str() << "\n],\n\"agreement\": {\"random_total\": " << random.total
        << ", \"random_agree\": " << random.agree << ", \"report_total\": " << report.total
        << ", \"report_agree\": " << report.agree << ", \"early_steps\": " << random.early_steps / random.total
        << ", \"full_steps\": " << random.full_steps / random.total
        << ", \"early_per_sec\": " << 1000.0 * random.total / random.early_ms
        << ", \"full_per_sec\": " << 1000.0 * random.total / random.full_ms << "}\n}\n";
  }
  return all_agree ? 0 : 1;
}
