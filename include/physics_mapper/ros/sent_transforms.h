/**
 * @file sent_transforms.h
 * @brief What the node last broadcast on tf per object frame, forgotten after a stated time.
 */
#pragma once

#include <geometry_msgs/Pose.h>
#include <ros/time.h>

#include <map>
#include <string>

namespace physics_mapper
{
/**
 * @brief Stamps of the selected poses broadcast on tf, per child frame.
 *
 * tf2 drops a repeated stamp (TF_REPEATED_DATA): a changed pose of a frame whose result stamp
 * was sent already goes out kRepeatedStampStepNsec after the last stamp sent, and the same pose
 * is not sent again. A frame absent from every result for longer than the caller's
 * forget_frames_after_sec is forgotten (forget()), so that memory does not grow with every new
 * object id.
 */
class SentTransforms
{
 public:
  /** @brief How much later than the last stamp sent a changed pose of a frame goes out when its
   *  result's stamp was sent already (ns). Not 1 ns: tf2's Python binding converts stamps
   *  through a double (to_sec()), which resolves about 0.24 us at today's epoch, so its
   *  listeners would still see a repeated stamp. */
  static constexpr int32_t kRepeatedStampStepNsec = 1000;

  /**
   * @brief The pose of `frame` in a result stamped `stamp`, at `now`.
   * @param send_stamp receives the stamp to broadcast it with
   * @return false when nothing needs to be sent (the same pose at a stamp sent already)
   */
  bool next(const std::string& frame, const ros::Time& stamp, const geometry_msgs::Pose& pose, const ros::Time& now,
            ros::Time* send_stamp);

  /**
   * @brief Forgets the frames last in a result more than `max_idle_sec` before `now`.
   * @return how many were forgotten
   */
  std::size_t forget(const ros::Time& now, double max_idle_sec);

  /**
   * @brief After next() sent `frame` at `stamp`: when the tf_rate_hz republisher already sent the
   * frame's previous pose at `stamp` or later, the new pose must also go out after that, or the
   * latest transform would still be the old map.
   * @param resend_stamp receives that later stamp (at least `now`)
   * @return false when no resend is needed
   */
  bool resendAfterRepublished(const std::string& frame, const ros::Time& stamp, const ros::Time& now,
                              ros::Time* resend_stamp);

  /**
   * @brief The tf_rate_hz republisher: the last pose of `frame` at a stamp strictly later than
   * anything sent for it (tf2 drops a repeated stamp), at least `now`. A republished frame counts
   * as seen: a frame of the live map is not forgotten.
   * @return false when nothing was sent for `frame` (or it was forgotten)
   */
  bool republish(const std::string& frame, const ros::Time& now, geometry_msgs::Pose* pose, ros::Time* stamp);

  /** @brief Forgets every frame (the clock jumped back). */
  void clear()
  {
    frames_.clear();
  }

  std::size_t size() const
  {
    return frames_.size();
  }

 private:
  struct Sent
  {
    ros::Time input_stamp;        ///< the result's stamp that started this run of sends
    ros::Time sent_stamp;         ///< the stamp last sent (input_stamp, or later by steps)
    ros::Time seen;               ///< when the frame was last in a result or republished (the node's clock)
    ros::Time republished_stamp;  ///< the stamp last sent by the tf_rate_hz republisher
    geometry_msgs::Pose pose;
  };
  std::map<std::string, Sent> frames_;
};

}  // namespace physics_mapper
