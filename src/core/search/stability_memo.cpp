#include "physics_mapper/core/search/internal/stability_memo.h"

#include <chrono>
#include <utility>

#include "physics_mapper/core/search/internal/interaction_graph.h"

namespace physics_mapper
{
namespace core
{
StabilityMemo::StabilityMemo(PhysicsValidator& validator, const PhysicsParameters& physics, bool early, bool memoise)
    : validator_(validator),
      margin_(physics.interactionMargin()),
      early_(early),
      memoise_(memoise),
      free_fall_(validator.scene(), physics)
{
  const Scene& scene = validator.scene();
  boxes_.resize(scene.objects.size());
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    for (const Hypothesis& h : scene.objects[i].hypotheses)
      boxes_[i].push_back(BoundingBox::of(scene.objects[i].model, h.pose));
}

std::size_t StabilityMemo::growthBytes(std::size_t n)
{
  return n * (2 * sizeof(int) + sizeof(double) + sizeof(Pose)) + n * (kNodeBytes + 4 * kBlockOverhead);
}

StabilityReport StabilityMemo::check(const std::vector<int>& configuration, const SettleLimits& limits, bool* simulated,
                                     SearchResult& result, bool full_settle)
{
  *simulated = false;
  if (!memoise_)
    return settleWhole(configuration, limits, simulated, result);
  const int n = static_cast<int>(configuration.size());
  const std::vector<BoundingBox> boxes = boxesOf(configuration);
  StabilityReport total;
  total.jitter.assign(n, 0.0);
  total.peak_jitter.assign(n, 0.0);
  total.settled_poses.resize(n);
  for (int i = 0; i < n; ++i)
    total.settled_poses[i] = validator_.scene().objects[i].hypotheses[configuration[i]].pose;
  double worst = -1.0;
  const std::vector<std::vector<int>> components = InteractionGraph::components(boxes, margin_);
  double known = 0.0;  // sum of the peak jitters of the components done so far
  for (std::size_t k = 0; k < components.size(); ++k)
  {
    StabilityReport stop;
    const Part* part =
        componentPart(configuration, components[k], boxes, limits, known, full_settle, total, simulated, result, &stop);
    if (!part)
      return stop;
    merge(*part, components[k], &total, &known, &worst);
    if (!part->stable)
    {
      total.stable = false;
      break;  // one unstable component makes the configuration unstable
    }
    // Components left to simulate, and already more jitter than the bound: it cannot be
    // selected, whatever they do (with none left the verdict is known: valid).
    if (k + 1 < components.size() && known > limits.jitter_bound)
      return bounded(total, known);
  }
  // The ranked jitter: the sum of the peaks in object order, as checkStability sums it for a
  // whole configuration.
  for (int i = 0; i < n; ++i)
    total.total_peak_jitter += total.peak_jitter[i];
  return total;
}

std::vector<std::vector<int>> StabilityMemo::unsettled(const std::vector<int>& configuration,
                                                       const SettleLimits& limits) const
{
  if (!memoise_)
    return {std::vector<int>()};
  const std::vector<BoundingBox> boxes = boxesOf(configuration);
  std::vector<std::vector<int>> out;
  for (const std::vector<int>& component : InteractionGraph::components(boxes, margin_))
  {
    const auto it = memo_.find(keyOf(configuration, component));
    if (it != memo_.end() && !(it->second.bounded && it->second.lower <= limits.jitter_bound))
      continue;
    double drop = 0.0;
    if (it == memo_.end() && early_ && component.size() == 1 && free_fall_.falls(boxes[component[0]], &drop))
      continue;
    out.push_back(component);
  }
  return out;
}

std::vector<BoundingBox> StabilityMemo::boxesOf(const std::vector<int>& configuration) const
{
  const int n = static_cast<int>(configuration.size());
  std::vector<BoundingBox> boxes(n);
  for (int i = 0; i < n; ++i)
    boxes[i] = boxes_[i][configuration[i]];
  return boxes;
}

std::vector<int> StabilityMemo::keyOf(const std::vector<int>& configuration, const std::vector<int>& component)
{
  std::vector<int> key;
  key.reserve(2 * component.size());
  for (int i : component)
  {
    key.push_back(i);
    key.push_back(configuration[i]);
  }
  return key;
}

StabilityReport StabilityMemo::settleWhole(const std::vector<int>& configuration, const SettleLimits& limits,
                                           bool* simulated, SearchResult& result)
{
  *simulated = true;
  ++result.component_simulations;
  const StabilityReport report = settle(configuration, {}, limits);
  result.simulated_steps += static_cast<std::size_t>(report.steps);
  return report;
}

const StabilityMemo::Part* StabilityMemo::componentPart(const std::vector<int>& configuration,
                                                        const std::vector<int>& component,
                                                        const std::vector<BoundingBox>& boxes,
                                                        const SettleLimits& limits, double known, bool full_settle,
                                                        const StabilityReport& total, bool* simulated,
                                                        SearchResult& result, StabilityReport* stop)
{
  const std::vector<int> key = keyOf(configuration, component);
  Memo::iterator it = remembered(key, full_settle, known, limits);
  if (it != memo_.end() && it->second.bounded)
  {
    ++result.stability_cache_hits;
    *stop = bounded(total, known + it->second.lower);
    return nullptr;
  }
  double drop = 0.0;
  if (it == memo_.end() && early_ && component.size() == 1 && free_fall_.falls(boxes[component[0]], &drop))
    it = rememberFall(key, total.settled_poses[component[0]], drop, result);
  else if (it == memo_.end())
  {
    it = simulate(configuration, component, key, limits, known, simulated, result, stop);
    if (it == memo_.end())
      return nullptr;
    if (it->second.bounded)
    {
      *stop = bounded(total, known + it->second.lower);
      return nullptr;
    }
  }
  else
    ++result.stability_cache_hits;
  return &it->second;
}

StabilityMemo::Memo::iterator StabilityMemo::remembered(const std::vector<int>& key, bool full_settle, double known,
                                                        const SettleLimits& limits)
{
  Memo::iterator it = memo_.find(key);
  if (it == memo_.end())
    return it;
  if (full_settle && it->second.accepted_early)
    forget(it);
  else if (it->second.bounded && !(it->second.lower + known > limits.jitter_bound))
    forget(it);
  else
    return it;
  return memo_.end();
}

void StabilityMemo::forget(Memo::iterator it)
{
  bytes_ -= it->second.bytes;
  memo_.erase(it);
}

StabilityMemo::Memo::iterator StabilityMemo::rememberFall(const std::vector<int>& key, const Pose& pose, double drop,
                                                          SearchResult& result)
{
  Part part;
  part.stable = false;
  part.early_stop = true;
  part.jitter.push_back(drop);
  part.peak.push_back(drop);
  Pose fallen = pose;
  fallen.position.z() -= drop;
  part.settled.push_back(fallen);
  ++result.free_fall_verdicts;
  part.bytes = kNodeBytes + key.capacity() * sizeof(int) + 4 * kBlockOverhead + 2 * sizeof(double) + sizeof(Pose);
  bytes_ += part.bytes;
  return memo_.emplace(key, std::move(part)).first;
}

StabilityMemo::Memo::iterator StabilityMemo::simulate(const std::vector<int>& configuration,
                                                      const std::vector<int>& component, const std::vector<int>& key,
                                                      const SettleLimits& limits, double known, bool* simulated,
                                                      SearchResult& result, StabilityReport* cut)
{
  *simulated = true;
  ++result.component_simulations;
  SettleLimits component_limits = limits;
  component_limits.jitter_bound = limits.jitter_bound - known;
  const StabilityReport full = settle(configuration, component, component_limits);
  result.simulated_steps += static_cast<std::size_t>(full.steps);
  if (full.cut)
  {
    *cut = full;
    return memo_.end();
  }
  Part part;
  part.stable = full.stable;
  part.bounded = full.bounded;
  part.lower = full.total_peak_jitter;
  part.accepted_early = full.stable && full.early_stop;
  part.diverged = full.diverged;
  part.early_stop = full.early_stop;
  for (int i : component)
  {
    part.jitter.push_back(full.jitter[i]);
    part.peak.push_back(full.peak_jitter[i]);
    part.settled.push_back(full.settled_poses[i]);
  }
  part.bytes = kNodeBytes + key.capacity() * sizeof(int) + 4 * kBlockOverhead +
               part.jitter.capacity() * sizeof(double) * 2 + part.settled.capacity() * sizeof(Pose);
  bytes_ += part.bytes;
  return memo_.emplace(key, std::move(part)).first;
}

void StabilityMemo::merge(const Part& part, const std::vector<int>& component, StabilityReport* total, double* known,
                          double* worst)
{
  for (std::size_t m = 0; m < component.size(); ++m)
  {
    const int i = component[m];
    total->jitter[i] = part.jitter[m];
    total->peak_jitter[i] = part.peak[m];
    total->settled_poses[i] = part.settled[m];
    total->total_jitter += part.jitter[m];
    *known += part.peak[m];
    if (part.jitter[m] > *worst)
    {
      *worst = part.jitter[m];
      total->worst_object = i;
    }
  }
  total->diverged = total->diverged || part.diverged;
  total->early_stop = total->early_stop || part.early_stop;
}

StabilityReport StabilityMemo::settle(const std::vector<int>& configuration, const std::vector<int>& objects,
                                      const SettleLimits& limits)
{
  StabilityReport report;
  if (pool_ && pool_->take(configuration, objects, early_, limits, &report))
    return report;
  const auto start = std::chrono::steady_clock::now();
  report = validator_.checkStability(configuration, objects, early_, limits);
  local_sec_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ++local_settles_;
  return report;
}

StabilityReport StabilityMemo::bounded(StabilityReport total, double lower)
{
  total.stable = false;
  total.bounded = true;
  total.total_peak_jitter = lower;
  return total;
}

}  // namespace core
}  // namespace physics_mapper
