/**
 * @file benchmark_stats.h
 * @brief The statistic the benchmarks report: the median of repeated timings.
 */
#pragma once

#include <algorithm>
#include <vector>

namespace physics_mapper
{
namespace benchmark
{
/** @brief The median of `v` (the upper one of an even count); `v` must not be empty. */
inline double median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace benchmark
}  // namespace physics_mapper
