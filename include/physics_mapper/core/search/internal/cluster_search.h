/**
 * @file cluster_search.h
 * @brief Algorithm 1 on one set of objects that may interact (one cluster).
 */
#pragma once

#include <cstddef>

#include "physics_mapper/core/model/scene.h"
#include "physics_mapper/core/physics/physics_parameters.h"
#include "physics_mapper/core/result/search_result.h"
#include "physics_mapper/core/search/scaled_probability.h"
#include "physics_mapper/core/search/search_hooks.h"
#include "physics_mapper/core/search/search_parameters.h"

namespace physics_mapper
{
namespace core
{
/**
 * @brief The branch-and-bound search of Algorithm 1 over every object of `scene`.
 * ConfigurationSearch runs it on the whole scene (`paper`) or once per independent cluster
 * (`fast`), with the threshold and the budget already shared between clusters.
 */
class ClusterSearch
{
 public:
  struct Limits
  {
    ScaledProbability threshold;  ///< T for this cluster: configurations below it are not expanded
    double time_budget_sec = 1.0;
    std::size_t max_configurations = 0;  ///< 0: no limit
    std::size_t max_memory_bytes = 0;    ///< bound on the memory the search holds; 0: none
  };

  /** @param scene a sanitised scene (InputCheck::sanitise) */
  ClusterSearch(const Scene& scene, const PhysicsParameters& physics, const SearchParameters& search,
                const SearchHooks& hooks);

  SearchResult run(const Limits& limits);

 private:
  const Scene& scene_;
  PhysicsParameters physics_;
  SearchParameters search_;
  SearchHooks hooks_;
};

}  // namespace core
}  // namespace physics_mapper
