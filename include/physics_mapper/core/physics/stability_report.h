/**
 * @file stability_report.h
 * @brief Outcome of the stability test (Sec. III-B.2).
 */
#pragma once

#include <string>
#include <vector>

#include "physics_mapper/core/geometry/pose.h"

namespace physics_mapper
{
namespace core
{
/** @brief Result of advancing one configuration under gravity. */
struct StabilityReport
{
  bool stable = true;
  /** J_i per object: translation (m) + rotation angle (rad) * bounding radius (m). */
  std::vector<double> jitter;
  double total_jitter = 0.0;  ///< sum of J_i (the report's Jitter(v))
  /** Largest jitter of each object at any time of the settle; the verdict uses it. */
  std::vector<double> peak_jitter;
  std::vector<Pose> settled_poses;
  int worst_object = -1;    ///< object with the largest J_i
  bool diverged = false;    ///< the simulation produced non-finite values
  int steps = 0;            ///< integration steps run
  bool early_stop = false;  ///< an early verdict ended the settle before settle_time_sec
  /** SettleLimits::stop ended the settle (a time budget): there is no verdict, `stable` is
   *  false and nothing else in the report is meaningful. */
  bool cut = false;
  /** Sum over the simulated objects of their peak jitter: the jitter min_jitter ranks (it only
   *  grows during a settle, which makes the jitter bound exact). */
  double total_peak_jitter = 0.0;
  /** SettleLimits::jitter_bound stopped the settle: total_peak_jitter already exceeds the bound
   *  (a lower bound of the full settle's), `stable` is false and the verdict is unknown. */
  bool bounded = false;
};

}  // namespace core
}  // namespace physics_mapper
