#include "physics_mapper/core/search/selection_hysteresis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "physics_mapper/core/model/input_check.h"
#include "physics_mapper/core/physics/physics_validator.h"
#include "physics_mapper/core/search/hypothesis_order.h"

namespace physics_mapper
{
namespace core
{
constexpr double SelectionHysteresis::kMetresPerRadian;

double SelectionHysteresis::poseDistance(const Pose& a, const Pose& b)
{
  return (a.position - b.position).norm() + kMetresPerRadian * angularDistance(a.orientation, b.orientation);
}

bool SelectionHysteresis::changed(const Poses& previous, const Poses& current) const
{
  if (previous.size() != current.size())
    return true;
  for (const auto& entry : current)
  {
    const auto found = previous.find(entry.first);
    if (found == previous.end() || poseDistance(found->second, entry.second) > parameters_.distance_m)
      return true;
  }
  return false;
}

bool SelectionHysteresis::apply(const Scene& scene, const PhysicsParameters& physics, bool normalise,
                                const Poses& previous, SearchResult* result) const
{
  if (!result->valid || previous.empty() || result->selected_ranks.empty())
    return false;
  const Scene sane = InputCheck::sanitise(scene);
  const HypothesisOrder order(sane, normalise);
  const int n = order.objectCount();
  if (static_cast<int>(result->selected_ranks.size()) != n)
    return false;

  // Distance of a (cluster) configuration from the previous poses; infinite when some object
  // with a previous pose is farther than distance_m. `covered` says whether any object had one.
  const auto distance = [&](const std::vector<int>& ranks, bool* covered)
  {
    double sum = 0.0;
    *covered = false;
    for (int i = 0; i < n; ++i)
    {
      if (ranks[i] < 0)
        continue;
      const auto found = previous.find(sane.objects[i].id);
      if (found == previous.end())
        continue;
      *covered = true;
      const Pose& pose = sane.objects[i].hypotheses[order.index(i, ranks[i])].pose;
      const double d = poseDistance(pose, found->second);
      if (d > parameters_.distance_m)
        return std::numeric_limits<double>::infinity();
      sum += d;
    }
    return sum;
  };

  std::vector<int> ranks = result->selected_ranks;
  bool switched = false;
  int clusters = 0;
  for (const TraceEntry& e : result->trace)
    clusters = std::max(clusters, e.cluster + 1);
  for (int k = 0; k < clusters; ++k)
  {
    // The policy's choice in this cluster: the valid entry with the selected ranks on its objects.
    const TraceEntry* chosen = nullptr;
    for (const TraceEntry& e : result->trace)
    {
      if (e.cluster != k || e.outcome != Outcome::kValid || static_cast<int>(e.ranks.size()) != n)
        continue;
      bool same = true;
      for (int i = 0; i < n && same; ++i)
        same = e.ranks[i] < 0 || e.ranks[i] == result->selected_ranks[i];
      if (same)
      {
        chosen = &e;
        break;
      }
    }
    if (chosen == nullptr)
      continue;
    bool covered = false;
    if (std::isfinite(distance(chosen->ranks, &covered)) || !covered)
      continue;  // the choice keeps the previous poses already, or there is nothing to keep
    const TraceEntry* best = nullptr;
    double best_distance = std::numeric_limits<double>::infinity();
    for (const TraceEntry& e : result->trace)
    {
      if (e.cluster != k || e.outcome != Outcome::kValid || static_cast<int>(e.ranks.size()) != n)
        continue;
      if (e.jitter > chosen->jitter + parameters_.jitter_margin_m ||
          e.probability < parameters_.probability_ratio * chosen->probability)
        continue;
      const double d = distance(e.ranks, &covered);
      if (d < best_distance)
      {
        best_distance = d;
        best = &e;
      }
    }
    if (best == nullptr)
      continue;
    for (int i = 0; i < n; ++i)
      if (best->ranks[i] >= 0)
        ranks[i] = best->ranks[i];
    switched = true;
  }
  if (!switched)
    return false;

  // Confirm with the full settle, as the search confirms its own choice.
  const std::vector<int> indices = order.indices(ranks);
  PhysicsValidator validator(sane, physics);
  const StabilityReport settle = validator.checkStability(indices);
  if (!settle.stable || settle.diverged)
    return false;
  result->selected_ranks = ranks;
  result->selected = indices;
  result->probability = order.configurationProbability(ranks).value();
  // The jitter the search ranks and reports for a selection (docs/design.md): the peaks.
  result->jitter = settle.total_peak_jitter;
  result->object_jitter = settle.peak_jitter;
  result->settled_poses = settle.settled_poses;
  result->settled_at_rest = false;  // a valid selection's fixed-length settle
  for (int i = 0; i < n; ++i)
    result->poses[i] = sane.objects[i].hypotheses[indices[i]].pose;
  return true;
}

}  // namespace core
}  // namespace physics_mapper
