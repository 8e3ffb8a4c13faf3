/**
 * @file depth_benchmark.cpp
 * @brief Speed of the depth term (visual validation): rendering one hypothesis layer, scoring
 * one configuration from its layers, and the search with the depth term against without, on
 * the report's scenes and a tabletop. One core (Embree with one thread). Prints a table.
 *
 * Columns: layer_ms, one hypothesis layer over its bound in the region (as DepthLayers renders
 * it); full_ms, the same over every pixel of the image; cells, the region of interest; score_us,
 * DepthFit::score of one configuration; build_ms, DepthFit construction (all layers); plain_ms
 * and depth_ms, the search without and with the depth term (build included), interleaved;
 * search_ms, depth_ms without the build; same, whether both selected the same configuration
 * (the image shows the plain search's selection).
 *
 * Usage: physics_mapper_depth_benchmark [--repeats R] [--width W --height H --stride S]
 */
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "benchmark_mapping.h"
#include "benchmark_scenes.h"
#include "benchmark_stats.h"
#include "physics_mapper/core/depth/depth_fit.h"

using namespace physics_mapper;
using benchmark::median;
/** CPU time of this thread (s): on a machine shared with other work, wall time would count the
 *  time the scheduler gave to others. Embree runs with one thread, on this one. */
struct Clock
{
  using time_point = double;
  static double now()
  {
    timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  }
};

namespace
{
struct Case
{
  std::string name;
  core::Scene scene;
  double threshold;
};

double ms(Clock::time_point a, Clock::time_point b)
{
  return 1000.0 * (b - a);
}

/** What the camera would see of `selected`, with noise (sigma 1.5 mm at 1 m, growing with the
 *  square of the depth) and 5 % of the pixels missing. */
core::DepthImage observation(const core::Scene& scene, const core::DepthCamera& camera,
                             const std::vector<int>& selected)
{
  core::DepthImage flat;
  flat.width = camera.width;
  flat.height = camera.height;
  flat.depth.assign(static_cast<std::size_t>(camera.width) * camera.height, 1.0F);
  core::DepthFit renderer(scene, camera, flat);
  core::DepthImage image = renderer.renderImage(selected);
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (float& d : image.depth)
    if (d > 0.0F)
      d = u(rng) < 0.05 ? 0.0F : static_cast<float>(d + 0.0015 * d * d * n(rng));
  return image;
}
struct Options
{
  int repeats = 5;
  int width = 160;
  int height = 120;
  int stride = 1;
};

/** The command line into `o`; false on an unknown option. */
bool parseOptions(int argc, char** argv, Options* o)
{
  for (int k = 1; k + 1 < argc; k += 2)
  {
    const std::string a = argv[k];
    const int value = std::atoi(argv[k + 1]);
    if (a == "--repeats")
      o->repeats = std::max(1, value);
    else if (a == "--width")
      o->width = value;
    else if (a == "--height")
      o->height = value;
    else if (a == "--stride")
      o->stride = value;
    else
      return false;
  }
  return true;
}

std::vector<Case> cases()
{
  const benchmark::HypothesisNoise noise;
  std::vector<Case> out;
  out.push_back({"report stack", benchmark::threeCubes("stack", 5, 4, noise), 0.0002});
  out.push_back({"report pyramid", benchmark::threeCubes("pyramid", 5, 4, noise), 0.0002});
  out.push_back({"sphere in groove", benchmark::sphereInGroove(10, 4), 0.0});
  out.push_back({"tabletop 6x5", benchmark::tabletop(6, 5, 4, noise), 0.001});
  return out;
}

/** A camera on a stand 1.6 m from the centre of the scene's hypotheses, looking down at it. */
core::DepthCamera cameraFor(const core::Scene& scene, const Options& o)
{
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  int count = 0;
  for (const core::SceneObject& obj : scene.objects)
    for (const core::Hypothesis& h : obj.hypotheses)
    {
      centre += h.pose.position;
      ++count;
    }
  centre /= std::max(1, count);
  return core::DepthCamera::lookAt(centre + Eigen::Vector3d(1.1, -0.9, 0.8), centre, o.width, o.height, 1.0);
}

/** The medians of one case's row. */
struct Row
{
  int layers = 0;
  double layer_ms = 0.0;
  double full_ms = 0.0;
  std::size_t cells = 0;
  double score_us = 0.0;
  double build_ms = 0.0;
  double plain_ms = 0.0;
  double depth_ms = 0.0;
  double search_ms = 0.0;
  bool same = false;
};

/** One hypothesis layer: each hypothesis over its own bound in the region, and over the whole
 *  image (every ray cast), mean per layer. */
void layerTimes(const Case& c, const core::DepthCamera& camera, const Options& o, Row* row)
{
  core::DepthRenderer renderer(camera);
  const core::PixelGrid grid = renderer.fullGrid(o.stride);
  core::CellRect all;
  all.columns = grid.columns;
  all.rows = grid.rows;
  std::vector<float> buffer(grid.size());
  std::vector<int> models;
  for (const core::SceneObject& obj : c.scene.objects)
  {
    models.push_back(renderer.addModel(obj.model.primitives));
    row->layers += static_cast<int>(obj.hypotheses.size());
  }
  std::vector<double> bound_ms, full_ms;
  for (int r = 0; r < o.repeats; ++r)
  {
    Clock::time_point t0 = Clock::now();
    for (std::size_t k = 0; k < c.scene.objects.size(); ++k)
      for (const core::Hypothesis& h : c.scene.objects[k].hypotheses)
      {
        const core::CellRect cells = renderer.project(h.pose.position, c.scene.objects[k].model.boundingRadius(), grid);
        renderer.render(models[k], h.pose, grid, cells, buffer.data());
      }
    Clock::time_point t1 = Clock::now();
    for (std::size_t k = 0; k < c.scene.objects.size(); ++k)
      for (const core::Hypothesis& h : c.scene.objects[k].hypotheses)
        renderer.render(models[k], h.pose, grid, all, buffer.data());
    Clock::time_point t2 = Clock::now();
    bound_ms.push_back(ms(t0, t1) / row->layers);
    full_ms.push_back(ms(t1, t2) / row->layers);
  }
  row->layer_ms = median(bound_ms);
  row->full_ms = median(full_ms);
}

/** The search without the depth term, then with it (layers rendered inside the timing),
 *  interleaved so that both see the same load of the machine; `with` gets the last search with
 *  the depth term. */
void searchTimes(const Case& c, const core::DepthCamera& camera, const core::DepthImage& image,
                 const core::SearchParameters& plain, const core::DepthFitParameters& fit_parameters, const Options& o,
                 Row* row, core::SearchResult* with)
{
  std::vector<double> plain_ms, depth_ms, build_ms, search_ms;
  core::SearchResult without;
  for (int r = 0; r < o.repeats; ++r)
  {
    Clock::time_point t0 = Clock::now();
    without = benchmark::mapScene(c.scene, core::PhysicsParameters(), plain);
    plain_ms.push_back(ms(t0, Clock::now()));

    t0 = Clock::now();
    const core::DepthFit fit(c.scene, camera, image, fit_parameters);
    build_ms.push_back(ms(t0, Clock::now()));
    core::SearchParameters depth = plain;
    depth.selection = core::Selection::kBestFit;
    *with = benchmark::mapScene(c.scene, core::PhysicsParameters(), depth, &fit);
    depth_ms.push_back(ms(t0, Clock::now()));
    search_ms.push_back(depth_ms.back() - build_ms.back());
    row->cells = fit.layers().grid().size();
  }
  row->plain_ms = median(plain_ms);
  row->depth_ms = median(depth_ms);
  row->build_ms = median(build_ms);
  row->search_ms = median(search_ms);
  row->same = with->selected == without.selected;
}

/** Scoring one configuration (`selected`) from its layers, mean over many calls. */
void scoreTimes(const Case& c, const core::DepthFit& fit, const std::vector<int>& selected, const Options& o, Row* row)
{
  std::vector<int> objects(c.scene.objects.size());
  for (std::size_t k = 0; k < objects.size(); ++k)
    objects[k] = static_cast<int>(k);
  const int calls = 2000;
  double sink = 0.0;
  std::vector<double> score_us;
  for (int r = 0; r < o.repeats; ++r)
  {
    const Clock::time_point t0 = Clock::now();
    for (int k = 0; k < calls; ++k)
      sink += fit.score(objects, selected);
    score_us.push_back(1000.0 * ms(t0, Clock::now()) / calls);
  }
  row->score_us = median(score_us);
  if (sink < 0.0)
    std::printf("impossible\n");
}

/** One case's row: the layers' cost, the searches', and the score's. */
Row measure(const Case& c, const Options& o)
{
  const core::DepthCamera camera = cameraFor(c.scene, o);
  Row row;
  layerTimes(c, camera, o, &row);
  core::SearchParameters plain;
  plain.probability_threshold = c.threshold;
  plain.time_budget_sec = 60.0;
  plain.max_configurations = 0;
  const core::SearchResult selection = benchmark::mapScene(c.scene, core::PhysicsParameters(), plain);
  core::DepthFitParameters fit_parameters;
  fit_parameters.stride = o.stride;
  const core::DepthImage image = observation(c.scene, camera, selection.selected);
  core::SearchResult with;
  searchTimes(c, camera, image, plain, fit_parameters, o, &row, &with);
  const core::DepthFit fit(c.scene, camera, image, fit_parameters);
  scoreTimes(c, fit, with.selected, o, &row);
  return row;
}
}  // namespace

int main(int argc, char** argv)
{
  Options o;
  if (!parseOptions(argc, argv, &o))
  {
    std::fprintf(stderr, "usage: %s [--repeats R] [--width W --height H --stride S]\n", argv[0]);
    return 2;
  }
  std::printf("camera %dx%d, stride %d, %d repeats (medians of this thread's CPU time)\n", o.width, o.height, o.stride,
              o.repeats);
  std::printf("%-17s %6s %9s %9s %6s %9s %9s %9s %9s %6s %5s %9s\n", "scene", "layers", "layer_ms", "full_ms", "cells",
              "score_us", "build_ms", "plain_ms", "depth_ms", "ratio", "same", "search_ms");
  for (const Case& c : cases())
  {
    const Row row = measure(c, o);
    std::printf("%-17s %6d %9.3f %9.3f %6zu %9.2f %9.2f %9.1f %9.1f %6.2f %5s %9.1f\n", c.name.c_str(), row.layers,
                row.layer_ms, row.full_ms, row.cells, row.score_us, row.build_ms, row.plain_ms, row.depth_ms,
                row.depth_ms / row.plain_ms, row.same ? "yes" : "no", row.search_ms);
  }
  return 0;
}
