/**
 * @file stability_memo.h
 * @brief Stability verdicts remembered per contact component (the `fast` strategy's second test).
 */
#pragma once

#include <cstddef>
#include <map>
#include <vector>

#include "physics_mapper/core/geometry/pose.h"
#include "physics_mapper/core/model/internal/bounding_box.h"
#include "physics_mapper/core/physics/internal/free_fall.h"
#include "physics_mapper/core/physics/internal/settle_pool.h"
#include "physics_mapper/core/physics/physics_parameters.h"
#include "physics_mapper/core/physics/physics_validator.h"
#include "physics_mapper/core/physics/stability_report.h"
#include "physics_mapper/core/result/search_result.h"
#include "physics_mapper/core/search/internal/memory_estimate.h"

namespace physics_mapper
{
namespace core
{
/**
 * @brief Memoised stability (`fast`): a collision-free configuration is split into contact
 * components (objects whose boxes come within the interaction margin of each other) and each
 * component's verdict is remembered by (objects, hypotheses), so an unchanged stack is
 * simulated once. Only the component's own jitters and poses are kept. Objects of different
 * components cannot touch during a settle that ends stable, so the combined verdict is the
 * whole configuration's (docs/performance.md, "How `fast` works").
 */
class StabilityMemo
{
 public:
  /**
   * @param early settles with early verdicts (rest, threshold) and free-fall verdicts
   * @param memoise false: every check() settles the whole configuration, nothing is remembered
   */
  StabilityMemo(PhysicsValidator& validator, const PhysicsParameters& physics, bool early, bool memoise);

  /** @brief Bytes the remembered verdicts hold (an estimate, with allocator overhead). */
  std::size_t bytes() const
  {
    return bytes_;
  }
  /** @brief Most bytes one configuration of n objects can add. */
  static std::size_t growthBytes(std::size_t n);

  /**
   * @brief The stability verdict on `configuration` (hypothesis indices as given).
   * @return the combined report; `simulated` says whether any component was simulated. A cut
   *  settle (limits.stop) is returned at once and not remembered. With a finite
   *  limits.jitter_bound, a configuration whose components' peak jitters already sum to more
   *  than the bound is returned `bounded` (its total_peak_jitter a lower bound) as soon as that
   *  is known; a component stopped at the bound is remembered with that lower bound, which stays
   *  conclusive since the search's bound only decreases (a higher bound settles it again).
   * @param full_settle a component remembered as accepted at rest is settled again, and
   *  remembered by this settle instead
   */
  StabilityReport check(const std::vector<int>& configuration, const SettleLimits& limits, bool* simulated,
                        SearchResult& result, bool full_settle = false);

  /** @brief Settles are then taken from `pool` where it has them (exactly this process's). */
  void setPool(SettlePool* pool)
  {
    pool_ = pool;
  }
  /** @brief Settles run in this process, and their wall time (s). */
  std::size_t localSettles() const
  {
    return local_settles_;
  }
  double localSettleSec() const
  {
    return local_sec_;
  }

  /** @brief The settles check() would most likely run for `configuration` (the objects of each;
   *  empty: all), in its order: components neither remembered nor falling freely. */
  std::vector<std::vector<int>> unsettled(const std::vector<int>& configuration, const SettleLimits& limits) const;

 private:
  /** One component's remembered verdict. */
  struct Part
  {
    bool stable = true;
    bool bounded = false;         ///< stopped at the jitter bound; `lower` is its sum of peaks then
    bool accepted_early = false;  ///< stable, accepted at rest before settle_time_sec
    double lower = 0.0;
    std::size_t bytes = 0;  ///< counted in bytes_
    bool diverged = false;
    bool early_stop = false;
    std::vector<double> jitter;  ///< per object of the component, in its order
    std::vector<double> peak;
    std::vector<Pose> settled;
  };
  using Memo = std::map<std::vector<int>, Part>;
  /** A std::map node: three pointers, colour, key and value, and the allocator's header. */
  static constexpr std::size_t kNodeBytes = 32 + sizeof(std::vector<int>) + sizeof(Part) + kBlockOverhead;

  /** @brief Each object's box at its hypothesis in `configuration`. */
  std::vector<BoundingBox> boxesOf(const std::vector<int>& configuration) const;
  /** @brief The memo's key of `component`: (object, hypothesis) pairs in the component's order. */
  static std::vector<int> keyOf(const std::vector<int>& configuration, const std::vector<int>& component);
  /** @brief The whole configuration settled at once (memoise off). */
  StabilityReport settleWhole(const std::vector<int>& configuration, const SettleLimits& limits, bool* simulated,
                              SearchResult& result);
  /**
   * @brief The verdict of one component, remembered or new, or nullptr with `*stop` the report
   * check() returns at once: the configuration stopped at the bound (its lower bound `known`
   * plus the component's), or a cut settle.
   * @param known sum of the peak jitters of the components done before this one
   * @param total the combined report so far (what a bounded stop returns)
   */
  const Part* componentPart(const std::vector<int>& configuration, const std::vector<int>& component,
                            const std::vector<BoundingBox>& boxes, const SettleLimits& limits, double known,
                            bool full_settle, const StabilityReport& total, bool* simulated, SearchResult& result,
                            StabilityReport* stop);
  /** @brief The remembered entry of `key` that answers this check, else end(). Forgotten
   *  first: an acceptance at rest when `full_settle` asks for the full settle, and a stop at the
   *  bound that is not conclusive under today's (its lower bound plus `known` not above it). */
  Memo::iterator remembered(const std::vector<int>& key, bool full_settle, double known, const SettleLimits& limits);
  void forget(Memo::iterator it);
  /** @brief A lone object with nothing within reach falls (FreeFall): the verdict of its settle
   *  without stepping, remembered. */
  Memo::iterator rememberFall(const std::vector<int>& key, const Pose& pose, double drop, SearchResult& result);
  /** @brief The component's settle, remembered (its bound: what `known` leaves of the limit);
   *  end() with `*cut` the report when the settle was cut. */
  Memo::iterator simulate(const std::vector<int>& configuration, const std::vector<int>& component,
                          const std::vector<int>& key, const SettleLimits& limits, double known, bool* simulated,
                          SearchResult& result, StabilityReport* cut);
  /** @brief Adds `part`'s objects to `total`, their peaks to `*known`; `*worst` the largest jitter. */
  static void merge(const Part& part, const std::vector<int>& component, StabilityReport* total, double* known,
                    double* worst);
  /** @brief One settle, from the pool when it has it, else in this process (timed). */
  StabilityReport settle(const std::vector<int>& configuration, const std::vector<int>& objects,
                         const SettleLimits& limits);
  /** @brief A configuration stopped at the jitter bound: `lower` bounds its total peak jitter. */
  static StabilityReport bounded(StabilityReport total, double lower);

  PhysicsValidator& validator_;
  double margin_;
  bool early_;
  bool memoise_;
  std::vector<std::vector<BoundingBox>> boxes_;  ///< per object, per hypothesis
  Memo memo_;
  std::size_t bytes_ = 0;
  FreeFall free_fall_;
  SettlePool* pool_ = nullptr;
  std::size_t local_settles_ = 0;
  double local_sec_ = 0.0;
};

}  // namespace core
}  // namespace physics_mapper
