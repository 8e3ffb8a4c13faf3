/**
 * @file benchmark_scenes.h
 * @brief Seeded scenes of the benchmark: the report's 3-cube scenes (Sec. IV-B), the sphere in
 * a groove (Sec. IV-C) and random tabletops of stacks and singles.
 */
#pragma once

#include <random>
#include <string>

#include "physics_mapper/core/model/scene.h"

namespace physics_mapper
{
namespace benchmark
{
/** @brief Noisy hypotheses around a true pose; the true pose sits at a random rank. */
struct HypothesisNoise
{
  double position_sigma_m = 0.01;
  double yaw_sigma_rad = 0.03;
};

/** @brief Three 20 cm cubes stacked ("stack") or as a pyramid ("pyramid"), M hypotheses each. */
core::Scene threeCubes(const std::string& layout, int hypotheses, unsigned seed, const HypothesisNoise& noise);

/** @brief A 5 cm sphere in a V-groove, hypotheses spread along the slope. */
core::Scene sphereInGroove(int hypotheses, unsigned seed);

/** @brief The report's peg (4 x 4 x 15 cm) and a block with a 5 cm square hole (Sec. IV-A,
 *  Figs. 3 and 9): hypotheses around the hole's axis, 1 cm apart horizontally (beyond 5 mm the
 *  peg is in a wall), from standing in the hole to 5 cm above that. */
core::Scene pegInHole(int hypotheses, unsigned seed);

/**
 * @brief A random tabletop of `objects` objects on the ground: stacks of two or three boxes and
 * single boxes, cylinders and spheres on a jittered grid, M hypotheses each.
 */
core::Scene tabletop(int objects, int hypotheses, unsigned seed, const HypothesisNoise& noise);

}  // namespace benchmark
}  // namespace physics_mapper
