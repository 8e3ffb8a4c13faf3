#include "mesh_benchmark.h"

#include <algorithm>
#include <chrono>
#include <random>
#include <string>
#include <iomanip>
#include <memory>

#include <fstream>
#include <nlohmann/json.hpp>

#include "benchmark_scenes.h"
#include "physics_mapper/mesh/mesh_loader.h"
#include "physics_mapper/core/configuration_search.h"
#include "physics_mapper/core/physics_validator.h"

namespace physics_mapper
{
namespace benchmark
{
namespace
{
using Clock = std::chrono::steady_clock;

/** The box model's primitives replaced by convex hulls of their corners. */
core::ObjectModel asMesh(const core::ObjectModel& model)
{
  core::ObjectModel mesh = model;
  for (core::Primitive& p : mesh.primitives)
  {
    if (p.type != core::Primitive::Type::kBox)
      continue;
    std::vector<Eigen::Vector3d> corners;
    for (int k = 0; k < 8; ++k)
      corners.push_back(0.5 * Eigen::Vector3d((k & 1) ? p.dimensions.x() : -p.dimensions.x(),
                                              (k & 2) ? p.dimensions.y() : -p.dimensions.y(),
                                              (k & 4) ? p.dimensions.z() : -p.dimensions.z()));
    p = core::Primitive::convex(std::make_shared<core::ConvexHull>(core::ConvexHull::fromPoints(corners)), p.pose);
  }
  return mesh;
}

core::Scene asMesh(core::Scene scene)
{
  for (core::SceneObject& o : scene.objects)
    o.model = asMesh(o.model);
  return scene;
}

double seconds(Clock::time_point since)
{
  return std::chrono::duration<double>(Clock::now() - since).count();
}

/** Mean time (us) of one pair depth test of cubes 0 and 1, in contact face to face. */
double pairTestMicros(const core::Scene& scene, int repeats)
{
  core::PhysicsValidator validator(scene, core::PhysicsParameters());
  double sink = 0.0;
  const auto start = Clock::now();
  for (int r = 0; r < repeats; ++r)
    sink += validator.pairDepth(0, 0, 1, 0);
  const double us = 1e6 * seconds(start) / repeats;
  return sink >= 0.0 ? us : -us;
}

/** Mean time (ms) of one full stability test of the first configuration. */
double settleMillis(const core::Scene& scene, int repeats)
{
  core::PhysicsValidator validator(scene, core::PhysicsParameters());
  const std::vector<int> first(scene.objects.size(), 0);
  const auto start = Clock::now();
  for (int r = 0; r < repeats; ++r)
    validator.checkStability(first);
  return 1e3 * seconds(start) / repeats;
}

/** Median time (ms) of an exhaustive fast search. */
double searchMillis(const core::Scene& scene, int repeats, core::SearchResult* result, double budget = 60.0)
{
  core::SearchParameters search;
  search.probability_threshold = 0.0;
  search.max_configurations = 0;
  search.time_budget_sec = budget;
  std::vector<double> times;
  for (int r = 0; r < repeats; ++r)
  {
    const auto start = Clock::now();
    *result = core::ConfigurationSearch(scene, core::PhysicsParameters(), search).run();
    times.push_back(1e3 * seconds(start));
  }
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}
/**
 * The YCB pile of data/ycb/pile.json (written by scripts/make_ycb_scene.py: settled in ODE) on
 * its table, M noisy hypotheses per object with the true pose at a random rank.
 */
bool ycbPile(const std::string& dir, int hypotheses, unsigned seed, core::Scene* scene)
{
  std::ifstream in(dir + "/pile.json");
  if (!in)
    return false;
  const nlohmann::json pile = nlohmann::json::parse(in);
  std::mt19937 rng(seed);
  std::normal_distribution<double> position(0.0, 0.01);
  std::normal_distribution<double> yaw(0.0, 0.03);
  std::uniform_real_distribution<double> weight(0.05, 1.0);
  core::StaticObject table;
  table.id = "table";
  for (const auto& box : pile.at("table"))
  {
    const auto& d = box.at("dimensions");
    const auto& p = box.at("position");
    table.primitives.push_back(core::Primitive::box(d[0], d[1], d[2], core::Pose(Eigen::Vector3d(p[0], p[1], p[2]),
                                                                                   Eigen::Quaterniond::Identity())));
  }
  scene->static_world.objects = { table };
  for (const auto& o : pile.at("objects"))
  {
    core::SceneObject object;
    object.id = o.at("id");
    object.model.name = o.at("mesh");
    object.model.mass = o.at("mass_kg");
    object.model.friction = 0.6;
    object.model.primitives = mesh::MeshLoader::convexParts(
        mesh::MeshLoader::loadFile(dir + "/" + o.at("file").get<std::string>()), Eigen::Vector3d::Ones(), core::Pose(),
        "");
    const auto& p = o.at("pose").at("position");
    const auto& q = o.at("pose").at("orientation");
    const core::Pose truth(Eigen::Vector3d(p[0], p[1], p[2]), Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized());
    const int true_slot = std::uniform_int_distribution<int>(0, hypotheses - 1)(rng);
    for (int h = 0; h < hypotheses; ++h)
    {
      core::Pose pose = truth;
      if (h != true_slot)
      {
        pose.position += Eigen::Vector3d(position(rng), position(rng), position(rng));
        pose.orientation =
            (Eigen::Quaterniond(Eigen::AngleAxisd(yaw(rng), Eigen::Vector3d::UnitZ())) * pose.orientation).normalized();
      }
      object.hypotheses.emplace_back(pose, weight(rng));
    }
    scene->objects.push_back(object);
  }
  return true;
}
}  // namespace

void meshRows(bool quick, std::ostream& out, std::ostream* json)
{
  const int repeats = quick ? 2000 : 20000;
  const int settles = quick ? 10 : 50;
  const HypothesisNoise noise;
  const core::Scene stack = threeCubes("stack", 1, 1, HypothesisNoise{ 0.0, 0.0 });
  const core::Scene mesh_stack = asMesh(stack);
  out << "\nMesh cubes (convex hulls, contact manifold) against boxes, one core:\n";
  const double pair_box = pairTestMicros(stack, repeats);
  const double pair_mesh = pairTestMicros(mesh_stack, repeats);
  out << std::fixed << std::setprecision(2) << "  pair test, cubes face to face: box " << pair_box << " us, convex "
      << pair_mesh << " us (" << std::setprecision(1) << pair_mesh / pair_box << "x)\n";
  const double settle_box = settleMillis(stack, settles);
  const double settle_mesh = settleMillis(mesh_stack, settles);
  out << std::setprecision(2) << "  settle of the 3-cube stack (0.5 s): box " << settle_box << " ms, convex "
      << settle_mesh << " ms (" << std::setprecision(1) << settle_mesh / settle_box << "x)\n";
  const core::Scene pyramid = threeCubes("pyramid", 5, 4, noise);
  core::SearchResult box_result;
  core::SearchResult mesh_result;
  const double search_box = searchMillis(pyramid, quick ? 1 : 5, &box_result);
  const double search_mesh = searchMillis(asMesh(pyramid), quick ? 1 : 5, &mesh_result);
  const bool same = box_result.selected == mesh_result.selected && box_result.valid == mesh_result.valid;
  out << std::setprecision(2) << "  report pyramid M=5 exhaustive (fast): box " << search_box << " ms, convex "
      << search_mesh << " ms, same selection: " << (same ? "yes" : "NO") << "\n";
  // The YCB pile: 8 objects, M = 5, exhaustive.
  core::Scene ycb;
  double ycb_ms = -1.0;
  core::SearchResult ycb_result;
  if (ycbPile(PHYSICS_MAPPER_YCB_DIR, 5, 7, &ycb))
  {
    ycb_ms = searchMillis(ycb, 1, &ycb_result, quick ? 5.0 : 20.0);
    int parts = 0;
    for (const auto& o : ycb.objects)
      parts += static_cast<int>(o.model.primitives.size());
    out << std::setprecision(2) << "  YCB pile, " << ycb.objects.size() << " objects (" << parts
        << " convex parts), M=5 exhaustive (fast): " << ycb_ms << " ms, tested " << ycb_result.configurations_tested
        << ", simulated " << ycb_result.configurations_simulated << ", valid " << (ycb_result.valid ? "yes" : "no")
        << ", finished " << (ycb_result.timed_out ? "no (budget)" : "yes")
        << ", clusters " << ycb_result.clusters << "\n";
  }
  else
  {
    out << "  YCB pile: " << PHYSICS_MAPPER_YCB_DIR << "/pile.json not found (scripts/make_ycb_scene.py)\n";
  }
  if (json)
    *json << "{\"ycb_ms\": " << ycb_ms << ", \"ycb_tested\": " << ycb_result.configurations_tested << ", \"pair_box_us\": " << pair_box << ", \"pair_convex_us\": " << pair_mesh
          << ", \"settle_box_ms\": " << settle_box << ", \"settle_convex_ms\": " << settle_mesh
          << ", \"pyramid_box_ms\": " << search_box << ", \"pyramid_convex_ms\": " << search_mesh
          << ", \"pyramid_same_selection\": " << (same ? "true" : "false") << "}";
}

}  // namespace benchmark
}  // namespace physics_mapper
