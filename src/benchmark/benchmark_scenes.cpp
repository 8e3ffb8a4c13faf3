#include "benchmark_scenes.h"

#include <cmath>

namespace physics_mapper
{
namespace benchmark
{
namespace
{
using core::Hypothesis;
using core::ObjectModel;
using core::Pose;
using core::Scene;
using core::SceneObject;

/** Adds an object whose true pose is among M noisy hypotheses, at a random rank: weights are
 *  drawn at random and normalised, as a particle filter's would be. */
void addObject(Scene& scene, const std::string& id, const ObjectModel& model, const Pose& truth, int hypotheses,
               const HypothesisNoise& noise, std::mt19937& rng)
{
  std::normal_distribution<double> position(0.0, noise.position_sigma_m);
  std::normal_distribution<double> yaw(0.0, noise.yaw_sigma_rad);
  std::uniform_real_distribution<double> weight(0.05, 1.0);
  std::uniform_int_distribution<int> slot(0, hypotheses - 1);
  SceneObject object;
  object.id = id;
  object.model = model;
  const int true_slot = slot(rng);
  double sum = 0.0;
  for (int h = 0; h < hypotheses; ++h)
  {
    Pose p = truth;
    if (h != true_slot)
    {
      p.position += Eigen::Vector3d(position(rng), position(rng), position(rng));
      p.orientation =
          (Eigen::Quaterniond(Eigen::AngleAxisd(yaw(rng), Eigen::Vector3d::UnitZ())) * p.orientation).normalized();
    }
    const double w = weight(rng);
    sum += w;
    object.hypotheses.emplace_back(p, w);
  }
  for (Hypothesis& h : object.hypotheses)
    h.probability /= sum;
  scene.objects.push_back(object);
}
}  // namespace

core::Scene threeCubes(const std::string& layout, int hypotheses, unsigned seed, const HypothesisNoise& noise)
{
  std::mt19937 rng(seed);
  Scene scene;
  const std::vector<Eigen::Vector3d> centres =
      layout == "pyramid" ? std::vector<Eigen::Vector3d>{{-0.101, 0, 0.1}, {0.101, 0, 0.1}, {0, 0, 0.3}}
                          : std::vector<Eigen::Vector3d>{{0, 0, 0.1}, {0, 0, 0.3}, {0, 0, 0.5}};
  for (std::size_t i = 0; i < centres.size(); ++i)
    addObject(scene, "cube_" + std::to_string(i + 1), ObjectModel::cube("cube_20cm", 0.2, 1.0),
              Pose(centres[i], Eigen::Quaterniond::Identity()), hypotheses, noise, rng);
  return scene;
}

core::Scene sphereInGroove(int hypotheses, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> along(-0.15, 0.15);
  std::uniform_real_distribution<double> weight(0.05, 1.0);
  constexpr double kSlope = 0.3;
  constexpr double kRadius = 0.05;
  Scene scene;
  scene.static_world.objects.push_back(core::StaticObject::vGroove("groove", kSlope, 0.4, 0.3, 0.05));
  SceneObject sphere;
  sphere.id = "sphere";
  sphere.model = ObjectModel::sphere("sphere_5cm", kRadius, 0.5);
  for (int h = 0; h < hypotheses; ++h)
  {
    // On a face at signed distance d from the minimum line, resting on the surface.
    const double d = along(rng);
    const double side = d < 0 ? -1.0 : 1.0;
    const Eigen::Vector3d up_face(0, side * std::cos(kSlope), std::sin(kSlope));
    const Eigen::Vector3d normal(0, -side * std::sin(kSlope), std::cos(kSlope));
    sphere.hypotheses.emplace_back(Pose(up_face * std::abs(d) + normal * kRadius, Eigen::Quaterniond::Identity()),
                                   weight(rng));
  }
  scene.objects.push_back(sphere);
  return scene;
}

core::Scene pegInHole(int hypotheses, unsigned seed)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> across(0.0, 0.01);
  std::uniform_real_distribution<double> above(0.0, 0.05);
  std::uniform_real_distribution<double> weight(0.05, 1.0);
  constexpr double kPegHalfLength = 0.075;
  Scene scene;
  scene.static_world.objects.push_back(core::StaticObject::squareHoleBlock("hole_block", 0.2, 0.05, 0.1));
  SceneObject peg;
  peg.id = "peg";
  peg.model = ObjectModel::box("peg", 0.04, 0.04, 2.0 * kPegHalfLength, 0.2);
  for (int h = 0; h < hypotheses; ++h)
  {
    const double x = across(rng);
    const double y = across(rng);
    const double z = kPegHalfLength + above(rng);
    peg.hypotheses.emplace_back(Pose(Eigen::Vector3d(x, y, z), Eigen::Quaterniond::Identity()), weight(rng));
  }
  scene.objects.push_back(peg);
  return scene;
}

core::Scene tabletop(int objects, int hypotheses, unsigned seed, const HypothesisNoise& noise)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Scene scene;
  constexpr double kSpacing = 0.4;  // m between grid cells: singles do not touch
  const int columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(objects))));
  int placed = 0;
  int cell = 0;
  while (placed < objects)
  {
    const double x = (cell % columns) * kSpacing + (unit(rng) - 0.5) * 0.05;
    const double y = (cell / columns) * kSpacing + (unit(rng) - 0.5) * 0.05;
    ++cell;
    const double kind = unit(rng);
    const int left = objects - placed;
    if (kind < 0.35 && left >= 2)
    {
      // A stack of two or three boxes of decreasing size.
      const int height = (left >= 3 && unit(rng) < 0.5) ? 3 : 2;
      double z = 0.0;
      double size = 0.16;
      for (int k = 0; k < height; ++k)
      {
        const ObjectModel box = ObjectModel::cube("box_" + std::to_string(static_cast<int>(size * 100)), size, 0.5);
        addObject(scene, "obj_" + std::to_string(placed), box,
                  Pose(Eigen::Vector3d(x, y, z + 0.5 * size), Eigen::Quaterniond::Identity()), hypotheses, noise, rng);
        z += size;
        size -= 0.03;
        ++placed;
      }
    }
    else
    {
      ObjectModel model;
      double half_height;
      if (kind < 0.65)
      {
        model = ObjectModel::box("box", 0.12, 0.08, 0.1, 0.4);
        half_height = 0.05;
      }
      else if (kind < 0.85)
      {
        model = ObjectModel::cylinder("can", 0.035, 0.12, 0.35);
        half_height = 0.06;
      }
      else
      {
        model = ObjectModel::sphere("ball", 0.04, 0.2);
        half_height = 0.04;
      }
      addObject(scene, "obj_" + std::to_string(placed), model,
                Pose(Eigen::Vector3d(x, y, half_height), Eigen::Quaterniond::Identity()), hypotheses, noise, rng);
      ++placed;
    }
  }
  return scene;
}

}  // namespace benchmark
}  // namespace physics_mapper
