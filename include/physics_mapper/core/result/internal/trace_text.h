/**
 * @file trace_text.h
 * @brief Formatting of the numbers in trace entries' details.
 *
 * Internal to the core (used by ClusterSearch).
 */
#pragma once

#include <string>

namespace physics_mapper
{
namespace core
{
/**
 * @brief `v` in metres with four decimals and " m", e.g. "0.0312 m": the very characters of
 * `std::ostringstream() << std::fixed << std::setprecision(4) << v << " m"` in the classic
 * locale (libstdc++ writes that with "%.*f" under the "C" locale), without building a stream:
 * an exhaustive search writes one such number per trace entry.
 */
std::string metres(double v);

/** @brief "collision <first>/<second> depth <metres(depth)>", the detail of a trace entry rejected
 *  for a colliding pair, built with one allocation. */
std::string collisionDetail(const std::string& first, const std::string& second, double depth);

}  // namespace core
}  // namespace physics_mapper
