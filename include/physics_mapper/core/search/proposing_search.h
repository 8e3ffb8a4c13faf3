/**
 * @file proposing_search.h
 * @brief The search with hypotheses it proposes itself: each object's weighted-mean pose, and
 * the poses where collision-free but unstable configurations come to rest (Sec. IV-C, IV-D:
 * the sphere rolls into the groove, the peg falls into its hole; the settled pose is often
 * where the object is).
 */
#pragma once

#include <vector>

#include "physics_mapper/core/model/hypothesis.h"
#include "physics_mapper/core/model/scene.h"
#include "physics_mapper/core/physics/physics_parameters.h"
#include "physics_mapper/core/result/search_result.h"
#include "physics_mapper/core/search/proposal_parameters.h"
#include "physics_mapper/core/search/search_hooks.h"
#include "physics_mapper/core/search/search_parameters.h"

namespace physics_mapper
{
namespace core
{
/**
 * @brief ConfigurationSearch on the scene plus the proposals of SearchParameters::propose.
 *
 * Proposals are appended to each object's hypotheses (mean first, then the settled ones), so the
 * result's indices (`selected`, posterior probabilities) count the hypotheses as sent followed
 * by the proposals; scene() is the scene they index and SearchResult::proposed_hypotheses says
 * how many each object got. With `settled`, the first pass has half the budget (refinement
 * off), the second the rest.
 */
class ProposingSearch
{
 public:
  /**
   * @param hooks should_stop is asked by every pass; a configuration scorer is refused, since it
   *   indexes the hypotheses as given and knows nothing of the proposals
   * @throws InputError on a bad scene, bad parameters or a configuration scorer
   */
  ProposingSearch(const Scene& scene, const PhysicsParameters& physics, const SearchParameters& search,
                  const SearchHooks& hooks = SearchHooks());

  SearchResult run();
  /** @brief The scene the last pass searched (with the proposals). */
  const Scene& scene() const
  {
    return scene_;
  }

  /** @brief `scene` with each object's prior-weighted mean appended (probability mean_share
   *  times the object's largest). Objects of one hypothesis get none (it is their mean). */
  static Scene withMeans(const Scene& scene, const ProposalParameters& parameters);

  /** @brief Per object of `scene` (sanitised, the one `first` searched), the settled poses of
   *  the most probable collision-free but unstable configurations of `first`'s trace, for the
   *  objects that moved more than 1 mm; none closer than 2 mm to another. */
  static std::vector<std::vector<Hypothesis>> settledProposals(const Scene& scene, const PhysicsParameters& physics,
                                                               const SearchParameters& search,
                                                               const SearchResult& first);

 private:
  Scene scene_;
  PhysicsParameters physics_;
  SearchParameters search_;
  SearchHooks hooks_;
};

}  // namespace core
}  // namespace physics_mapper
