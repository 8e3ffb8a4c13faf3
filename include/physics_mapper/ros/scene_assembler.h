/**
 * @file scene_assembler.h
 * @brief Keeps the latest hypothesis array of every object from the topics (one per-object
 * estimator each, Sec. III-A: "each object's pose is determined in isolation") and assembles
 * them into one scene.
 */
#pragma once

#include <ros/time.h>

#include <map>
#include <string>
#include <vector>

#include "physics_mapper/ObjectHypotheses.h"
#include "physics_mapper/SceneHypotheses.h"

namespace physics_mapper
{
/**
 * @brief Latest ObjectHypotheses per object_id, with age filtering.
 *
 * Each stored array keeps its own frame and stamp (a scene message's frame and stamp fill in
 * empty ones; a zero stamp is replaced by the receipt time). Static objects come from the
 * latest SceneHypotheses message. An array older than max_age_sec against the newest stored
 * stamp is dropped when the scene is assembled. Frames are not resolved here: the
 * SceneConverter transforms every array into the world frame with tf2.
 *
 * A clock that jumps back (rosbag play --loop, a restarted simulation, replay.launch run
 * twice) would otherwise freeze the map: every fresh array would be older than the newest
 * stored one and be dropped as stale while the old ones stay. So when an object's array is
 * older than the one stored for that object by more than kTimeJumpSec, or the receipt time is
 * older than the previous receipt by more than kTimeJumpSec, everything stored is cleared before
 * the input is taken. A lagging estimator whose own stamps still increase is not a jump: its
 * arrays are dropped as stale as before.
 */
class SceneAssembler
{
 public:
  /** @brief A stamp this much older than its predecessor means the clock jumped back (s); less
   *  is taken as reordering. */
  static constexpr double kTimeJumpSec = 1.0;

  /** @param max_age_sec 0 keeps every array forever */
  explicit SceneAssembler(double max_age_sec = 5.0) : max_age_sec_(max_age_sec) {}

  void setMaxAge(double max_age_sec)
  {
    max_age_sec_ = max_age_sec;
  }

  /**
   * @brief Stores (replaces) the array of msg.object_id.
   * @return true when the clock jumped back and everything stored before was cleared
   */
  bool addObject(const ObjectHypotheses& msg, const ros::Time& receipt);

  /**
   * @brief Stores every object of the scene and takes its static objects.
   * @return true when the clock jumped back and everything stored before was cleared
   */
  bool addScene(const SceneHypotheses& msg, const ros::Time& receipt);

  /** @brief Forgets every array, the static objects and the last receipt time. */
  void clear();

  /** @brief How many jumps back of the clock have cleared the assembler. */
  std::size_t timeJumps() const
  {
    return time_jumps_;
  }

  /**
   * @brief Drops the arrays older than max_age_sec against the newest, then returns the scene:
   * objects ordered by id, header.stamp the newest stamp, header.frame_id the frame of the
   * latest scene message's static objects (empty when none came).
   * @param dropped if given, receives the ids dropped by this call
   */
  SceneHypotheses assemble(std::vector<std::string>* dropped = nullptr);

  /** @brief No object is stored. */
  bool empty() const
  {
    return objects_.empty();
  }

  std::size_t size() const
  {
    return objects_.size();
  }

 private:
  double max_age_sec_;
  std::map<std::string, ObjectHypotheses> objects_;
  std::vector<StaticObject> static_objects_;
  std::string static_frame_;
  ros::Time last_receipt_;
  std::size_t time_jumps_ = 0;

  /** @brief Clears (and counts a jump) when `stamped` or `receipt` went back by more than
   *  kTimeJumpSec; records the receipt. @return whether it cleared */
  bool clearOnTimeJump(const std::vector<ObjectHypotheses>& stamped, const ros::Time& receipt);
  void store(const ObjectHypotheses& msg, const ros::Time& receipt);
};

}  // namespace physics_mapper
