/**
 * @file physics_mapper_tree.cpp
 * @brief Solves the report's 3-cube scenes (Sec. IV-B) from the command line and prints the
 * branch-and-bound tree the way Fig. 4 draws it: code, probability and outcome or jitter per
 * configuration, in expansion order.
 *
 * Usage: physics_mapper_tree [--scene stack|pyramid] [--hypotheses M] [--seed S]
 *          [--threshold T] [--noise SIGMA_M] [--strategy fast|paper]
 *          [--selection min_jitter|max_probability]
 */
#include <algorithm>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "physics_mapper/core/common/input_error.h"
#include "physics_mapper/core/result/configuration_code.h"
#include "physics_mapper/core/search/configuration_search.h"

using namespace physics_mapper::core;

namespace
{
struct Options
{
  std::string scene = "stack";
  int hypotheses = 5;
  unsigned seed = 4;
  double threshold = 0.0002;  // Fig. 4
  double noise = 0.02;        // m, per axis
  std::string strategy = "fast";
  std::string selection = "min_jitter";
};

int usage(const char* argv0)
{
  std::cerr << "usage: " << argv0
            << " [--scene stack|pyramid] [--hypotheses M] [--seed S] [--threshold T]"
               " [--noise SIGMA_M] [--strategy fast|paper] [--selection min_jitter|max_probability]\n";
  return 2;
}

/** The command line into `o`; false on an unknown option or a missing value. */
bool parseOptions(int argc, char** argv, Options* o)
{
  for (int k = 1; k < argc; ++k)
  {
    const std::string arg = argv[k];
    if (k + 1 >= argc)
      return false;
    const std::string value = argv[++k];
    if (arg == "--scene")
      o->scene = value;
    else if (arg == "--hypotheses")
      o->hypotheses = std::atoi(value.c_str());
    else if (arg == "--seed")
      o->seed = static_cast<unsigned>(std::strtoul(value.c_str(), nullptr, 10));
    else if (arg == "--threshold")
      o->threshold = std::atof(value.c_str());
    else if (arg == "--noise")
      o->noise = std::atof(value.c_str());
    else if (arg == "--strategy")
      o->strategy = value;
    else if (arg == "--selection")
      o->selection = value;
    else
      return false;
  }
  return true;
}

/** The search `o` asks for; false on a value out of range. */
bool searchParameters(const Options& o, SearchParameters* search)
{
  if ((o.scene != "stack" && o.scene != "pyramid") || o.hypotheses < 1 || o.hypotheses > 9 ||
      !parseStrategy(o.strategy, &search->strategy) || !parseSelection(o.selection, &search->selection))
    return false;
  search->probability_threshold = o.threshold;
  search->time_budget_sec = 60.0;
  search->max_configurations = 0;
  return true;
}

/** Ground truth of Sec. IV-B: 20 cm cubes, either a column or a pyramid of three. */
std::vector<Eigen::Vector3d> truth(const std::string& scene)
{
  if (scene == "pyramid")
    return {{-0.101, 0, 0.1}, {0.101, 0, 0.1}, {0, 0, 0.3}};
  return {{0, 0, 0.1}, {0, 0, 0.3}, {0, 0, 0.5}};
}

std::string outcome(const TraceEntry& e)
{
  std::ostringstream out;
  switch (e.outcome)
  {
    case Outcome::kValid:
      out << "J=" << std::fixed << std::setprecision(4) << e.jitter;
      break;
    case Outcome::kCollision:
      out << "Invalid (" << e.detail << ")";
      break;
    case Outcome::kUnstable:
    case Outcome::kMismatch:
    case Outcome::kBounded:
      out << "Invalid (" << e.detail << ")";
      break;
  }
  if (!e.expanded)
    out << " [bounded: p < T]";
  return out.str();
}
/**
 * Hypotheses as a particle filter would give them: noisy copies of the truth with random weights
 * normalised per object; the true pose is among them at a random rank.
 */
Scene hypothesisScene(const Options& o)
{
  std::mt19937 rng(o.seed);
  std::normal_distribution<double> noise(0.0, o.noise);
  std::uniform_real_distribution<double> weight(0.05, 1.0);
  Scene scene;
  const std::vector<Eigen::Vector3d> centres = truth(o.scene);
  for (std::size_t i = 0; i < centres.size(); ++i)
  {
    SceneObject object;
    object.id = "cube_" + std::to_string(i + 1);
    object.model = ObjectModel::cube("cube_20cm", 0.2, 1.0);
    std::uniform_int_distribution<int> true_slot(0, o.hypotheses - 1);
    const int slot = true_slot(rng);
    double sum = 0.0;
    for (int h = 0; h < o.hypotheses; ++h)
    {
      Eigen::Vector3d p = centres[i];
      if (h != slot)
        p += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      const double w = weight(rng);
      sum += w;
      object.hypotheses.emplace_back(Pose(p, Eigen::Quaterniond::Identity()), w);
    }
    for (Hypothesis& h : object.hypotheses)
      h.probability /= sum;
    scene.objects.push_back(object);
  }
  return scene;
}

/** The scene's line and each object's hypotheses by rank. */
void printHypotheses(const Options& o, const Scene& scene)
{
  std::cout << "Scene: " << o.scene << " of three 20 cm cubes, " << o.hypotheses << " hypotheses per object (seed "
            << o.seed << "), T = " << o.threshold << ", strategy " << o.strategy << ", selection " << o.selection
            << "\n\nHypotheses by rank (p, position in m):\n";
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
  {
    std::vector<const Hypothesis*> sorted;
    for (const Hypothesis& h : scene.objects[i].hypotheses)
      sorted.push_back(&h);
    std::stable_sort(sorted.begin(), sorted.end(),
                     [](const Hypothesis* a, const Hypothesis* b) { return a->probability > b->probability; });
    std::cout << "  " << scene.objects[i].id << ":";
    for (std::size_t r = 0; r < sorted.size(); ++r)
      std::cout << "  h" << r + 1 << " p=" << std::fixed << std::setprecision(3) << sorted[r]->probability << " ("
                << std::setprecision(3) << sorted[r]->pose.position.x() << "," << sorted[r]->pose.position.y() << ","
                << sorted[r]->pose.position.z() << ")";
    std::cout << "\n";
  }
}

/** The branch-and-bound tree of a trace: entries by index into the trace. */
struct Tree
{
  std::vector<std::vector<std::size_t>> children;
  std::vector<std::size_t> roots;
};

/** A node hangs under the first expanded configuration that queued it, i.e. the earliest-taken
 *  expanded parent (one rank lower in one object). */
Tree rebuildTree(const std::vector<TraceEntry>& trace)
{
  std::map<std::vector<int>, std::size_t> position;
  for (std::size_t k = 0; k < trace.size(); ++k)
    position[trace[k].ranks] = k;
  Tree tree;
  tree.children.resize(trace.size());
  for (std::size_t k = 0; k < trace.size(); ++k)
  {
    const std::vector<int>& ranks = trace[k].ranks;
    std::size_t parent = trace.size();
    for (std::size_t i = 0; i < ranks.size(); ++i)
    {
      if (ranks[i] == 0)
        continue;
      std::vector<int> p = ranks;
      --p[i];
      const auto it = position.find(p);
      if (it != position.end() && trace[it->second].expanded && it->second < parent)
        parent = it->second;
    }
    if (parent == trace.size())
      tree.roots.push_back(k);
    else
      tree.children[parent].push_back(k);
  }
  return tree;
}

/** Entry `k` and, indented below it, its subtree. */
void drawSubtree(const std::vector<TraceEntry>& trace, const Tree& tree, std::size_t k, const std::string& prefix,
                 bool last)
{
  const TraceEntry& e = trace[k];
  std::cout << prefix << (prefix.empty() ? "" : (last ? "`-- " : "|-- ")) << ConfigurationCode::format(e.ranks) << "  ["
            << k + 1 << "]  p=" << std::scientific << std::setprecision(3) << e.probability << "  " << outcome(e)
            << "\n";
  const std::string next = prefix + (prefix.empty() ? "    " : (last ? "    " : "|   "));
  const std::vector<std::size_t>& children = tree.children[k];
  for (std::size_t c = 0; c < children.size(); ++c)
    drawSubtree(trace, tree, children[c], next.empty() ? "    " : next, c + 1 == children.size());
}

/** The tree, the expansion order and what the search selected. */
void printResult(const SearchResult& result, const SearchParameters& search)
{
  std::cout << "\nBranch-and-bound tree (Fig. 4 style; [n] = expansion order):\n";
  const Tree tree = rebuildTree(result.trace);
  for (std::size_t r : tree.roots)
    drawSubtree(result.trace, tree, r, "", true);

  std::cout << "\nExpansion order:";
  for (const TraceEntry& e : result.trace)
    std::cout << " " << ConfigurationCode::format(e.ranks);
  std::cout << "\n\n";
  if (result.valid)
    std::cout << "Selected " << ConfigurationCode::format(result.selected_ranks) << " (p=" << std::scientific
              << std::setprecision(3) << result.probability << ", J=" << std::fixed << std::setprecision(4)
              << result.jitter << " m): the valid configuration with "
              << (search.selection == Selection::kMinJitter ? "least total jitter" : "highest probability") << ".\n";
  else
    std::cout << "No valid configuration; most probable collision-free fallback "
              << ConfigurationCode::format(result.selected_ranks) << ".\n";
  std::cout << "Tested " << result.configurations_tested << ", simulated " << result.configurations_simulated
            << ", rejected " << result.rejected_collision << " by collision and " << result.rejected_unstable
            << " as unstable, " << result.collision_tests << " pair tests, " << std::fixed << std::setprecision(3)
            << result.elapsed_sec * 1000.0 << " ms.\n";
}
}  // namespace

int main(int argc, char** argv)
{
  Options o;
  SearchParameters search;
  if (!parseOptions(argc, argv, &o) || !searchParameters(o, &search))
    return usage(argv[0]);
  const Scene scene = hypothesisScene(o);
  SearchResult result;
  try
  {
    result = ConfigurationSearch(scene, PhysicsParameters(), search).run();
  }
  catch (const InputError& e)
  {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  printHypotheses(o, scene);
  printResult(result, search);
  return 0;
}
