/**
 * @file configuration_search.h
 * @brief Best-first branch and bound over the M^N configurations (Algorithm 1, Sec. III-C).
 */
#pragma once

#include <chrono>
#include <vector>

#include "physics_mapper/core/model/scene.h"
#include "physics_mapper/core/physics/physics_parameters.h"
#include "physics_mapper/core/result/search_result.h"
#include "physics_mapper/core/search/search_hooks.h"
#include "physics_mapper/core/search/search_parameters.h"

namespace physics_mapper
{
namespace core
{
/**
 * @brief Algorithm 1 of the report: configurations are taken from a max-priority queue on
 * p(C); each is tested (volume separation, then stability); those with p(C) >= T are expanded
 * (one child per object, that object's hypothesis replaced by its next); none is queued twice.
 */
class ConfigurationSearch
{
 public:
  /**
   * @param hooks the caller's cancellation and data term (a scorer indexes `scene` as given)
   * @throws InputError on a bad scene or bad parameters (nothing reaches ODE unchecked)
   */
  ConfigurationSearch(const Scene& scene, const PhysicsParameters& physics, const SearchParameters& search,
                      const SearchHooks& hooks = SearchHooks());

  /** @brief Runs the search; anytime under the time budget, the node limit and the memory
   *  bound. The budget is hard: the answer comes within it plus about one settle step and one
   *  configuration's collision tests (docs/design.md, "Time budget"); what it left undone is
   *  in SearchResult::unchecked. */
  SearchResult run();

 private:
  /** @brief Returns the memory the search freed to the system. */
  static void release();
  /** @brief Posterior and refined poses (PostSearch), then the total elapsed time. */
  void complete(std::chrono::steady_clock::time_point start, SearchResult* result) const;

  Scene scene_;
  PhysicsParameters physics_;
  SearchParameters search_;
  SearchHooks hooks_;
};

}  // namespace core
}  // namespace physics_mapper
