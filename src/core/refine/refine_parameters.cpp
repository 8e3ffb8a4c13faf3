#include "physics_mapper/core/refine/refine_parameters.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace physics_mapper
{
namespace core
{
std::string RefineParameters::validate() const
{
  std::ostringstream out;
  const auto bad = [](double v, double lo, double hi) { return !std::isfinite(v) || v < lo || v > hi; };
  if (max_iterations > 100000)
    out << "refine_max_iterations is " << max_iterations << ", must be in [0, 100000]";
  else if (bad(time_limit_sec, 0.0, 3600.0))
    out << "refine_time_limit_sec is " << time_limit_sec << ", must be in [0, 3600] s";
  else if (bad(step_fraction, 1e-3, 1.0))
    out << "refine_step_fraction is " << step_fraction << ", must be in [0.001, 1]";
  else if (bad(max_step_m, 1e-5, 1.0))
    out << "refine_max_step_m is " << max_step_m << ", must be in [1e-5, 1] m";
  else if (bad(settle_time_sec, 0.0, 10.0))
    out << "refine_settle_time_sec is " << settle_time_sec << ", must be in [0, 10] s";
  else if (bad(position_regularisation_m, 1e-5, 10.0))
    out << "refine_position_regularisation_m is " << position_regularisation_m << ", must be in [1e-5, 10] m";
  else if (bad(rotation_regularisation_rad, 1e-5, 10.0))
    out << "refine_rotation_regularisation_rad is " << rotation_regularisation_rad << ", must be in [1e-5, 10] rad";
  else if (bad(convergence_m, 0.0, 1.0))
    out << "refine_convergence_m is " << convergence_m << ", must be in [0, 1] m";
  return out.str();
}

double RefineParameters::reservedSec(double time_budget_sec) const
{
  if (!enabled || !(time_budget_sec > 0.0))
    return 0.0;
  return std::min(2.0 * time_limit_sec, 0.25 * time_budget_sec);
}

std::string toString(RefineTarget target)
{
  return target == RefineTarget::kPrior ? "prior" : "posterior";
}

bool parseRefineTarget(const std::string& text, RefineTarget* target)
{
  if (text == "prior")
    *target = RefineTarget::kPrior;
  else if (text == "posterior")
    *target = RefineTarget::kPosterior;
  else
    return false;
  return true;
}

}  // namespace core
}  // namespace physics_mapper
