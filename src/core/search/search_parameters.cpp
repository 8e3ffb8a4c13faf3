#include "physics_mapper/core/search/search_parameters.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <thread>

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
  else if (!std::isfinite(max_search_memory_mb) || max_search_memory_mb < 0.0 || max_search_memory_mb > 1e7)
    out << "max_search_memory_mb is " << max_search_memory_mb << ", must be in [0, 1e7] MB (0: no bound)";
  else if (threads < 0 || threads > 64)
    out << "threads is " << threads << ", must be in [0, 64] (0: the machine's cores, at most " << kMaxThreads << ")";
  else if (!std::isfinite(parallel_settle_min_ms))
    out << "parallel_settle_min_ms is " << parallel_settle_min_ms << ", must be finite (negative: never)";
  else if (!std::isfinite(min_depth_fit) || min_depth_fit < 0.0 || min_depth_fit > 1.0)
    out << "min_depth_fit is " << min_depth_fit << ", must be in [0, 1]";
  else if (!refine.validate().empty())
    out << refine.validate();
  else
    out << propose.validate();
  return out.str();
}

int SearchParameters::workerCount() const
{
  if (threads > 0)
    return threads;
  const unsigned cores = std::thread::hardware_concurrency();
  return std::max(1, std::min(static_cast<int>(cores == 0 ? 1 : cores), kMaxThreads));
}

std::string toString(Selection selection)
{
  if (selection == Selection::kBestFit)
    return "best_fit";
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
  else if (text == "best_fit")
    *selection = Selection::kBestFit;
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
