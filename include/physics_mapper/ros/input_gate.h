/**
 * @file input_gate.h
 * @brief The checks a topic input passes when it arrives, before the scene assembler stores it:
 * a stored bad array would poison every later search until it aged out.
 */
#pragma once

#include <ros/time.h>

#include <functional>
#include <string>
#include <vector>

#include "physics_mapper/ObjectHypotheses.h"
#include "physics_mapper/SceneHypotheses.h"
#include "physics_mapper/ros/parameters.h"

namespace physics_mapper
{
/**
 * @brief Arrival checks of topic input.
 *
 * Whole-message checks, the same as the service's (SceneConverter with frames taken as
 * world_frame): a scene message with duplicate ids, a NaN or a stamp tf2 cannot hold is refused
 * as a whole, and error messages count `objects[k]` in the order sent. Then per-object arrival
 * checks that only make sense against the node's present: each object's frame must be known to
 * tf now (else every later search would fail its lookup, TRANSFORM_FAILED), and its stamp must
 * not lie more than max_stamp_lead_sec ahead of the node's clock (else, being the newest, it
 * would make every real object older than max_hypothesis_age_sec against it and be dropped as
 * stale). An object failing those is removed from its scene message alone, and reported; the
 * rest of the message is kept.
 */
class InputGate
{
 public:
  /** @brief Status of a rejection, as the ConfigurationResult constants. */
  struct Rejection
  {
    uint8_t status;
    std::string message;
  };

  /** @return "" when `frame` can be transformed into world_frame now, else why not */
  using FrameCheck = std::function<std::string(const std::string& frame)>;

  /**
   * @param parameters models, static world, world_frame and max_stamp_lead_sec
   * @param frame_check asks tf whether a frame is known
   */
  InputGate(const NodeParameters& parameters, FrameCheck frame_check);

  /**
   * @brief Checks one per-object array arriving at `now` (zero: no clock yet, no stamp check).
   * @return true to store it; else `rejection` says why
   */
  bool checkObject(const ObjectHypotheses& msg, const ros::Time& now, Rejection* rejection) const;

  /**
   * @brief Checks a scene message arriving at `now`. Objects failing an arrival check are
   * removed from `msg`, each with a rejection appended to `rejections`.
   * @return false when the whole message is refused (its rejection appended last) or every
   *         object of it was removed
   */
  bool checkScene(SceneHypotheses* msg, const ros::Time& now, std::vector<Rejection>* rejections) const;

 private:
  /** @brief Status SUCCESS, or why `object` (frame and stamp filled from its scene), named
   *  `who` in the message, fails the arrival checks. */
  Rejection arrival(const ObjectHypotheses& object, const std::string& who, const ros::Time& now) const;
  bool convertible(const SceneHypotheses& scene, Rejection* rejection) const;

  NodeParameters parameters_;
  FrameCheck frame_check_;
};

}  // namespace physics_mapper
