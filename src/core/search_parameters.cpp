#include "physics_mapper/core/search_parameters.h"

#include <cmath>
#include <sstream>

namespace physics_mapper
{
namespace core
{
std::string SearchParameters::validate() const
{
  std::ostringstream out;
  if (!std::isfinite(probability_threshold) || probability_threshold < 0.0)
    out << "probability_threshold is " << probability_threshold << ", must be finite and >= 0";
  else if (!std::isfinite(time_budget_sec) || time_budget_sec <= 0.0 || time_budget_sec > 3600.0)
    out << "time_budget_sec is " << time_budget_sec << ", must be in (0, 3600] s";
  else
    out << refine.validate();
  return out.str();
}

std::string toString(Selection selection)
{
  return selection == Selection::kMinJitter ? "min_jitter" : "max_probability";
}

std::string toString(Strategy strategy)
{
  return strategy == Strategy::kPaper ? "paper" : "fast";
}

bool parseSelection(const std::string& text, Selection* selection)
{
  if (text == "min_jitter")
    *selection = Selection::kMinJitter;
  else if (text == "max_probability")
    *selection = Selection::kMaxProbability;
  else
    return false;
  return true;
}

bool parseStrategy(const std::string& text, Strategy* strategy)
{
  if (text == "paper")
    *strategy = Strategy::kPaper;
  else if (text == "fast")
    *strategy = Strategy::kFast;
  else
    return false;
  return true;
}

}  // namespace core
}  // namespace physics_mapper
