/**
 * @file search_result_serialiser.h
 * @brief The one serialiser of search results: SearchResult to a Value tree and back, every
 * field under its C++ name. The batch solver writes the tree as JSON; the worker processes of
 * the search (`threads`) write the same list of fields (the core's search_result_fields.h) as
 * raw bytes, so a field added to SearchResult or TraceEntry is added once and every output has it.
 */
#pragma once

#include <string>

#include "physics_mapper/core/common/value.h"
#include "physics_mapper/core/result/search_result.h"

namespace physics_mapper
{
namespace core
{
/**
 * @brief SearchResult <-> Value. Poses are `{position: [x, y, z], orientation: [x, y, z, w]}`
 * (geometry_msgs order), counts integers, outcomes names (outcomeName()); the trace is the list
 * `trace` of `{ranks, code, probability, log_probability, outcome, jitter, expanded, simulated,
 * detail, cluster, depth_fit}`. `code` and the result's `selected_code` are
 * ConfigurationCode::format() of the ranks, for readers only (fromValue() ignores them).
 */
class SearchResultSerialiser
{
 public:
  /** @param trace include the trace (it can hold thousands of entries) */
  static Value toValue(const SearchResult& result, bool trace = true);

  /**
   * @brief The result of toValue(); members absent from `value` keep their defaults, doubles are
   * restored bit for bit (infinities and NaN included).
   * @throws SchemaError naming the key of a member of the wrong type
   */
  static SearchResult fromValue(const Value& value);

  /** @brief "valid", "collision", "unstable", "mismatch" or "bounded". */
  static const char* outcomeName(Outcome outcome);
  /** @return false if `name` is not an outcomeName() */
  static bool parseOutcome(const std::string& name, Outcome* outcome);
};

}  // namespace core
}  // namespace physics_mapper
