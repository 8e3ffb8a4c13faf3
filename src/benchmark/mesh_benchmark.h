/**
 * @file mesh_benchmark.h
 * @brief Mesh rows of the benchmark: convex parts against their box equivalents.
 */
#pragma once

#include <ostream>

namespace physics_mapper
{
namespace benchmark
{
/**
 * @brief Prints the cost of a convex-convex pair test and of a 3-cube settle against boxes, and
 * the search time of the report's pyramid with mesh cubes; appends JSON records to `json`
 * (comma-separated objects) when given.
 */
void meshRows(bool quick, std::ostream& out, std::ostream* json);

}  // namespace benchmark
}  // namespace physics_mapper
