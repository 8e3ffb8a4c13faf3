/**
 * @file memory_estimate.h
 * @brief The unit the search's memory estimates share (SearchParameters::max_search_memory_mb).
 */
#pragma once

#include <cstddef>

namespace physics_mapper
{
namespace core
{
/** @brief Allocator overhead counted per heap block (bytes) wherever the search estimates what
 *  it holds: the trace, the candidates, the pair cache's boxes and the stability memo. */
constexpr std::size_t kBlockOverhead = 16;

}  // namespace core
}  // namespace physics_mapper
