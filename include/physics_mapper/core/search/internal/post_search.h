/**
 * @file post_search.h
 * @brief What follows Algorithm 1 in one search: the physics posterior of the configurations
 * tested and the refined poses of the selection.
 */
#pragma once

#include "physics_mapper/core/model/scene.h"
#include "physics_mapper/core/physics/physics_parameters.h"
#include "physics_mapper/core/result/search_result.h"
#include "physics_mapper/core/search/search_parameters.h"

namespace physics_mapper
{
namespace core
{
/** @brief Completes a SearchResult (ConfigurationSearch::run calls it last). */
class PostSearch
{
 public:
  /**
   * @brief Fills the posterior fields (always) and, when search.refine.enabled and time is
   * left, the refined poses.
   * @param scene the sanitised scene the search ran on
   * @param time_left_sec what the search left of time_budget_sec (<= 0: no refinement)
   */
  static void complete(const Scene& scene, const PhysicsParameters& physics, const SearchParameters& search,
                       double time_left_sec, SearchResult* result);
};

}  // namespace core
}  // namespace physics_mapper
