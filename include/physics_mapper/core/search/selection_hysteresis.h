/**
 * @file selection_hysteresis.h
 * @brief `prefer_previous`: keep the previous map when the search found it still valid.
 */
#pragma once

#include <map>
#include <string>

#include "physics_mapper/core/geometry/pose.h"
#include "physics_mapper/core/model/scene.h"
#include "physics_mapper/core/physics/physics_parameters.h"
#include "physics_mapper/core/result/search_result.h"

namespace physics_mapper
{
namespace core
{
/**
 * @brief A hysteresis on the selection between search cycles of a static scene.
 *
 * Between cycles, perception gives fresh hypotheses; several configurations are often valid
 * with nearly equal jitter, and min_jitter then picks by numerical noise, so the map flips.
 * Given the poses of the previous selection, apply() looks, per independent cluster, at the
 * valid configurations the search tested (its trace): when the policy's choice moves some object
 * farther than `distance_m` from its previous pose but a valid configuration keeps every object
 * of the cluster within `distance_m`, with jitter at most `jitter_margin_m` above and p(C) at least
 * `probability_ratio` times the choice's, the closest such configuration is kept instead. The
 * switched selection is confirmed by a full settle (its settled poses and jitter are reported);
 * if that settle finds it unstable, nothing changes. With max_probability the search stops at its
 * first valid configuration, so there is nothing else to keep. ROS-free.
 */
class SelectionHysteresis
{
 public:
  struct Parameters
  {
    double distance_m = 0.05;        ///< largest poseDistance() from the previous pose
    double jitter_margin_m = 0.01;   ///< allowed extra total jitter over the policy's choice
    double probability_ratio = 0.1;  ///< least p(C) as a fraction of the choice's
  };

  /** @brief Metres per radian in poseDistance(): a 20 cm cube's half side. */
  static constexpr double kMetresPerRadian = 0.1;

  /** Selected poses by object id (world frame). */
  using Poses = std::map<std::string, Pose>;

  explicit SelectionHysteresis(const Parameters& parameters) : parameters_(parameters) {}

  /** @brief |position difference| + kMetresPerRadian * rotation angle (m). */
  static double poseDistance(const Pose& a, const Pose& b);

  /**
   * @param scene the scene the search ran on
   * @param physics, normalise the search's settings (for the confirming settle and p(C))
   * @param previous the previous selection (empty: nothing to keep)
   * @param result the search's result; on a switch, its selection fields are replaced
   * @return true when the selection was switched to one close to `previous`
   */
  bool apply(const Scene& scene, const PhysicsParameters& physics, bool normalise, const Poses& previous,
             SearchResult* result) const;

  /** @brief True when some object of both selections moved farther than distance_m, or the
   *  object sets differ: what the node counts as a selection change. */
  bool changed(const Poses& previous, const Poses& current) const;

 private:
  Parameters parameters_;
};

}  // namespace core
}  // namespace physics_mapper
