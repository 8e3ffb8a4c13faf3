/**
 * @file both_cores_benchmark.h
 * @brief Both cores within one cluster: settles run ahead in worker processes against one core.
 */
#pragma once

#include <ostream>

namespace physics_mapper
{
namespace benchmark
{
/**
 * @brief Prints the round trip of a settle through a worker, then for the 2 cm pyramid
 * protocol, the report's stack and pyramid and the YCB pile: wall and CPU time (this process
 * and its workers) with threads 1, with threads 2 and parallel settles from the first
 * configuration, from 1 ms settles, and under the default (none), the
 * pool's counts, and whether every result is bit-identical to threads 1.
 * @return false on a disagreement
 */
bool bothCoresRows(bool quick, int repeats, std::ostream& out);

}  // namespace benchmark
}  // namespace physics_mapper
