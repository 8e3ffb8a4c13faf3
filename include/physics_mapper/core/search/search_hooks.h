/**
 * @file search_hooks.h
 * @brief What a caller plugs into one search at run time, beside its plain-data settings
 * (SearchParameters): the cancellation it asks and the data term it scores with.
 */
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace physics_mapper
{
namespace core
{
/** @brief A data term on a configuration (visual validation, docs/design.md "Depth fit"): the
 *  objects by id (a cluster's when the scene is decomposed, else all) and their hypothesis
 *  indices as given in the scene; returns a score in [0, 1], higher is better. */
using ConfigurationScorer =
    std::function<double(const std::vector<std::string>& object_ids, const std::vector<int>& hypotheses)>;

/** @brief The run-time hooks of one search; both empty by default (Algorithm 1 alone). */
struct SearchHooks
{
  /** Asked wherever the time budget is checked (between configurations, at every step of a
   *  settle, while building the interaction graph); returning true stops the search as the
   *  budget would (SearchResult::cancelled). Empty: never. */
  std::function<bool()> should_stop;
  /** Optional data term, called once for each configuration found valid (empty: none, and
   *  Algorithm 1 runs exactly as without it). Its score is the trace's `depth_fit`; with it,
   *  SearchParameters::min_depth_fit rejects and Selection::kBestFit selects. */
  ConfigurationScorer configuration_scorer;
};

}  // namespace core
}  // namespace physics_mapper
