#include "physics_mapper/core/search/proposal_parameters.h"

#include <cmath>
#include <sstream>

namespace physics_mapper
{
namespace core
{
std::string ProposalParameters::validate() const
{
  std::ostringstream out;
  if (!std::isfinite(mean_share) || mean_share <= 0.0 || mean_share > 1e6)
    out << "propose_mean_share is " << mean_share << ", must be in (0, 1e6]";
  else if (!std::isfinite(settled_share) || settled_share <= 0.0 || settled_share > 1e6)
    out << "propose_settled_share is " << settled_share << ", must be in (0, 1e6]";
  else if (max_settled_configurations > 1000)
    out << "propose_max_settled is " << max_settled_configurations << ", must be in [0, 1000]";
  return out.str();
}

bool parseProposals(const std::vector<std::string>& names, ProposalParameters* out, std::string* bad)
{
  ProposalParameters p = *out;
  p.mean = false;
  p.settled = false;
  for (const std::string& name : names)
  {
    if (name == "mean")
      p.mean = true;
    else if (name == "settled")
      p.settled = true;
    else
    {
      if (bad)
        *bad = name;
      return false;
    }
  }
  *out = p;
  return true;
}

}  // namespace core
}  // namespace physics_mapper
