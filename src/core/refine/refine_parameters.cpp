#include "physics_mapper/core/refine/refine_parameters.h"

#include <algorithm>

namespace physics_mapper
{
namespace core
{
namespace
{
using R = RefineParameters;

ParameterList<RefineParameters> makeFields()
{
  ParameterList<RefineParameters> f;
  f.add(boolParameter("refine", &R::enabled).describe("Refine the selection (or the fallback) after the search"));
  f.add(enumParameter("refine_target", &R::target, {RefineTarget::kPrior, RefineTarget::kPosterior}, toString)
            .describe("Weights of each object's target distribution: the hypotheses' probabilities or the "
                      "physics posterior"));
  f.add(boolParameter("refine_use_estimate", &R::use_estimate)
            .describe("With the prior target: an object's estimate, when sent, is its target"));
  f.add(integerParameter("refine_max_iterations", &R::max_iterations)
            .range(ParameterRange::closed(0.0, 100000.0))
            .describe("Most pull-and-settle iterations"));
  f.add(numberParameter("refine_time_limit_sec", &R::time_limit_sec)
            .unit("s")
            .range(ParameterRange::closed(0.0, 3600.0))
            .describe("Wall time of the iterations; never past the search's time budget"));
  f.add(numberParameter("refine_step_fraction", &R::step_fraction)
            .range(ParameterRange::closed(1e-3, 1.0))
            .describe("Fraction of the remaining offset to the target taken per iteration"));
  f.add(numberParameter("refine_max_step_m", &R::max_step_m)
            .unit("m")
            .range(ParameterRange::closed(1e-5, 1.0))
            .describe("Largest horizontal move of one object per iteration"));
  f.add(numberParameter("refine_settle_time_sec", &R::settle_time_sec)
            .unit("s")
            .range(ParameterRange::closed(0.0, 10.0))
            .describe("Simulated time under gravity and contact after each pull"));
  f.add(numberParameter("refine_position_regularisation_m", &R::position_regularisation_m)
            .unit("m")
            .range(ParameterRange::closed(1e-5, 10.0))
            .describe("Added to the hypotheses' position spread (a standard deviation)"));
  f.add(numberParameter("refine_rotation_regularisation_rad", &R::rotation_regularisation_rad)
            .unit("rad")
            .range(ParameterRange::closed(1e-5, 10.0))
            .describe("Added to the hypotheses' rotation spread (a standard deviation)"));
  f.add(numberParameter("refine_convergence_m", &R::convergence_m)
            .unit("m")
            .range(ParameterRange::closed(0.0, 1.0))
            .describe("Stop when no pull, or no movement in an iteration, exceeds this"));
  return f;
}
}  // namespace

std::string RefineParameters::validate() const
{
  return fields().validate(*this);
}

const ParameterList<RefineParameters>& RefineParameters::fields()
{
  static const ParameterList<RefineParameters> list = makeFields();
  return list;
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
