/**
 * @file configuration_code.h
 * @brief The report's name of a configuration (Fig. 4): "C_" and the one-based rank of each
 * object's hypothesis, e.g. C_111 for every object's most probable hypothesis.
 */
#pragma once

#include <string>
#include <vector>

namespace physics_mapper
{
namespace core
{
/**
 * @brief The one formatter of configuration codes, used by the node's status text, the tools and
 * (through the solver's JSON) the evaluation. Python code that cannot call it uses its one twin,
 * physics_mapper_demo.configuration_code (same rule, tested against the same examples).
 */
class ConfigurationCode
{
 public:
  /**
   * @brief "C_" followed by rank + 1 of each object: the digits run together while every one is
   * a single digit (ranks 0, 3, 3 -> "C_144"), else they are joined by dots ("C_1.10.2"), so
   * that a code is never ambiguous. No ranks: "C_".
   * @param ranks 0-based rank per object (TraceEntry::ranks, SearchResult::selected_ranks)
   */
  static std::string format(const std::vector<int>& ranks);
};

}  // namespace core
}  // namespace physics_mapper
