/**
 * @file mesh_benchmark.h
 * @brief Mesh rows of the benchmark: convex parts against their box equivalents.
 */
#pragma once

#include <ostream>
#include <string>

#include "physics_mapper/core/scene.h"

namespace physics_mapper
{
namespace benchmark
{
/**
 * @brief Prints the cost of a convex-convex pair test and of a 3-cube settle against boxes, and
 * the search time of the report's pyramid with mesh cubes; appends JSON records to `json`
 * (comma-separated objects) when given. With `ycb_max_vertices` >= 4, the YCB pile is also
 * searched with every part cut to that many vertices (an estimate for a vertex limit).
 */
void meshRows(bool quick, std::ostream& out, std::ostream* json, int ycb_max_vertices = 0);

/** @brief The YCB pile of `dir`/pile.json with M noisy hypotheses per object (seeded); false if
 *  the file is missing. */
bool ycbPile(const std::string& dir, int hypotheses, unsigned seed, core::Scene* scene);

}  // namespace benchmark
}  // namespace physics_mapper
