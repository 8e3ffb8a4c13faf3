/**
 * @file proposal_parameters.h
 * @brief Which extra hypotheses the search proposes itself (ProposingSearch).
 */
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "physics_mapper/core/common/parameter_list.h"

namespace physics_mapper
{
namespace core
{
/** @brief Settings of ProposingSearch; off by default (docs/results.md measures them). */
struct ProposalParameters
{
  /** Before the search, each object's prior-weighted mean pose (PoseDistribution) is added as
   *  a hypothesis of probability mean_share times that of the object's most probable one. */
  bool mean = false;
  /** A first pass takes the settled poses of the most probable collision-free but unstable
   *  configurations it tested; they are added as hypotheses of probability settled_share times
   *  that of the hypothesis they settled from, and a second pass searches again. */
  bool settled = false;
  double mean_share = 1.0;
  double settled_share = 0.5;
  /** At most this many unstable configurations are settled for proposals. */
  std::size_t max_settled_configurations = 3;

  bool any() const
  {
    return mean || settled;
  }
  /** @brief Empty when valid, else a message naming the parameter, its value and the allowed
   *  range (fields()). */
  std::string validate() const;

  /** @brief Every parameter above under its public name: `propose_hypotheses` (the list of
   *  mean, settled that are on), `propose_mean_share`, `propose_settled_share` and
   *  `propose_max_settled`, with its range (defaults: the initialisers above). */
  static const ParameterList<ProposalParameters>& fields();
};

/**
 * @brief Sets `out->mean` / `out->settled` from a list of names ("mean", "settled"; empty:
 * none). @return false, with `bad` the offending name, on an unknown one
 */
bool parseProposals(const std::vector<std::string>& names, ProposalParameters* out, std::string* bad);

}  // namespace core
}  // namespace physics_mapper
